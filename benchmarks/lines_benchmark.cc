// Cost of the lines stage (thesis 3.2.2): DetectJumpLines on a 512x512 jump
// edge map with 20 edges (five rotated boxes' outlines) and 500 isolated
// noise pixels, for jump bands 2, 4 and 6 pixels wide (about 5k, 10k and 16k
// jump pixels). Target: under 2 ms on one core for 5-15k jump pixels.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "rangebrep/lines.h"

namespace rangebrep {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSize = 512;

void DrawBand(JumpEdgeMap* map, const Eigen::Vector2d& p0,
              const Eigen::Vector2d& p1, double half_width) {
  const Eigen::Vector2d along = (p1 - p0).normalized();
  const Eigen::Vector2d normal(-along.y(), along.x());
  const double length = (p1 - p0).norm();
  const float direction =
      static_cast<float>(std::atan2(normal.y(), normal.x()));
  const int u0 = std::max(0, int(std::floor(std::min(p0.x(), p1.x()) - 3)));
  const int u1 =
      std::min(kSize - 1, int(std::ceil(std::max(p0.x(), p1.x()) + 3)));
  const int v0 = std::max(0, int(std::floor(std::min(p0.y(), p1.y()) - 3)));
  const int v1 =
      std::min(kSize - 1, int(std::ceil(std::max(p0.y(), p1.y()) + 3)));
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const Eigen::Vector2d q = Eigen::Vector2d(u, v) - p0;
      const double t = q.dot(along);
      if (std::abs(q.dot(normal)) < half_width && t >= 0.0 && t <= length) {
        const int i = v * kSize + u;
        map->is_jump[i] = 1;
        map->direction[i] = direction;
        map->magnitude[i] = 1.0f;
      }
    }
  }
}

JumpEdgeMap MakeMap(double half_width) {
  JumpEdgeMap map;
  map.width = map.height = kSize;
  map.is_jump.assign(kSize * kSize, 0);
  map.direction.assign(kSize * kSize, 0.0f);
  map.magnitude.assign(kSize * kSize, 0.0f);
  // Five boxes: centre, half sizes, rotation.
  const double boxes[5][5] = {{130, 120, 90, 60, 0.0},
                              {370, 130, 70, 80, 0.35},
                              {140, 360, 80, 50, -0.6},
                              {360, 380, 100, 70, 1.1},
                              {260, 250, 40, 30, 0.8}};
  for (const auto& b : boxes) {
    const Eigen::Vector2d c(b[0], b[1]);
    const Eigen::Vector2d x(std::cos(b[4]), std::sin(b[4]));
    const Eigen::Vector2d y(-x.y(), x.x());
    const Eigen::Vector2d corners[4] = {
        c - b[2] * x - b[3] * y, c - b[2] * x + b[3] * y,
        c + b[2] * x + b[3] * y, c + b[2] * x - b[3] * y};
    for (int k = 0; k < 4; ++k) {
      DrawBand(&map, corners[k], corners[(k + 1) % 4], half_width);
    }
  }
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> pixel(0, kSize * kSize - 1);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int n = 0; n < 500; ++n) {
    const int i = pixel(rng);
    map.is_jump[i] = 1;
    map.direction[i] = static_cast<float>(angle(rng));
  }
  return map;
}

void BM_DetectJumpLines(benchmark::State& state) {
  const JumpEdgeMap map = MakeMap(0.5 * static_cast<double>(state.range(0)));
  size_t found = 0;
  for (auto _ : state) {
    std::vector<JumpLine> lines = DetectJumpLines(map);
    found = lines.size();
    benchmark::DoNotOptimize(lines.data());
  }
  int jump_pixels = 0;
  for (uint8_t j : map.is_jump) jump_pixels += j;
  state.counters["jump_pixels"] = jump_pixels;
  state.counters["lines"] = static_cast<double>(found);
}
// Argument: the band width in pixels.
BENCHMARK(BM_DetectJumpLines)
    ->Arg(2)
    ->Arg(4)
    ->Arg(6)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rangebrep
