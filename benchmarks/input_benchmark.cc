// Cost of the input stages: back-projection into a PointGrid and rendering
// polygons (used by synth and eval), on a 512x512 image like ABW's.
#include <benchmark/benchmark.h>

#include "rangebrep/point_grid.h"
#include "rangebrep/render.h"

namespace rangebrep {
namespace {

Camera AbwLike() { return AbwCamera("abw.test.1.range", 512, 512); }

void BM_MakePointGrid(benchmark::State& state) {
  const Camera camera = AbwLike();
  RangeImage image;
  image.width = image.height = 512;
  image.raw.assign(512 * 512, 120.0);
  image.valid.assign(512 * 512, 1);
  for (auto _ : state) {
    PointGrid grid = MakePointGrid(image, camera);
    benchmark::DoNotOptimize(grid.point_cam.data());
  }
  state.SetItemsProcessed(state.iterations() * 512 * 512);
}
BENCHMARK(BM_MakePointGrid)->Unit(benchmark::kMillisecond);

// N x N tiles, each a facing square, filling the view: cost in faces.
void BM_RenderTiles(benchmark::State& state) {
  const Camera camera = AbwLike();
  const int n = static_cast<int>(state.range(0));
  const double z = 900.0, half = 0.5 * 512 * z / camera.fx;
  std::vector<RenderFace> faces;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x0 = -half + 2 * half * i / n,
                   x1 = -half + 2 * half * (i + 1) / n;
      const double y0 = -half + 2 * half * j / n,
                   y1 = -half + 2 * half * (j + 1) / n;
      faces.push_back({{{{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}}}});
    }
  }
  for (auto _ : state) {
    RenderResult r = RenderFaces(faces, camera);
    benchmark::DoNotOptimize(r.face.data());
  }
  state.counters["faces"] = static_cast<double>(faces.size());
}
BENCHMARK(BM_RenderTiles)
    ->Arg(1)
    ->Arg(4)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rangebrep
