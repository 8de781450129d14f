// Cost of the exact stage and of the whole reconstruction (issue 4): on the
// 512x512 ABW image 1 (skipped without ../shared) and the 320x240 demo
// scene; over image sizes (the demo scene rendered 256 to 6000 pixels wide,
// with each stage's nanoseconds per pixel and the peak memory)
// and over face counts (1 to 16 boxes on a floor, up to 3 faces each).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "bench_util.h"
#include "rangebrep/io.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/reconstruction.h"
#include "rangebrep/synth.h"

namespace rangebrep {
namespace {

// 0: ABW image 1 (nullptr without ../shared), 1: the demo scene.
const PointGrid* Input(int which) {
  static std::map<int, std::unique_ptr<PointGrid>> grids;
  auto found = grids.find(which);
  if (found != grids.end()) return found->second.get();
  const std::string root = RANGEBREP_SOURCE_DIR;
  std::unique_ptr<PointGrid> grid;
  if (which == 0) {
    const std::string path = root + "/../shared/abw/abw.test.1.range";
    if (std::filesystem::exists(path)) {
      const DepthInput input = ReadDepthInput(path);
      grid =
          std::make_unique<PointGrid>(MakePointGrid(input.image, input.camera));
    }
  } else {
    grid = std::make_unique<PointGrid>(GridOfSynth(
        RenderScene(ReadSceneJson(root + "/data/demo.scene.json"))));
  }
  return (grids[which] = std::move(grid)).get();
}

// The demo scene with its camera scaled to `width` pixels across.
PointGrid DemoAtWidth(int width) {
  Scene scene = ReadSceneJson(std::string(RANGEBREP_SOURCE_DIR) +
                              "/data/demo.scene.json");
  const double s = static_cast<double>(width) / scene.camera.width;
  Camera& c = scene.camera;
  c.width = width;
  c.height = static_cast<int>(std::lround(c.height * s));
  c.cx = (c.cx + 0.5) * s - 0.5;
  c.cy = (c.cy + 0.5) * s - 0.5;
  c.fx *= s;
  c.fy *= s;
  c.pixel_size /= s;
  return GridOfSynth(RenderScene(scene));
}

// n boxes in a grid on a floor slab, seen by the demo scene's camera.
PointGrid Boxes(int n) {
  Scene scene = ReadSceneJson(std::string(RANGEBREP_SOURCE_DIR) +
                              "/data/demo.scene.json");
  scene.objects = {TransformPolyhedron(MakeBox({600, 600, 10}),
                                       Eigen::Matrix3d::Identity(),
                                       Eigen::Vector3d(0, 0, -5))};
  const int columns = static_cast<int>(std::ceil(std::sqrt(n)));
  const double step = 500.0 / columns;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d at(-250 + step * (0.5 + k % columns),
                             -250 + step * (0.5 + k / columns), 0.2 * step);
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(0.3 + 0.2 * k, Eigen::Vector3d::UnitZ())
            .toRotationMatrix();
    scene.objects.push_back(TransformPolyhedron(
        MakeBox(Eigen::Vector3d(0.5, 0.5, 0.4) * step), turn, at));
  }
  return GridOfSynth(RenderScene(scene));
}

void BM_ExactStage(benchmark::State& state) {
  const PointGrid* grid = Input(static_cast<int>(state.range(0)));
  if (grid == nullptr) {
    state.SkipWithError("../shared/abw is absent: no ABW image to time");
    return;
  }
  const ExactStageInput input =
      MakeExactStageInput(*grid, SegmentPointGrid(*grid));
  for (auto _ : state) {
    benchmark::DoNotOptimize(BuildBRep(input));
  }
}

void BM_Reconstruction(benchmark::State& state) {
  const PointGrid* grid = Input(static_cast<int>(state.range(0)));
  if (grid == nullptr) {
    state.SkipWithError("../shared/abw is absent: no ABW image to time");
    return;
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(Reconstruct(*grid));
  }
}

void BM_ReconstructionBySize(benchmark::State& state) {
  const PointGrid grid = DemoAtWidth(static_cast<int>(state.range(0)));
  const double pixels = static_cast<double>(grid.width) * grid.height;
  SegmentationTimings sum;
  double exact_ms = 0;
  for (auto _ : state) {
    const ReconstructionResult result = Reconstruct(grid);
    const SegmentationTimings& t = result.segmentation.timings;
    sum.despeckle_ms += t.despeckle_ms;
    sum.jumps_ms += t.jumps_ms;
    sum.normals_ms += t.normals_ms;
    sum.roofs_ms += t.roofs_ms;
    sum.regions_ms += t.regions_ms;
    sum.adjacency_ms += t.adjacency_ms;
    sum.hough_ms += t.hough_ms;
    sum.jump_labels_ms += t.jump_labels_ms;
    exact_ms += result.exact.milliseconds;
  }
  state.counters["pixels"] = pixels;
  // Each stage's nanoseconds per pixel: constant over sizes if it is linear.
  const double per_px =
      1e6 / (pixels * static_cast<double>(state.iterations()));
  state.counters["despeckle_ns_px"] = sum.despeckle_ms * per_px;
  state.counters["jumps_ns_px"] = sum.jumps_ms * per_px;
  state.counters["normals_ns_px"] = sum.normals_ms * per_px;
  state.counters["roofs_ns_px"] = sum.roofs_ms * per_px;
  state.counters["regions_ns_px"] = sum.regions_ms * per_px;
  state.counters["adjacency_ns_px"] = sum.adjacency_ms * per_px;
  state.counters["lines_ns_px"] = (sum.hough_ms + sum.jump_labels_ms) * per_px;
  state.counters["exact_ns_px"] = exact_ms * per_px;
  // The process's peak so far (sizes run smallest first): memory per pixel.
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_mb"] = usage.ru_maxrss / 1024.0;
  state.SetComplexityN(static_cast<int64_t>(grid.width) * grid.height);
}

void BM_ReconstructionByFaces(benchmark::State& state) {
  const PointGrid grid = Boxes(static_cast<int>(state.range(0)));
  size_t faces = 0;
  for (auto _ : state) {
    const ReconstructionResult result = Reconstruct(grid);
    faces = result.exact.brep.faces.size();
    benchmark::DoNotOptimize(faces);
  }
  state.counters["faces"] = static_cast<double>(faces);
}

BENCHMARK(BM_ExactStage)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Reconstruction)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReconstructionBySize)
    ->Arg(256)
    ->Arg(512)
    ->Arg(1024)
    ->Arg(2048)
    ->Arg(4096)
    ->Arg(6000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);
BENCHMARK(BM_ReconstructionByFaces)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rangebrep

RANGEBREP_BENCHMARK_MAIN()
