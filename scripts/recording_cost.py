#!/usr/bin/env python3
"""The cost of recording every node head and pipe end at every step on a network (issue #8, "output
never dominates"): `surge run NETWORK --sampling-interval 1e-9` (below Δt: every step) against
`--sampling-interval` longer than the run (series at the start and end only), alternating, with the
stage times that the run writes to summary.json (`stage_wall_seconds`). Prints the minimum of each
stage over the runs and the stepping's ratio. docs/performance.md quotes it for the 10 226-pipe grid:

    /usr/bin/python3 scripts/recording_cost.py --surge build/surge --duration 2 out/grid_72x72.yaml

Several binaries (--surge A --surge B) are run alternately, to compare two builds on a noisy machine.
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

STAGES = ("segments_and_nodes", "stepping", "results_file_finish")


def run_once(surge, network, duration, sampling, threads, directory):
    command = [surge, "run", network, "--out", str(directory), "--quiet", "--sampling-interval", sampling,
               "--threads", str(threads)]
    if duration is not None:
        command += ["--duration", str(duration)]
    subprocess.run(command, check=True)
    summary = json.loads((directory / "summary.json").read_text())
    return summary["stage_wall_seconds"]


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
    best = {}  # (binary, sampling) -> {stage: minimum seconds}
    with tempfile.TemporaryDirectory(prefix="surge_recording_cost_") as temporary:
        directory = pathlib.Path(temporary) / "out"
        for _ in range(args.runs):
            for binary in binaries:
                for name, sampling in samplings.items():
                    stages = run_once(binary, args.network, args.duration, sampling, args.threads, directory)
                    slot = best.setdefault((binary, name), {})
                    for stage in STAGES:
                        slot[stage] = min(slot.get(stage, float("inf")), stages[stage])
    print(f"minimum of {args.runs} runs, wall seconds of summary.json's stages, {args.threads} thread(s)")
    print(f"{'binary':30} {'sampling':11} " + " ".join(f"{stage:>19}" for stage in STAGES) + "  stepping ratio")
    for binary in binaries:
        reference = best[(binary, "ends only")]["stepping"]
        for name in samplings:
            row = best[(binary, name)]
            cells = " ".join(f"{row[stage]:19.3f}" for stage in STAGES)
            print(f"{binary:30} {name:11} {cells}  {row['stepping'] / reference:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
