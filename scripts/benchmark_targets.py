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

The issue's bounds are nanoseconds on "this 2-core machine", where "a bare hand-written MOC loop
reaches about 0.44 ns"; the machine under the project changes, and so does its clock (2.55 to
3.2 GHz on the same kind of AMD EPYC in two sessions). So the kernels' repetitions are interleaved
with two yardsticks measured in the same minutes, and the report gives each kernel in three ways:
nanoseconds against the issue's bound (the verdict), cycles of the core clock (BM_CoreClock: a chain
of dependent additions, its highest reading), and a multiple of the bare loop (BM_BareMocInterior)
against the bound's multiple of 0.44 ns, the issue's own yardstick. The last two say whether a
change between sessions is the code's or the machine's; they do not replace the verdict.
`--json FILE` writes the same figures for a script to compare.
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
# The yardsticks, interleaved with the kernels: the issue's bare loop, and the core's clock.
BARE_LOOP = ("BM_BareMocInterior/reaches:761", "time_per_node_step")
ISSUE_BARE_LOOP_NS = 0.44  # "a bare hand-written MOC loop reaches about 0.44 ns here" (issue #8)
CORE_CLOCK = ("BM_CoreClock", "clock")


def kernel_times(benchmarks, repetitions):
    """Each kernel's and yardstick's readings over the repetitions, interleaved at random so that all
    of them sample the same minutes: {name: [values]}, ns per step for the kernels and the bare
    loop, GHz for the clock."""
    measured = [(name, counter, 1e9) for _, name, counter, _ in KERNELS] + [BARE_LOOP + (1e9,), CORE_CLOCK + (1e-9,)]
    names = "|".join(name + "$" for name, _, _ in measured)
    output = subprocess.run([str(benchmarks), f"--benchmark_filter={names}", f"--benchmark_repetitions={repetitions}",
                             "--benchmark_enable_random_interleaving=true", "--benchmark_format=json"],
                            check=True, capture_output=True, text=True).stdout
    runs = {}
    for entry in json.loads(output)["benchmarks"]:
        if entry.get("run_type") != "iteration":
            continue
        for name, counter, unit in measured:
            if entry["name"] == name:
                runs.setdefault(name, []).append(entry[counter] * unit)  # s per step → ns; Hz → GHz
    missing = [name for name, _, _ in measured if name not in runs]
    if missing:
        sys.exit(f"benchmark_targets.py: {benchmarks} has no benchmark named {', '.join(missing)} (an older build?)")
    return runs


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
    parser.add_argument("--json", metavar="FILE", help="also write the figures to FILE as JSON")
    args = parser.parse_args()
    build = pathlib.Path(args.build)
    benchmarks, surge, bare = build / "bench" / "surge_benchmarks", build / "surge", build / "bench" / "surge_bare_moc_loop"
    for path in (benchmarks, surge, bare):
        if not path.exists():
            parser.error(f"{path} does not exist: build first (scripts/build.sh), or name the build with --build")

    runs = kernel_times(benchmarks, args.repetitions)
    clock = max(runs[CORE_CLOCK[0]])  # GHz: the least disturbed reading, as the kernels' minima are
    bare_loop = min(runs[BARE_LOOP[0]])
    report = {"repetitions": args.repetitions, "runs": args.runs, "build": str(build),
              "core_clock_ghz": {"highest": clock, "median": statistics.median(runs[CORE_CLOCK[0]])},
              "bare_moc_loop_ns": {"minimum": bare_loop, "median": statistics.median(runs[BARE_LOOP[0]]),
                                   "issue": ISSUE_BARE_LOOP_NS},
              "targets": []}
    rows = []
    for what, name, _, bound in KERNELS:
        minimum, median = min(runs[name]), statistics.median(runs[name])
        multiple, bound_multiple = minimum / bare_loop, bound / ISSUE_BARE_LOOP_NS
        rows.append((f"{what} ≤ {bound:g} ns", f"{minimum:.3f} ns (median {median:.3f}), {minimum * clock:.2f} cycles, "
                     f"{multiple:.2f}× the bare loop against {bound_multiple:.2f}× {mark(multiple <= bound_multiple)}",
                     mark(minimum <= bound)))
        report["targets"].append({"target": what, "benchmark": name, "bound_ns": bound, "minimum_ns": minimum,
                                  "median_ns": median, "cycles": minimum * clock, "bare_loop_multiple": multiple,
                                  "bound_bare_loop_multiple": bound_multiple, "met": minimum <= bound})
    with tempfile.TemporaryDirectory() as directory:
        run = process_cpu_ms([str(surge), "run", str(REFERENCE), "--out", f"{directory}/run", "--quiet"], args.runs)
        loop = process_cpu_ms([str(bare), f"{directory}/bare.csv"], args.runs)
    rows.append((f"reference run < {REFERENCE_RUN_BOUND_MS:g} ms of process CPU",
                 f"{run[0]:.1f} ms (median {run[1]:.1f})", mark(run[0] < REFERENCE_RUN_BOUND_MS)))
    ratio = run[0] / loop[0]
    rows.append((f"reference run within {BARE_LOOP_RATIO_BOUND:g}× of the bare MOC loop",
                 f"{ratio:.2f}× (bare loop {loop[0]:.1f} ms, median {loop[1]:.1f})", mark(ratio <= BARE_LOOP_RATIO_BOUND)))
    report["targets"] += [
        {"target": "reference run, process CPU", "bound_ms": REFERENCE_RUN_BOUND_MS, "minimum_ms": run[0],
         "median_ms": run[1], "met": run[0] < REFERENCE_RUN_BOUND_MS},
        {"target": "reference run against the bare MOC loop's process", "bound_ratio": BARE_LOOP_RATIO_BOUND,
         "ratio": ratio, "bare_loop_minimum_ms": loop[0], "bare_loop_median_ms": loop[1],
         "met": ratio <= BARE_LOOP_RATIO_BOUND}]

    print(f"issue #8 targets on one core: minima of {args.repetitions} repetitions, interleaved, {args.runs} runs ({build})")
    print(f"  core clock {clock:.2f} GHz (highest reading; median {report['core_clock_ghz']['median']:.2f}); "
          f"bare MOC loop {bare_loop:.3f} ns (the issue's machine: about {ISSUE_BARE_LOOP_NS:g})")
    width = max(len(target) for target, _, _ in rows)
    for target, measured, met in rows:
        print(f"  {met} {target:<{width}}  {measured}")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
