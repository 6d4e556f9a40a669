// Hot loops compiled three times, for AVX-512, AVX2 and baseline x86-64, with the choice made once at
// load time (GCC function multi-versioning). The loops are element-wise (reductions keep a
// fixed lane order written in the source) and built with -ffp-contract=off, so every clone rounds
// every operation the same way: results are bitwise identical whichever runs (the golden tests hold
// on any machine), only the speed differs. AVX-512 halves the instructions again on machines that
// have it (docs/performance.md). The MOC interior kernel and the convolution friction update have
// explicit versions instead, for the fused multiply-adds of their AVX2 and AVX-512 versions (an AVX2
// clone has no FMA, and "arch=x86-64-v3" clones are checked by processor model before GCC 12) and so
// that a test can run each one (util/instruction_set.hpp).
#pragma once

// GCC only: Clang (14, the fuzzing build of scripts/fuzz.sh) refuses target_clones on function
// templates, which some hot loops are; its builds run the baseline loop, with the same results.
#if defined(SURGE_VECTOR_CLONES) && defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SURGE_HOT_LOOP __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define SURGE_HOT_LOOP
#endif
