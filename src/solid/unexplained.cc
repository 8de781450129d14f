// Measured pixels a view's B-rep leaves unexplained (see unexplained.h).
// The occupied-or-hidden solid must hold every measured point: where the
// segmentation lost or shrank a face (a face seen nearly edge-on keeps few
// of its pixels), sweeping only the faces would cut the object.
#include "solid/unexplained.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace rangebrep::solid {
namespace {

// The pixel-weighted median of the faces' noise (0 without faces).
double TypicalNoise(const BRep& brep) {
  std::vector<std::pair<double, int>> rms;
  long total = 0;
  for (const BRepFace& face : brep.faces) {
    rms.push_back({face.rms_residual, face.pixel_count});
    total += face.pixel_count;
  }
  std::sort(rms.begin(), rms.end());
  long seen = 0;
  for (const auto& [value, pixels] : rms) {
    seen += pixels;
    if (2 * seen >= total) return value;
  }
  return 0.0;
}

// Image points in units of 1/1024 pixel: patch corners are small
// rationals, which keeps the exact arithmetic of the sweep cheap.
using Fixed = Eigen::Matrix<int64_t, 2, 1>;
constexpr double kUnitsPerPixel = 1024.0;

int64_t Cross(const Fixed& o, const Fixed& a, const Fixed& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// The convex hull, CCW, of the points (Andrew's monotone chain; exact).
std::vector<Fixed> Hull(std::vector<Fixed> points) {
  std::sort(points.begin(), points.end(), [](const Fixed& a, const Fixed& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  std::vector<Fixed> hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

double AreaInPixels(const std::vector<Fixed>& hull) {
  int64_t twice = 0;
  for (size_t i = 0; i < hull.size(); ++i) {
    const Fixed& a = hull[i];
    const Fixed& b = hull[(i + 1) % hull.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice / (kUnitsPerPixel * kUnitsPerPixel);
}

// The convex hull of the squares of pixels (u, v).
std::vector<Fixed> SquaresHull(const std::vector<Eigen::Vector2i>& px) {
  std::vector<Fixed> corners;
  const int64_t half = kUnitsPerPixel / 2;
  for (const Eigen::Vector2i& p : px) {
    for (const int64_t du : {-half, half}) {
      for (const int64_t dv : {-half, half}) {
        corners.push_back({p.x() * 2 * half + du, p.y() * 2 * half + dv});
      }
    }
  }
  return Hull(std::move(corners));
}

// The hull widened by margin_px on every side (each corner moved along its
// bisector; the hull of squares has no angle below 90 degrees), on the
// 1/1024 pixel grid, as image points: hulls that would touch at a corner or
// along an edge overlap instead, so their union bounds a manifold solid.
std::vector<Eigen::Vector2d> Widened(const std::vector<Fixed>& hull,
                                     double margin_px) {
  const size_t n = hull.size();
  std::vector<Fixed> moved;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d c = hull[i].cast<double>();
    const Eigen::Vector2d e1 =
        (c - hull[(i + n - 1) % n].cast<double>()).normalized();
    const Eigen::Vector2d e2 =
        (hull[(i + 1) % n].cast<double>() - c).normalized();
    // Outward normals of a CCW polygon: the edge direction turned right.
    const Eigen::Vector2d n1(e1.y(), -e1.x()), n2(e2.y(), -e2.x());
    const Eigen::Vector2d out =
        c + margin_px * kUnitsPerPixel * (n1 + n2) / (1.0 + n1.dot(n2));
    moved.push_back({std::llround(out.x()), std::llround(out.y())});
  }
  std::vector<Eigen::Vector2d> uv;
  for (const Fixed& c : Hull(std::move(moved))) {
    uv.push_back(c.cast<double>() / kUnitsPerPixel);
  }
  return uv;
}

// Hulls of the pixels, halved across their longer side until each hull is
// at most half as large again as its pixels (or one pixel thick).
void SplitIntoPatches(std::vector<Eigen::Vector2i> px,
                      std::vector<std::vector<Fixed>>* hulls) {
  std::vector<Fixed> hull = SquaresHull(px);
  Eigen::Vector2i lo = px[0], hi = px[0];
  for (const Eigen::Vector2i& p : px) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const int axis = hi.x() - lo.x() >= hi.y() - lo.y() ? 0 : 1;
  if (AreaInPixels(hull) <= 1.5 * px.size() + 2.0 || hi[axis] == lo[axis]) {
    hulls->push_back(std::move(hull));
    return;
  }
  const int middle = (lo[axis] + hi[axis]) / 2;
  std::vector<Eigen::Vector2i> low, high;
  for (const Eigen::Vector2i& p : px) {
    (p[axis] <= middle ? low : high).push_back(p);
  }
  SplitIntoPatches(std::move(low), hulls);
  SplitIntoPatches(std::move(high), hulls);
}

// Whether some edge of one convex polygon (CCW) has the other wholly
// beyond it by more than a grid step (exact on the 1/1024 pixel grid).
bool Apart(const std::vector<Eigen::Vector2d>& a,
           const std::vector<Eigen::Vector2d>& b) {
  for (const auto* p : {&a, &b}) {
    const auto& edges = *p;
    const auto& other = p == &a ? b : a;
    for (size_t i = 0; i < edges.size(); ++i) {
      const Eigen::Vector2d& s = edges[i];
      const Eigen::Vector2d d = edges[(i + 1) % edges.size()] - s;
      const double length = d.norm();
      bool beyond = true;
      for (const Eigen::Vector2d& q : other) {
        // Right of a CCW edge is outside.
        const double cross = d.x() * (q - s).y() - d.y() * (q - s).x();
        beyond = beyond && cross < -length / kUnitsPerPixel;
      }
      if (beyond) return true;
    }
  }
  return false;
}

}  // namespace

std::vector<UnexplainedPatch> FindUnexplainedPatches(
    const BRep& brep, const PointGrid& measured, int support_face,
    const ViewSolidOptions& options) {
  std::vector<UnexplainedPatch> patches;
  const int w = measured.width, h = measured.height;
  if (w == 0 || h == 0) return patches;
  const std::vector<int> face_at = RenderBRepLabels(brep, measured.camera);
  const double noise = TypicalNoise(brep);
  const double k = options.unexplained_sigmas;
  // Signed distance in front of face f's plane (its normal faces the
  // sensor) and the tolerance there.
  auto in_front = [&brep](int f, const Eigen::Vector3d& p) {
    const BRepFace& face = brep.faces[f];
    return face.normal_cam.dot(p) + face.d;
  };
  auto tolerance = [&](int f) {
    return k * std::max(brep.faces[f].rms_residual, noise) +
           measured.depth_step;
  };
  std::vector<uint8_t> unexplained(measured.point_cam.size(), 0);
  for (size_t i = 0; i < unexplained.size(); ++i) {
    if (!measured.valid[i]) continue;
    const Eigen::Vector3d& p = measured.point_cam[i];
    const int f = face_at[i] - 1;
    if (f >= 0 && f != support_face) {
      unexplained[i] = in_front(f, p) > tolerance(f);
    } else if (support_face >= 0) {
      // Off the support plane towards the sensor: something stands there.
      unexplained[i] = in_front(support_face, p) > tolerance(support_face);
    } else {
      unexplained[i] = f < 0;
    }
  }
  // 8-connected groups.
  std::vector<int> stack;
  for (int start = 0; start < w * h; ++start) {
    if (unexplained[start] != 1) continue;
    std::vector<Eigen::Vector2i> px;
    double nearest = HUGE_VAL;
    unexplained[start] = 2;
    stack.push_back(start);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int u = i % w, v = i / w;
      px.push_back({u, v});
      nearest = std::min(nearest, measured.point_cam[i].z());
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
          const int j = vv * w + uu;
          if (unexplained[j] == 1) {
            unexplained[j] = 2;
            stack.push_back(j);
          }
        }
      }
    }
    if (static_cast<int>(px.size()) < options.unexplained_min_pixels) continue;
    double front_z = nearest - (k * noise + measured.depth_step);
    if (measured.camera.IsPinhole() && !(front_z > 0.5 * nearest)) {
      front_z = 0.5 * nearest;  // in front of the sensor
    }
    // On the 1/1024 unit grid too, rounded towards the sensor.
    front_z = std::floor(front_z * 1024.0) / 1024.0;
    std::vector<std::vector<Fixed>> hulls;
    SplitIntoPatches(px, &hulls);
    for (size_t k = 0; k < hulls.size(); ++k) {
      patches.push_back({Widened(hulls[k], 0.125), front_z,
                         k == 0 ? static_cast<int>(px.size()) : 0});
    }
  }
  // Layers: each patch in the first layer none of whose patches it meets.
  std::vector<std::vector<const UnexplainedPatch*>> layers;
  for (UnexplainedPatch& patch : patches) {
    size_t l = 0;
    while (l < layers.size() &&
           std::any_of(layers[l].begin(), layers[l].end(),
                       [&patch](const UnexplainedPatch* other) {
                         return !Apart(patch.hull_uv, other->hull_uv);
                       })) {
      ++l;
    }
    if (l == layers.size()) layers.emplace_back();
    layers[l].push_back(&patch);
    patch.layer = static_cast<int>(l);
  }
  return patches;
}

}  // namespace rangebrep::solid
