#!/usr/bin/env bash
# Prints the performance table of docs/performance.md: ns per node-step of every kernel (Google
# Benchmark, one thread), whole reference runs in-process, and the process time of `surge run` on the
# reference network (loading, steady state, run, writing results.h5 and summary.json). Needs a build
# (scripts/build.sh). Run on a quiet machine: other load inflates every number.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; $(g++ --version | head -1)"
"$build/bench/surge_benchmarks" --benchmark_counters_tabular=true --benchmark_min_time=0.5 \
  --benchmark_filter='BM_MocInterior/.*/reaches:761|BM_MocConvolution10Terms/reaches:761|BM_Sph.*/761|BM_SphFriction|BM_Node|BM_ReferenceRunTest1|BM_ReferenceRunOutput'
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Process CPU seconds (user + system) of a command, 5 runs: prints them sorted and the median.
processTimes() {
  local label=$1
  shift
  local times=() t
  for run in 1 2 3 4 5; do
    TIMEFORMAT='%U %S'
    t=$( { time "$@" > /dev/null; } 2>&1 )
    times+=("$(echo "$t" | awk '{printf "%.3f", $1 + $2}')")
  done
  echo "$label (process CPU time, 5 runs, s): $(printf '%s\n' "${times[@]}" | sort -n | tr '\n' ' ')(median $(printf '%s\n' "${times[@]}" | sort -n | sed -n 3p))"
}
processTimes "surge run networks/martins2016_test1.yaml" "$build/surge" run networks/martins2016_test1.yaml --out "$out/run" --quiet
# The yardstick of issue #8: the same case as a bare hand-written MOC loop (bench/bare_moc_loop.cpp).
processTimes "bare MOC loop of the same case" "$build/bench/surge_bare_moc_loop" "$out/bare.csv"
