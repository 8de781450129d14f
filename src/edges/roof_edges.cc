// Roof edge map (thesis 3.2.4): the largest angle between surface normals
// across a pixel, and roof pixels next to jumps removed (figure 3.7).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rangebrep/edges.h"

namespace rangebrep {

void RoofEdgeOptions::Check() const {
  if (radius < 0 || radius > 50) {
    throw std::invalid_argument("roof edges: radius must be 0 to 50");
  }
  if (!(angle_deg > 0.0 && angle_deg < 90.0)) {
    throw std::invalid_argument("roof edges: angle_deg must be in (0, 90)");
  }
  if (jump_clearance < 0 || jump_clearance > 20) {
    throw std::invalid_argument("roof edges: jump_clearance must be 0 to 20");
  }
}

RoofEdgeMap DetectRoofEdges(const NormalMap& normals, const JumpEdgeMap& jumps,
                            int normal_window, const RoofEdgeOptions& options) {
  options.Check();
  const int w = normals.width, h = normals.height;
  // The windows of normals r apart on either side do not overlap, so at the
  // crest they see the two faces whole.
  const int r =
      options.radius > 0 ? options.radius : std::max(1, normal_window / 2);
  const int rd = std::max(1, static_cast<int>(std::lround(r / std::sqrt(2.0))));
  const int offsets[4][2] = {{r, 0}, {0, r}, {rd, rd}, {rd, -rd}};
  RoofEdgeMap map;
  map.width = w;
  map.height = h;
  const size_t n = static_cast<size_t>(w) * h;
  map.magnitude_deg.assign(n, 0.0f);
  map.is_roof_raw.assign(n, 0);
  map.is_roof.assign(n, 0);
  const float cos_threshold =
      static_cast<float>(std::cos(options.angle_deg * M_PI / 180.0));

  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if (!normals.has_normal[i]) continue;
      float min_dot = 1.0f;
      auto normal_at = [&](int uu, int vv) -> const Eigen::Vector3f* {
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) return nullptr;
        const int j = vv * w + uu;
        return normals.has_normal[j] ? &normals.normal_cam[j] : nullptr;
      };
      for (const auto& o : offsets) {
        const Eigen::Vector3f* a = normal_at(u - o[0], v - o[1]);
        const Eigen::Vector3f* b = normal_at(u + o[0], v + o[1]);
        const Eigen::Vector3f& c = normals.normal_cam[i];
        // Across the pixel when both sides have normals, else against it.
        if (a && b) {
          min_dot = std::min(min_dot, a->dot(*b));
        } else if (a || b) {
          min_dot = std::min(min_dot, (a ? a : b)->dot(c));
        }
      }
      map.magnitude_deg[i] = static_cast<float>(
          std::acos(std::clamp(min_dot, -1.0f, 1.0f)) * 180.0 / M_PI);
      map.is_roof_raw[i] = min_dot < cos_threshold;
    }
  }

  // A jump pixel within the clearance means the normal discontinuity is the
  // jump's own (background behind an object), not a roof.
  const int c = options.jump_clearance;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if (!map.is_roof_raw[i]) continue;
      bool near_jump = false;
      for (int dv = -c; dv <= c && !near_jump; ++dv) {
        for (int du = -c; du <= c; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
          if (jumps.is_jump[vv * w + uu]) {
            near_jump = true;
            break;
          }
        }
      }
      map.is_roof[i] = !near_jump;
    }
  }
  return map;
}

}  // namespace rangebrep
