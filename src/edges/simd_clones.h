// Hot loops of the edge stage are compiled for AVX2 as well as for the
// baseline and the one the CPU runs is picked at load time. The results are
// the same: AVX2 does not bring FMA, so the operations and their order and
// rounding do not change, only how many run at once.
#ifndef RANGEBREP_EDGES_SIMD_CLONES_H_
#define RANGEBREP_EDGES_SIMD_CLONES_H_

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__linux__)
#define RANGEBREP_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RANGEBREP_SIMD_CLONES
#endif

#endif  // RANGEBREP_EDGES_SIMD_CLONES_H_
