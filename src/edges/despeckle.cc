#include "rangebrep/despeckle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rangebrep {
namespace {

// The median of nine values by the classic 19-exchange network (Paeth,
// Graphics Gems): no branches, so a row of pixels vectorises.
inline double MedianOf9(double p[9]) {
  auto sort2 = [&](int a, int b) {
    const double lo = std::min(p[a], p[b]), hi = std::max(p[a], p[b]);
    p[a] = lo, p[b] = hi;
  };
  sort2(1, 2), sort2(4, 5), sort2(7, 8), sort2(0, 1), sort2(3, 4);
  sort2(6, 7), sort2(1, 2), sort2(4, 5), sort2(7, 8), sort2(0, 3);
  sort2(5, 8), sort2(4, 7), sort2(3, 6), sort2(1, 4), sort2(2, 5);
  sort2(4, 7), sort2(4, 2), sort2(6, 4), sort2(4, 2);
  return p[4];
}

}  // namespace

void DespeckleOptions::Check() const {
  if (!(footprint_factor > 0.0) || !std::isfinite(footprint_factor)) {
    throw std::invalid_argument("despeckle: footprint_factor must be > 0");
  }
  if (min_valid < 5 || min_valid > 9) {
    throw std::invalid_argument("despeckle: min_valid must be 5 to 9");
  }
}

std::vector<uint8_t> FindSpeckle(const PointGrid& grid,
                                 const DespeckleOptions& options) {
  options.Check();
  const int w = grid.width, h = grid.height;
  std::vector<uint8_t> speckle(static_cast<size_t>(w) * h, 0);
  if (!options.enabled) return speckle;
  const Camera& camera = grid.camera;
  for (int v = 1; v + 1 < h; ++v) {
    for (int u = 1; u + 1 < w; ++u) {
      const int i = grid.Index(u, v);
      if (!grid.valid[i]) continue;
      double z[9];
      int valid = 0;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const int j = i + dv * w + du;
          if (grid.valid[j]) z[valid++] = grid.point_cam[j].z();
        }
      }
      if (valid < options.min_valid) continue;
      double median;
      if (valid == 9) {
        median = MedianOf9(z);
      } else {
        std::nth_element(z, z + valid / 2, z + valid);
        median = z[valid / 2];
      }
      const double limit = options.footprint_factor * camera.Footprint(median);
      if (std::abs(grid.point_cam[i].z() - median) > limit) speckle[i] = 1;
    }
  }
  return speckle;
}

PointGrid WithoutSpeckle(const PointGrid& grid,
                         const std::vector<uint8_t>& speckle) {
  PointGrid clean = grid;
  for (size_t i = 0; i < clean.valid.size(); ++i) {
    if (speckle[i]) clean.valid[i] = 0;
  }
  return clean;
}

}  // namespace rangebrep
