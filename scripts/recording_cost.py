#!/usr/bin/env python3
"""The cost of recording every node head and pipe end at every step on a network (issue #8, "output
never dominates"): `surge run NETWORK --sampling-interval 1e-9` (below Δt: every step) against
`--sampling-interval` longer than the run (series at the start and end only), alternating, with the
stage times that the run writes to summary.json (`stage_wall_seconds`), the process's wall time and
the size of results.h5. Prints the minimum and the maximum of each over the runs, and the ratios of
the minima of the stepping and of the process's wall time. docs/performance.md quotes it for the 10 226-pipe grid:

    /usr/bin/python3 scripts/recording_cost.py --surge build/surge --duration 2 out/grid_72x72.yaml

Several binaries (--surge A --surge B) are run alternately, to compare two builds on a noisy machine.
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

STAGES = ("segments_and_nodes", "results_file_attach", "results_file_create", "results_file_wait", "stepping", "results_file_finish")
COLUMNS = STAGES + ("process_wall", "results_MB")


def run_once(surge, network, duration, sampling, threads, directory):
    command = [surge, "run", network, "--out", str(directory), "--quiet", "--sampling-interval", sampling,
               "--threads", str(threads)]
    if duration is not None:
        command += ["--duration", str(duration)]
    start = time.perf_counter()
    subprocess.run(command, check=True)
    wall = time.perf_counter() - start
    summary = json.loads((directory / "summary.json").read_text())
    # A stage an older binary does not note (results_file_attach) counts as 0 s.
    values = {stage: summary["stage_wall_seconds"].get(stage, 0.0) for stage in STAGES}
    values["process_wall"] = wall
    values["results_MB"] = (directory / "results.h5").stat().st_size / 1e6
    return values


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("network")
    parser.add_argument("--surge", action="append", help="surge executable (repeatable; default build/surge)")
    parser.add_argument("--duration", type=float, default=None, help="s (default: the network file's)")
    parser.add_argument("--runs", type=int, default=5, help="runs of each binary and sampling (default 5)")
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    binaries = args.surge or ["build/surge"]
    samplings = {"ends only": "1e9", "every step": "1e-9"}
    best, worst = {}, {}  # (binary, sampling) -> {column: minimum / maximum}
    with tempfile.TemporaryDirectory(prefix="surge_recording_cost_") as temporary:
        directory = pathlib.Path(temporary) / "out"
        for _ in range(args.runs):
            for binary in binaries:
                for name, sampling in samplings.items():
                    values = run_once(binary, args.network, args.duration, sampling, args.threads, directory)
                    low = best.setdefault((binary, name), {})
                    high = worst.setdefault((binary, name), {})
                    for column in COLUMNS:
                        low[column] = min(low.get(column, float("inf")), values[column])
                        high[column] = max(high.get(column, float("-inf")), values[column])
    print(f"minimum–maximum of {args.runs} runs: wall seconds of summary.json's stages and of the process, "
          f"results.h5 in MB; {args.threads} thread(s)")
    print(f"{'binary':30} {'sampling':11} " + " ".join(f"{column:>19}" for column in COLUMNS) +
          "  stepping ratio  process ratio")
    for binary in binaries:
        reference = best[(binary, "ends only")]
        for name in samplings:
            low, high = best[(binary, name)], worst[(binary, name)]
            cells = " ".join(f"{f'{low[column]:.3f}–{high[column]:.3f}':>19}" for column in COLUMNS)
            print(f"{binary:30} {name:11} {cells}  {low['stepping'] / reference['stepping']:14.2f}"
                  f"  {low['process_wall'] / reference['process_wall']:13.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
