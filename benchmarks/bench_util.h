// Shared by the benchmark programs.
#ifndef RANGEBREP_BENCHMARKS_BENCH_UTIL_H_
#define RANGEBREP_BENCHMARKS_BENCH_UTIL_H_

#include "rangebrep/point_grid.h"
#include "rangebrep/synth.h"

namespace rangebrep {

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
