#include "rangebrep/despeckle.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "edges/simd_clones.h"

namespace rangebrep {
namespace {

// The median of nine values by the classic 19-exchange network (Paeth,
// Graphics Gems).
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

// 1 in far[u] where the depth of row[u] differs from one of its eight
// neighbours' by more than limit. Depths are NaN where invalid, and every
// comparison with NaN is false, so missing pixels need no test.
RANGEBREP_SIMD_CLONES void FarFromANeighbour(const double* up,
                                             const double* row,
                                             const double* down, int w,
                                             double limit, uint8_t* far) {
  for (int u = 1; u + 1 < w; ++u) {
    const double c = row[u];
    auto beyond = [&](double q) { return std::abs(c - q) > limit; };
    far[u] = beyond(up[u - 1]) | beyond(up[u]) | beyond(up[u + 1]) |
             beyond(row[u - 1]) | beyond(row[u + 1]) | beyond(down[u - 1]) |
             beyond(down[u]) | beyond(down[u + 1]);
  }
}

// Row v's depths into out, NaN where invalid; returns the lowest valid one
// (infinity if none).
double LoadDepths(const PointGrid& grid, int v, double* out) {
  const uint8_t* valid = grid.valid.data() + grid.Index(0, v);
  const Eigen::Vector3d* point = grid.point_cam.data() + grid.Index(0, v);
  double lowest = std::numeric_limits<double>::infinity();
  for (int u = 0; u < grid.width; ++u) {
    const double z =
        valid[u] ? point[u].z() : std::numeric_limits<double>::quiet_NaN();
    out[u] = z;
    lowest = z < lowest ? z : lowest;
  }
  return lowest;
}

uint64_t Load8(const uint8_t* bytes) {
  uint64_t word;
  std::memcpy(&word, bytes, sizeof(word));
  return word;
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
  if (w < 3 || h < 3) return speckle;
  const Camera& camera = grid.camera;
  // Three rows of depths, NaN where invalid, each with its lowest depth.
  std::vector<double> buffer(3 * static_cast<size_t>(w));
  double* up = buffer.data();
  double* row = up + w;
  double* down = row + w;
  double lowest_up = LoadDepths(grid, 0, up);
  double lowest_row = LoadDepths(grid, 1, row);
  std::vector<uint8_t> far(w, 0);
  for (int v = 1; v + 1 < h; ++v) {
    const double lowest_down = LoadDepths(grid, v + 1, down);
    // The median is the depth of a valid pixel of the window, so a speckle
    // pixel's depth differs from a valid neighbour's by more than the limit
    // at the median, which grows with depth: by more than the limit at the
    // window's lowest depth. Only the few pixels that do are judged exactly.
    // (Rows with no valid pixel give an infinite limit, and no pixel.)
    const double lowest = std::min({lowest_up, lowest_row, lowest_down});
    FarFromANeighbour(up, row, down, w,
                      options.footprint_factor * camera.Footprint(lowest),
                      far.data());
    for (int u = 1; u + 1 < w; ++u) {
      // Eight at a time: nearly every pixel is near its neighbours.
      if (u + 8 < w && Load8(far.data() + u) == 0) {
        u += 7;
        continue;
      }
      if (!far[u]) continue;  // (and far pixels are valid)
      const int i = grid.Index(u, v);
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
    std::swap(up, row), std::swap(row, down);  // down is reloaded
    lowest_up = lowest_row, lowest_row = lowest_down;
  }
  return speckle;
}

PointGrid WithoutSpeckle(const PointGrid& grid,
                         const std::vector<uint8_t>& speckle) {
  PointGrid clean = grid;
  const uint8_t* drop = speckle.data();
  uint8_t* valid = clean.valid.data();
  // A select, not a branch, so that the loop vectorises.
  for (size_t i = 0; i < clean.valid.size(); ++i) {
    valid[i] = drop[i] ? 0 : valid[i];
  }
  return clean;
}

}  // namespace rangebrep
