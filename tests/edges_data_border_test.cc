// FindDataBorder and WithDataBorder against plain per-pixel versions (a
// flood fill of the gaps, clamped 5x5 box sums per pixel): the fast ones
// must give the same maps bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "rangebrep/edges.h"

namespace rangebrep {
namespace {

std::vector<uint8_t> ReferenceBorder(const PointGrid& grid, int min_gap) {
  const int w = grid.width, h = grid.height;
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<uint8_t> gap(n, 0), seen(n, 0);
  std::vector<int> stack, component;
  for (size_t start = 0; start < n; ++start) {
    if (grid.valid[start] || seen[start]) continue;
    component.clear();
    stack.assign(1, static_cast<int>(start));
    seen[start] = 1;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      component.push_back(i);
      const int u = i % w, v = i / w;
      const int next[4] = {u > 0 ? i - 1 : -1, u + 1 < w ? i + 1 : -1,
                           v > 0 ? i - w : -1, v + 1 < h ? i + w : -1};
      for (int j : next) {
        if (j < 0 || grid.valid[j] || seen[j]) continue;
        seen[j] = 1;
        stack.push_back(j);
      }
    }
    if (static_cast<int>(component.size()) < min_gap) continue;
    for (int i : component) gap[i] = 1;
  }
  std::vector<uint8_t> border(n, 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if (!grid.valid[i]) continue;
      border[i] = (u > 0 && gap[i - 1]) || (u + 1 < w && gap[i + 1]) ||
                  (v > 0 && gap[i - w]) || (v + 1 < h && gap[i + w]);
    }
  }
  return border;
}

JumpEdgeMap ReferenceWithBorder(const JumpEdgeMap& jumps, const PointGrid& grid,
                                const std::vector<uint8_t>& border) {
  const int w = grid.width, h = grid.height;
  auto missing = [&](int u, int v) {
    u = std::min(std::max(u, 0), w - 1);
    v = std::min(std::max(v, 0), h - 1);
    return grid.valid[v * w + u] ? 0 : 1;
  };
  auto box = [&](int u, int v) {
    int sum = 0;
    for (int dv = -2; dv <= 2; ++dv) {
      for (int du = -2; du <= 2; ++du) sum += missing(u + du, v + dv);
    }
    return sum;
  };
  JumpEdgeMap out = jumps;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if (!border[i] || out.is_jump[i]) continue;
      const double gu =
          (box(u + 1, v - 1) + 2 * box(u + 1, v) + box(u + 1, v + 1)) -
          (box(u - 1, v - 1) + 2 * box(u - 1, v) + box(u - 1, v + 1));
      const double gv =
          (box(u - 1, v + 1) + 2 * box(u, v + 1) + box(u + 1, v + 1)) -
          (box(u - 1, v - 1) + 2 * box(u, v - 1) + box(u + 1, v - 1));
      if (gu == 0 && gv == 0) continue;
      out.is_jump[i] = 1;
      out.direction[i] = static_cast<float>(std::atan2(gv, gu));
    }
  }
  return out;
}

// Blobs of missing data of every size, some touching the image border.
PointGrid RandomGrid(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  PointGrid g;
  g.width = w;
  g.height = h;
  g.valid.assign(static_cast<size_t>(w) * h, 1);
  g.point_cam.assign(g.valid.size(), Eigen::Vector3d(0, 0, 1));
  std::uniform_int_distribution<int> pu(-3, w + 2), pv(-3, h + 2), r(0, 6);
  for (int k = 0; k < 12 + static_cast<int>(seed % 10); ++k) {
    const int cu = pu(rng), cv = pv(rng), ru = r(rng), rv = r(rng);
    for (int v = std::max(0, cv - rv); v <= std::min(h - 1, cv + rv); ++v) {
      for (int u = std::max(0, cu - ru); u <= std::min(w - 1, cu + ru); ++u) {
        g.valid[v * w + u] = 0;
      }
    }
  }
  std::bernoulli_distribution drop(0.03);
  for (auto& b : g.valid) {
    if (drop(rng)) b = 0;
  }
  return g;
}

TEST(EdgesDataBorder, SameAsPlainVersions) {
  for (unsigned seed = 0; seed < 40; ++seed) {
    const int w = 1 + static_cast<int>(seed * 7 % 53);
    const int h = 1 + static_cast<int>(seed * 11 % 47);
    const PointGrid grid = RandomGrid(w, h, seed);
    for (int min_gap : {1, 5, 24}) {
      DataBorderOptions options;
      options.min_gap_pixels = min_gap;
      const std::vector<uint8_t> border = FindDataBorder(grid, options);
      ASSERT_EQ(border, ReferenceBorder(grid, min_gap))
          << "seed " << seed << " min_gap " << min_gap;
      JumpEdgeMap jumps;
      jumps.width = w;
      jumps.height = h;
      jumps.magnitude.assign(grid.valid.size(), 0.f);
      jumps.direction.assign(grid.valid.size(), 0.f);
      jumps.is_jump.assign(grid.valid.size(), 0);
      for (size_t i = 0; i < grid.valid.size(); i += 5) jumps.is_jump[i] = 1;
      const JumpEdgeMap fast = WithDataBorder(jumps, grid, border);
      const JumpEdgeMap slow = ReferenceWithBorder(jumps, grid, border);
      ASSERT_EQ(fast.is_jump, slow.is_jump) << "seed " << seed;
      ASSERT_EQ(fast.direction, slow.direction) << "seed " << seed;
    }
  }
}

}  // namespace
}  // namespace rangebrep
