#!/usr/bin/env bash
# Prints the performance table of docs/performance.md: ns per node-step of every kernel (Google
# Benchmark, one thread), whole reference runs in-process, and the process time of `surge run` on the
# reference network (loading, steady state, run, writing results.h5 and summary.json) beside the bare
# MOC loop of the same case and the start-up alone (scripts/process-time.py). Needs a build
# (scripts/build.sh). Run on a quiet machine: other load inflates every number.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; $(g++ --version | head -1)"
# The generated 10 226-pipe grid of BM_LargeNetworkSteps (networks/large/README.md), once.
if [ ! -f out/grid_72x72.yaml ]; then
  mkdir -p out && /usr/bin/python3 scripts/generate_grid_network.py --rows 72 --columns 72 --demand-scale 0.0193 --out out/grid_72x72.yaml
fi
"$build/bench/surge_benchmarks" --benchmark_counters_tabular=true --benchmark_min_time=0.5 \
  --benchmark_filter='BM_CoreClock|BM_LargeNetworkSteps|BM_BareMocInterior/reaches:761|BM_MocInterior/.*/reaches:761|BM_MocInteriorEnvelope|BM_MocLevels/reaches:761|BM_MocShortPipe|BM_MocConvolution10Terms|BM_QuasiSteadyLookup|BM_MocStretches/.*/reaches:761|BM_SphStretches/.*/reaches:761|BM_Convolution|BM_StoreAfterMultiplyAdd|BM_Sph.*/761|BM_SphFriction|BM_Node|BM_ReferenceRunTest1|BM_ReferenceRunOutput|BM_FullHistoryRowCopy'
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# Process CPU time (user + system) over 15 runs, minimum and median (scripts/process-time.py).
python=/usr/bin/python3
"$python" scripts/process-time.py --label "surge run networks/martins2016_test1.yaml" \
  "$build/surge" run networks/martins2016_test1.yaml --out "$out/run" --quiet
# The yardstick of issue #8: the same case as a bare hand-written MOC loop (bench/bare_moc_loop.cpp).
"$python" scripts/process-time.py --label "bare MOC loop of the same case" "$build/bench/surge_bare_moc_loop" "$out/bare.csv"
# Start-up alone, and the machine's floor for starting any process.
"$python" scripts/process-time.py --label "surge --help" "$build/surge" --help
"$python" scripts/process-time.py --label "/bin/true" /bin/true
