#!/usr/bin/env python3
"""Issue #8's targets that one core measures in a few minutes, each against its bound, with ✓ or ✗:
the MOC kernels (steady friction, the 10-term convolution), SPH with symplectic Euler, the reference
run's process CPU time and its ratio to the bare MOC loop of the same case. docs/performance.md
(§Where each target stands) gives the rest (output cost, threads) with their own commands.

    /usr/bin/python3 scripts/benchmark_targets.py [--build build] [--repetitions 10] [--runs 15]

Kernels: the minimum over the repetitions of Google Benchmark's ns per node-step (or particle-step),
the run least disturbed by the rest of the machine, and the median beside it. Processes: the minimum
and median CPU time (user + system) over the runs (scripts/process_timing.py, as for scripts/process-time.py). Run on a
quiet machine; this is a report, not a test (its exit status is 0 whatever it finds, unless a
command fails).
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile

from process_timing import process_times

ROOT = pathlib.Path(__file__).resolve().parent.parent
REFERENCE = ROOT / "networks" / "martins2016_test1.yaml"

# (what, benchmark name, its counter, bound in ns)
KERNELS = [
    ("MOC, steady friction, 761 reaches", "BM_MocInterior/model:1/reaches:761", "time_per_node_step", 0.5),
    ("MOC, 10-term convolution, 761 reaches", "BM_MocConvolution10Terms/reaches:761", "time_per_node_step", 2.0),
    ("SPH, symplectic Euler, 761 reaches", "BM_SphSymplecticEulerFrictionless/761", "time_per_particle_step", 1.0),
]
REFERENCE_RUN_BOUND_MS = 40.0
BARE_LOOP_RATIO_BOUND = 2.0


def kernel_times(benchmarks, repetitions):
    """ns per step of each kernel benchmark: {name: (minimum, median)} over the repetitions."""
    names = "|".join(name + "$" for _, name, _, _ in KERNELS)
    output = subprocess.run([str(benchmarks), f"--benchmark_filter={names}", f"--benchmark_repetitions={repetitions}",
                             "--benchmark_format=json"], check=True, capture_output=True, text=True).stdout
    runs = {}
    for entry in json.loads(output)["benchmarks"]:
        if entry.get("run_type") != "iteration":
            continue
        for _, name, counter, _ in KERNELS:
            if entry["name"] == name:
                runs.setdefault(name, []).append(entry[counter] * 1e9)  # s per step → ns
    missing = [name for _, name, _, _ in KERNELS if name not in runs]
    if missing:
        sys.exit(f"benchmark_targets.py: {benchmarks} has no benchmark named {', '.join(missing)} (an older build?)")
    return {name: (min(values), statistics.median(values)) for name, values in runs.items()}


def process_cpu_ms(command, runs):
    """(minimum, median) process CPU time of `command` in ms over `runs` runs."""
    cpu, _ = process_times(command, runs)
    return min(cpu) * 1e3, statistics.median(cpu) * 1e3


def mark(met):
    return "✓" if met else "✗"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=str(ROOT / "build"), help="build directory (scripts/build.sh)")
    parser.add_argument("--repetitions", type=int, default=10, help="repetitions of each kernel benchmark")
    parser.add_argument("--runs", type=int, default=15, help="runs of each process")
    args = parser.parse_args()
    build = pathlib.Path(args.build)
    benchmarks, surge, bare = build / "bench" / "surge_benchmarks", build / "surge", build / "bench" / "surge_bare_moc_loop"
    for path in (benchmarks, surge, bare):
        if not path.exists():
            parser.error(f"{path} does not exist: build first (scripts/build.sh), or name the build with --build")

    rows = []
    times = kernel_times(benchmarks, args.repetitions)
    for what, name, _, bound in KERNELS:
        minimum, median = times[name]
        rows.append((f"{what} ≤ {bound:g} ns", f"{minimum:.3f} ns (median {median:.3f})", mark(minimum <= bound)))
    with tempfile.TemporaryDirectory() as directory:
        run = process_cpu_ms([str(surge), "run", str(REFERENCE), "--out", f"{directory}/run", "--quiet"], args.runs)
        loop = process_cpu_ms([str(bare), f"{directory}/bare.csv"], args.runs)
    rows.append((f"reference run < {REFERENCE_RUN_BOUND_MS:g} ms of process CPU",
                 f"{run[0]:.1f} ms (median {run[1]:.1f})", mark(run[0] < REFERENCE_RUN_BOUND_MS)))
    ratio = run[0] / loop[0]
    rows.append((f"reference run within {BARE_LOOP_RATIO_BOUND:g}× of the bare MOC loop",
                 f"{ratio:.2f}× (bare loop {loop[0]:.1f} ms, median {loop[1]:.1f})", mark(ratio <= BARE_LOOP_RATIO_BOUND)))

    print(f"issue #8 targets on one core: minima of {args.repetitions} repetitions, {args.runs} runs ({build})")
    width = max(len(target) for target, _, _ in rows)
    for target, measured, met in rows:
        print(f"  {met} {target:<{width}}  {measured}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
