// Hot loops of the edge stage are compiled for AVX2 as well as for the
// baseline and the one the CPU runs is picked at load time. The results are
// the same: AVX2 does not bring FMA, so the operations and their order and
// rounding do not change, only how many run at once. (Define
// RANGEBREP_NO_SIMD_CLONES to build the baseline alone, e.g. to check that.)
#ifndef RANGEBREP_EDGES_SIMD_CLONES_H_
#define RANGEBREP_EDGES_SIMD_CLONES_H_

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(RANGEBREP_NO_SIMD_CLONES) && defined(__linux__)
#define RANGEBREP_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
// Loops GCC does not vectorise (sqrt) may be written with AVX2 intrinsics
// in a target("avx2") function, called where __builtin_cpu_supports says
// so, next to a baseline version with the same arithmetic.
#define RANGEBREP_HAVE_AVX2_TARGET 1
#else
#define RANGEBREP_SIMD_CLONES
#define RANGEBREP_HAVE_AVX2_TARGET 0
#endif

#endif  // RANGEBREP_EDGES_SIMD_CLONES_H_
