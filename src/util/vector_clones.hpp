// Hot loops compiled three times, for AVX-512, AVX2 and baseline x86-64, with the choice made once at
// load time (GCC/Clang function multi-versioning). The loops are element-wise (reductions keep a
// fixed lane order written in the source) and built with -ffp-contract=off, so every clone rounds
// every operation the same way: results are bitwise identical whichever runs (the golden tests hold
// on any machine), only the speed differs. AVX-512 halves the instructions again on machines that
// have it (docs/performance.md). The MOC interior kernel has explicit versions instead, for the FMA its
// AVX2 version needs (target_clones cannot ask for AVX2 and FMA in one clone before GCC 12's
// "arch=x86-64-v3") and so that a test can run each one (segment/moc_interior_kernel.hpp).
#pragma once

#if defined(SURGE_VECTOR_CLONES) && defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SURGE_HOT_LOOP __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define SURGE_HOT_LOOP
#endif
