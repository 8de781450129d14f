// Cost of each segmentation stage and of the whole, on a 512x512 SegComp
// ABW image (skipped without ../shared) and on a 640x480 synthetic pinhole
// frame rendered from data/two_on_floor.scene.json.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <string>

#include "bench_util.h"
#include "rangebrep/despeckle.h"
#include "rangebrep/io.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/segmentation.h"
#include "rangebrep/synth.h"

#if defined(__linux__)
#endif

namespace rangebrep {
namespace {

// Index 0: ABW image 1, 1: the synthetic frame. nullptr where unavailable.
const PointGrid* Input(int which) {
  static std::unique_ptr<PointGrid> grids[2];
  static bool loaded[2] = {false, false};
  if (!loaded[which]) {
    loaded[which] = true;
    const std::string root = RANGEBREP_SOURCE_DIR;
    if (which == 0) {
      const std::string path = root + "/../shared/abw/abw.test.1.range";
      if (!std::filesystem::exists(path)) return nullptr;
      const DepthInput input = ReadDepthInput(path);
      grids[0] =
          std::make_unique<PointGrid>(MakePointGrid(input.image, input.camera));
    } else {
      grids[1] = std::make_unique<PointGrid>(GridOfSynth(
          RenderScene(ReadSceneJson(root + "/data/two_on_floor.scene.json"))));
    }
  }
  return grids[which].get();
}

#define REQUIRE_INPUT(state, grid)                                        \
  const PointGrid* grid = Input(static_cast<int>(state.range(0)));        \
  if (grid == nullptr) {                                                  \
    state.SkipWithError("../shared/abw is absent: no ABW image to time"); \
    return;                                                               \
  }

void BM_Despeckle(benchmark::State& state) {
  REQUIRE_INPUT(state, grid);
  for (auto _ : state) {
    benchmark::DoNotOptimize(WithoutSpeckle(*grid, FindSpeckle(*grid)));
  }
}

void BM_JumpEdges(benchmark::State& state) {
  REQUIRE_INPUT(state, grid);
  for (auto _ : state) benchmark::DoNotOptimize(DetectJumpEdges(*grid));
}

void BM_Normals(benchmark::State& state) {
  REQUIRE_INPUT(state, grid);
  const JumpEdgeMap jumps = DetectJumpEdges(*grid);
  const SegmentationOptions options;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        EstimateNormals(*grid, jumps, options.normals, options.normal_windows));
  }
}

void BM_RoofEdges(benchmark::State& state) {
  REQUIRE_INPUT(state, grid);
  const JumpEdgeMap jumps = DetectJumpEdges(*grid);
  const NormalMap normals = EstimateNormals(*grid, jumps);
  for (auto _ : state) {
    benchmark::DoNotOptimize(DetectRoofEdges(normals, jumps, 15));
  }
}

void BM_Regions(benchmark::State& state) {
  REQUIRE_INPUT(state, grid);
  const SegmentationResult whole = SegmentPointGrid(*grid);
  for (auto _ : state) {
    benchmark::DoNotOptimize(SegmentRegions(*grid, whole.jumps, whole.noise,
                                            whole.scales, RegionOptions()));
  }
}

void BM_Hough(benchmark::State& state) {
  REQUIRE_INPUT(state, grid);
  const JumpEdgeMap jumps = DetectJumpEdges(*grid);
  for (auto _ : state) benchmark::DoNotOptimize(DetectJumpLines(jumps));
}

// The jump pixels the Hough transform reads where data ends (the
// reconstruction's face borders against missing data).
void BM_DataBorder(benchmark::State& state) {
  REQUIRE_INPUT(state, grid);
  const JumpEdgeMap jumps = DetectJumpEdges(*grid);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        WithDataBorder(jumps, *grid, FindDataBorder(*grid)));
  }
}

void BM_Segmentation(benchmark::State& state) {
  REQUIRE_INPUT(state, grid);
  for (auto _ : state) benchmark::DoNotOptimize(SegmentPointGrid(*grid));
}

// Arg 0: ABW 512x512; arg 1: synthetic 640x480.
BENCHMARK(BM_Despeckle)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_JumpEdges)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Normals)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RoofEdges)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Regions)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hough)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DataBorder)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Segmentation)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rangebrep

RANGEBREP_BENCHMARK_MAIN()
