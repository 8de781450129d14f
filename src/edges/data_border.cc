// Where a surface ends at missing data (background, shadow): jump pixels
// for the Hough transform, so a face seen against nothing gets boundary
// lines as one seen against a far surface does (thesis 3.2.1 has a
// background everywhere; a scanner's "no data" is the far side of a jump).
#include <cmath>
#include <stdexcept>
#include <vector>

#include "rangebrep/edges.h"

namespace rangebrep {

void DataBorderOptions::Check() const {
  if (min_gap_pixels < 1) {
    throw std::invalid_argument("data border: min_gap_pixels must be >= 1");
  }
}

std::vector<uint8_t> FindDataBorder(const PointGrid& grid,
                                    const DataBorderOptions& options) {
  options.Check();
  const int w = grid.width, h = grid.height;
  const size_t n = static_cast<size_t>(w) * h;
  // Gaps: 4-connected runs of missing pixels at least min_gap_pixels large
  // (dropped pixels and speckle are smaller).
  std::vector<uint8_t> gap(n, 0);
  std::vector<uint8_t> seen(n, 0);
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
    if (static_cast<int>(component.size()) < options.min_gap_pixels) continue;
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

JumpEdgeMap WithDataBorder(const JumpEdgeMap& jumps, const PointGrid& grid,
                           const std::vector<uint8_t>& border) {
  if (jumps.width != grid.width || jumps.height != grid.height ||
      border.size() != grid.valid.size()) {
    throw std::invalid_argument("data border: map and grid sizes differ");
  }
  const int w = grid.width, h = grid.height;
  // The direction across the border from a 5x5 box sum of the missing-data
  // mask, then Sobel: a 3x3 Sobel of a binary mask gives few directions,
  // and the Hough voting trusts them to 10 degrees.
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
      out.direction[i] = static_cast<float>(std::atan2(gv, gu));  // to the gap
    }
  }
  return out;
}

}  // namespace rangebrep
