// Shared by the benchmark programs.
#ifndef RANGEBREP_BENCHMARKS_BENCH_UTIL_H_
#define RANGEBREP_BENCHMARKS_BENCH_UTIL_H_

#if defined(__GLIBC__)
#include <malloc.h>  // mallopt
#endif

#include "rangebrep/point_grid.h"
#include "rangebrep/synth.h"

namespace rangebrep {

// The allocator tuning of src/cli/main.cc, so that stages are timed as the
// program runs them: without it glibc unmaps every freed image-sized map
// and each call pays ~1,700 page faults per map (fusing six 640x480 views:
// 2.4 s against 1.7 s). Call first in main.
inline void TuneAllocatorAsTheCli() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
}

// A main for benchmark programs: the allocator tuned, then Google
// Benchmark's usual main. (It replaces benchmark_main's, which the linker
// then does not pull from the archive.)
#define RANGEBREP_BENCHMARK_MAIN()                                      \
  int main(int argc, char** argv) {                                     \
    ::rangebrep::TuneAllocatorAsTheCli();                               \
    ::benchmark::Initialize(&argc, argv);                               \
    if (::benchmark::ReportUnrecognizedArguments(argc, argv)) return 1; \
    ::benchmark::RunSpecifiedBenchmarks();                              \
    ::benchmark::Shutdown();                                            \
    return 0;                                                           \
  }

// The PointGrid of a rendered scene, as if read from its depth PNG.
inline PointGrid GridOfSynth(const SynthResult& synth) {
  RangeImage image;
  image.width = synth.camera.width;
  image.height = synth.camera.height;
  image.raw.assign(synth.depth_raw.begin(), synth.depth_raw.end());
  image.valid.resize(image.raw.size());
  for (size_t i = 0; i < image.raw.size(); ++i) {
    image.valid[i] = image.raw[i] != 0;
  }
  image.raw_step = 1;
  return MakePointGrid(image, synth.camera);
}

}  // namespace rangebrep

#endif  // RANGEBREP_BENCHMARKS_BENCH_UTIL_H_
