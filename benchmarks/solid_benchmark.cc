// Solids (issue 5): one view's occupied-or-hidden solid, and six posed views
// fused, on ../shared/multiview's box (640 x 480 pinhole views; skipped
// without ../shared). Issue 5 asks for fusing six such views under 2 s.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "bench_util.h"
#include "rangebrep/fuse.h"
#include "rangebrep/io.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/reconstruction.h"
#include "rangebrep/solid.h"

namespace rangebrep {
namespace {

const std::string kPoses = std::string(RANGEBREP_SOURCE_DIR) +
                           "/../shared/multiview/mv_box.poses.json";

// The six views reconstructed once; nullptr without ../shared.
const std::vector<ReconstructedView>* Views() {
  static const auto* views = [] {
    auto* out = new std::vector<ReconstructedView>;
    if (!std::filesystem::exists(kPoses)) return out;
    for (const PosedView& pose : ReadPosesJson(kPoses)) {
      const DepthInput input = ReadDepthInput(pose.depth_path);
      const PointGrid grid = MakePointGrid(input.image, input.camera);
      ReconstructedView view;
      view.brep = Reconstruct(grid).exact.brep;
      view.camera = grid.camera;
      view.deepest_z = grid.DeepestZ();
      view.measured = grid;
      view.pose = pose;
      out->push_back(std::move(view));
    }
    return out;
  }();
  return views->empty() ? nullptr : views;
}

// One view's solid from its B-rep (the Nef unions and the support clip).
void BM_ViewSolid(benchmark::State& state) {
  const auto* views = Views();
  if (views == nullptr) {
    state.SkipWithError("../shared/multiview is absent");
    return;
  }
  const ReconstructedView& view = (*views)[0];
  for (auto _ : state) {
    benchmark::DoNotOptimize(BuildViewSolid(view.brep, view.measured));
  }
}

// Six views' solids and their intersection, from their B-reps; the first
// argument is unexplained_min_pixels (0: the pixels the B-reps leave
// unexplained are not swept), the second whether faces of one plane are
// merged (FuseOptions::merge_faces).
void BM_FuseReconstructed(benchmark::State& state) {
  const auto* views = Views();
  if (views == nullptr) {
    state.SkipWithError("../shared/multiview is absent");
    return;
  }
  FuseOptions options;
  options.merge_faces = state.range(1) != 0;
  options.solid.sweep_unexplained = state.range(0) != 0;
  if (state.range(0) > 0) {
    options.solid.unexplained_min_pixels = static_cast<int>(state.range(0));
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(FuseReconstructed(*views, options));
  }
}

// The whole job of `rangebrep fuse`: read, reconstruct, solids, intersect.
void BM_Fuse(benchmark::State& state) {
  if (!std::filesystem::exists(kPoses)) {
    state.SkipWithError("../shared/multiview is absent");
    return;
  }
  const std::vector<PosedView> poses = ReadPosesJson(kPoses);
  for (auto _ : state) benchmark::DoNotOptimize(Fuse(poses));
}

BENCHMARK(BM_ViewSolid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FuseReconstructed)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->ArgNames({"min_pixels", "merge"})
    ->Args({0, 1})
    ->Args({6, 1})
    ->Args({12, 0})
    ->Args({12, 1})
    ->Args({20, 1});
BENCHMARK(BM_Fuse)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace rangebrep

RANGEBREP_BENCHMARK_MAIN()
