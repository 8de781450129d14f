#include "rangebrep/segmentation.h"

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace rangebrep {
namespace {

class Stopwatch {
 public:
  double LapMs() {
    const auto now = std::chrono::steady_clock::now();
    const double ms =
        std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point start_ =
      std::chrono::steady_clock::now();
};

}  // namespace

void SegmentationOptions::Check() const {
  despeckle.Check();
  noise.Check();
  if (speckle_fill_passes < 0 || speckle_fill_passes > 100) {
    throw std::invalid_argument(
        "segmentation: speckle_fill_passes must be 0 to 100");
  }
  jumps.Check();
  crease_split.Check();
  crease_planes.Check();
  if (!(max_normal_error_deg >= 0.0 && max_normal_error_deg < 90.0)) {
    throw std::invalid_argument(
        "segmentation: max_normal_error_deg must be in [0, 90)");
  }
  if (!(final_refit_sigmas >= 0.0)) {
    throw std::invalid_argument("segmentation: final_refit_sigmas < 0");
  }
  if (normal_windows.empty()) {
    throw std::invalid_argument("segmentation: no normal window given");
  }
  for (int window : normal_windows) {
    NormalOptions o = normals;
    o.window = window;
    o.Check();
  }
  roofs.Check();
  regions.Check();
  adjacency.Check();
  data_border.Check();
  hough.Check();
  jump_labels.Check();
}

SegmentationResult SegmentPointGrid(const PointGrid& input_grid,
                                    const SegmentationOptions& options) {
  options.Check();
  SegmentationResult r;
  Stopwatch clock;
  // Every stage sees the speckle as missing data; the regions take it back
  // at the end.
  r.speckle = FindSpeckle(input_grid, options.despeckle);
  const PointGrid grid = WithoutSpeckle(input_grid, r.speckle);
  r.noise = EstimateNoiseModel(grid, options.noise);
  r.timings.despeckle_ms = clock.LapMs();
  r.jumps = DetectJumpEdges(grid, options.jumps);
  r.timings.jumps_ms = clock.LapMs();
  std::vector<NormalMap> normals =
      EstimateNormals(grid, r.jumps, options.normals, options.normal_windows);
  r.timings.normals_ms = clock.LapMs();
  // The roof edges of each scale when the regions come to it: the
  // coarsest whole (the debug pictures show it), the finer ones only where
  // the coarser scales' regions leave pixels uncovered (near edges, small
  // faces), a few percent of the image.
  const int scale_count = static_cast<int>(normals.size());
  r.scales.resize(scale_count);  // never reallocated: make returns into it
  double roofs_ms = 0.0;
  auto make = [&](int k,
                  const std::vector<uint8_t>& needed) -> const SurfaceScale& {
    Stopwatch watch;
    SurfaceScale& scale = r.scales[k];
    scale.window = options.normal_windows[k];
    scale.normals = std::move(normals[k]);
    scale.roofs = k == 0 ? DetectRoofEdges(scale.normals, r.jumps, scale.window,
                                           options.roofs)
                         : DetectRoofEdges(scale.normals, r.jumps, scale.window,
                                           options.roofs, needed);
    roofs_ms += watch.LapMs();
    return scale;
  };
  r.segmentation = SegmentRegions(grid, r.jumps, r.noise, scale_count, make,
                                  options.regions);
  FillSpeckle(r.speckle, options.speckle_fill_passes, &r.segmentation);
  if (options.final_refit_sigmas > 0.0) {
    RefitRegionPlanes(grid, options.final_refit_sigmas, r.jumps.noise_sigma,
                      &r.segmentation);
  }
  SplitCreasedRegions(grid, r.scales, r.noise, options.crease_split,
                      &r.segmentation);
  DropMeaninglessRegions(grid, r.noise, options.max_normal_error_deg,
                         &r.segmentation);
  r.timings.roofs_ms = roofs_ms;
  r.timings.regions_ms = clock.LapMs() - roofs_ms;
  r.adjacency = FindAdjacency(grid, r.jumps, r.segmentation, options.adjacency);
  AlignCreasePlanes(grid, r.adjacency, r.jumps.noise_sigma,
                    options.crease_planes, &r.segmentation);
  r.timings.adjacency_ms = clock.LapMs();
  r.data_border = FindDataBorder(grid, options.data_border);
  r.jump_lines_all = DetectJumpLines(
      WithDataBorder(r.jumps, grid, r.data_border), options.hough);
  r.timings.hough_ms = clock.LapMs();
  r.jump_lines = LabelJumpLines(grid, r.segmentation, r.jump_lines_all,
                                options.jump_labels);
  r.timings.jump_labels_ms = clock.LapMs();
  return r;
}

}  // namespace rangebrep
