// Jump edge map (thesis 3.2.1): Sobel on depth, with a threshold derived
// from the image's own noise and the camera instead of a hand-set one.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "rangebrep/edges.h"

namespace rangebrep {
namespace {

// Robust depth noise: the median absolute second difference along rows
// (a plane's is ~0; sigma of r = z0 - 2 z1 + z2 is sqrt(6) sigma), never
// below the quantisation step's own noise, depth_scale / sqrt(12).
double EstimateNoise(const PointGrid& grid) {
  std::vector<float> residuals;
  residuals.reserve(grid.valid.size() / 4);
  const double slope_limit = 4.0;  // skip triples across obvious jumps
  for (int v = 0; v < grid.height; v += 2) {
    for (int u = 1; u + 1 < grid.width; ++u) {
      const int i = grid.Index(u, v);
      if (!grid.valid[i - 1] || !grid.valid[i] || !grid.valid[i + 1]) continue;
      const double z0 = grid.point_cam[i - 1].z(), z1 = grid.point_cam[i].z(),
                   z2 = grid.point_cam[i + 1].z();
      const double footprint = grid.camera.Footprint(z1);
      if (std::abs(z2 - z0) > 2 * slope_limit * footprint) continue;
      residuals.push_back(static_cast<float>(std::abs(z0 - 2 * z1 + z2)));
    }
  }
  const double quantisation = grid.camera.depth_scale / std::sqrt(12.0);
  if (residuals.empty()) return quantisation;
  auto mid = residuals.begin() + residuals.size() / 2;
  std::nth_element(residuals.begin(), mid, residuals.end());
  const double sigma = 1.4826 * *mid / std::sqrt(6.0);
  return std::max(sigma, quantisation);
}

}  // namespace

void JumpEdgeOptions::Check() const {
  if (!(footprint_factor > 0.0)) {
    throw std::invalid_argument("jump edges: footprint_factor must be > 0");
  }
  if (!(slope_ratio >= 1.0)) {
    throw std::invalid_argument("jump edges: slope_ratio must be >= 1");
  }
  if (!(noise_factor >= 0.0)) {
    throw std::invalid_argument("jump edges: noise_factor must be >= 0");
  }
  if (!(threshold_override >= 0.0) || !std::isfinite(threshold_override)) {
    throw std::invalid_argument("jump edges: threshold_override must be >= 0");
  }
}

JumpEdgeMap DetectJumpEdges(const PointGrid& grid,
                            const JumpEdgeOptions& options) {
  options.Check();
  const int w = grid.width, h = grid.height;
  JumpEdgeMap map;
  map.width = w;
  map.height = h;
  const size_t n = static_cast<size_t>(w) * h;
  map.magnitude.assign(n, 0.0f);
  map.direction.assign(n, 0.0f);
  map.is_jump.assign(n, 0);
  map.noise_sigma = EstimateNoise(grid);
  const double noise_threshold = options.noise_factor * map.noise_sigma;

  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int i = grid.Index(u, v);
      if (!grid.valid[i]) continue;
      const double z = grid.point_cam[i].z();
      // Missing neighbours (border, no data) take the centre's depth, so
      // the end of the data is not a jump.
      auto at = [&](int du, int dv) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) return z;
        const int j = i + dv * w + du;
        return grid.valid[j] ? grid.point_cam[j].z() : z;
      };
      const double z_ul = at(-1, -1), z_u = at(0, -1), z_ur = at(1, -1);
      const double z_l = at(-1, 0), z_r = at(1, 0);
      const double z_dl = at(-1, 1), z_d = at(0, 1), z_dr = at(1, 1);
      // Sobel / 8: the depth change per pixel.
      const double gu = ((z_ur + 2 * z_r + z_dr) - (z_ul + 2 * z_l + z_dl)) / 8;
      const double gv = ((z_dl + 2 * z_d + z_dr) - (z_ul + 2 * z_u + z_ur)) / 8;
      map.magnitude[i] = static_cast<float>(std::hypot(gu, gv));
      map.direction[i] = static_cast<float>(std::atan2(gv, gu));
    }
  }

  // A jump is a gradient much larger than the pixel footprint and the noise,
  // and also much larger than the surface's gradient a few pixels away on
  // either side across it: a steep surface has a large gradient everywhere,
  // a discontinuity only along a line.
  constexpr double kAside = 3.0;  // pixels, beyond the 3x3 operator's reach
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int i = grid.Index(u, v);
      if (!grid.valid[i]) continue;
      const double magnitude = map.magnitude[i];
      if (options.threshold_override > 0.0) {
        map.is_jump[i] = magnitude > options.threshold_override;
        continue;
      }
      const double floor_threshold =
          std::max(options.footprint_factor *
                       grid.camera.Footprint(grid.point_cam[i].z()),
                   noise_threshold);
      if (!(magnitude > floor_threshold)) continue;
      const double du = kAside * std::cos(map.direction[i]);
      const double dv = kAside * std::sin(map.direction[i]);
      auto aside = [&](double sign) {
        const int uu = static_cast<int>(std::lround(u + sign * du));
        const int vv = static_cast<int>(std::lround(v + sign * dv));
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) return -1.0;
        const int j = grid.Index(uu, vv);
        return grid.valid[j] ? static_cast<double>(map.magnitude[j]) : -1.0;
      };
      // Where one side is missing (image border, no data) the other tells.
      const double ahead = aside(1.0), behind = aside(-1.0);
      const double beside = ahead < 0.0    ? std::max(behind, 0.0)
                            : behind < 0.0 ? ahead
                                           : std::min(ahead, behind);
      map.is_jump[i] =
          magnitude > noise_threshold + options.slope_ratio * beside;
    }
  }
  return map;
}

}  // namespace rangebrep
