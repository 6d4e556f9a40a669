#!/usr/bin/env bash
# Compares two builds of the benchmarks on a noisy machine: runs them in turn, ROUNDS times, and
# prints for each round and binary the minimum over REPETITIONS of every benchmark that FILTER
# selects: ns per node-step, particle-step, pipe-step or store where the benchmark reports it
# (time_per_node_step, time_per_particle_step, time_per_pipe_step, time_per_store), else its real
# time in the benchmark's own unit. docs/performance.md
# quotes these minima as ranges over the rounds.
#
#   bash scripts/alternate-benchmarks.sh OLD/surge_benchmarks NEW/surge_benchmarks FILTER [REPETITIONS] [ROUNDS]
#
# e.g. a binary of the session-start commit saved before building the change, against build/:
#   bash scripts/alternate-benchmarks.sh /tmp/base_bench build/bench/surge_benchmarks \
#     'BM_MocConvolution10Terms/reaches:(200|761|10000)$' 10 2
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
old=$1 new=$2 filter=$3 repetitions=${4:-10} rounds=${5:-2}

minima() {
  "$1" --benchmark_filter="$filter" --benchmark_repetitions="$repetitions" 2>/dev/null |
    awk '$1 ~ /^BM_/ && $1 !~ /_(mean|median|stddev|cv)$/ {
      name = $1; value = $2 + 0; unit = $3
      if (match($0, /time_per_((node|particle|pipe)_step|store)=[0-9.]+[pnu]?s/)) {
        text = substr($0, RSTART, RLENGTH); sub(/^[a-z_]+=/, "", text); unit = "ns"
        scale = 1
        if (text ~ /ps$/) scale = 0.001; else if (text ~ /us$/) scale = 1000; else if (text ~ /[0-9]s$/) scale = 1e9
        sub(/[pnu]?s$/, "", text); value = text * scale
      }
      if (!(name in best) || value < best[name]) { best[name] = value; units[name] = unit }
    }
    END { for (name in best) printf "  %-60s %10.3f %s\n", name, best[name], units[name] }' | sort
}

for round in $(seq 1 "$rounds"); do
  for binary in "$old" "$new"; do
    echo "round $round: $binary (min of $repetitions)"
    minima "$binary"
  done
done
