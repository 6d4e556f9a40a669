#!/usr/bin/env bash
# The test suite under ThreadSanitizer (data races between the --threads workers):
#   scripts/thread-sanitize.sh [ctest options]      e.g. -R 'Determinism|ThreadPool|TwoThreads'
# Builds with -fsanitize=thread into build-tsan/ (override with TSAN_BUILD_DIR) and runs ctest; any
# report fails its test (halt_on_error=1). SURGE_VECTOR_CLONES=OFF: the target_clones resolvers run
# during relocation, before TSan's runtime is up, and their instrumented entries crash every binary at
# start; the MOC kernel's own versions are chosen at run time and stay in. Shared libraries, not the
# static HDF5 and yaml-cpp, so that the executables link with libtsan. Not part of .ci/run (the
# threaded tests are its point; docs/stability.md has the last result).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${TSAN_BUILD_DIR:-build-tsan}
scripts/install-dependencies.sh
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="-fsanitize=thread" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DSURGE_VECTOR_CLONES=OFF -DSURGE_STATIC_DEPENDENCIES=OFF \
  -DSURGE_BUILD_BENCHMARKS=OFF
cmake --build "$build_dir" --parallel "$(nproc)"
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
ctest --test-dir "$build_dir" --output-on-failure --parallel "$(nproc)" --timeout 1800 "$@"
