#include "rangebrep/render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rangebrep {
namespace {

using Loop3 = std::vector<Eigen::Vector3d>;

// Sutherland-Hodgman clip of one loop to the half-space plane.X + w >= 0.
// Clipping each loop alone keeps the even-odd parity of the face inside it.
Loop3 Clip(const Loop3& loop, const Eigen::Vector4d& plane) {
  Loop3 out;
  const size_t n = loop.size();
  auto side = [&](const Eigen::Vector3d& p) {
    return plane.head<3>().dot(p) + plane.w();
  };
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = loop[i];
    const Eigen::Vector3d& b = loop[(i + 1) % n];
    const double sa = side(a), sb = side(b);
    if (sa >= 0) out.push_back(a);
    if ((sa >= 0) != (sb >= 0)) {
      // From the lexicographically smaller end, so two faces sharing the
      // edge (running it opposite ways) get the very same point.
      const bool a_first = std::lexicographical_compare(a.data(), a.data() + 3,
                                                        b.data(), b.data() + 3);
      out.push_back(a_first ? Eigen::Vector3d(a + sa / (sa - sb) * (b - a))
                            : Eigen::Vector3d(b + sb / (sb - sa) * (a - b)));
    }
  }
  return out;
}

// The half-spaces of the view frustum widened by a pixel: clipping to them
// keeps every projected coordinate small, however far the face reaches
// (behind a pinhole camera, points cannot be projected at all).
std::vector<Eigen::Vector4d> FrustumPlanes(const Camera& camera,
                                           double min_depth) {
  std::vector<Eigen::Vector4d> planes;
  if (camera.IsPinhole()) planes.emplace_back(0.0, 0.0, 1.0, -min_depth);
  // Image lines a*u + b*v + c = 0 with the image on their positive side.
  for (const Eigen::Vector3d& line :
       {Eigen::Vector3d(1, 0, 1), Eigen::Vector3d(-1, 0, camera.width),
        Eigen::Vector3d(0, 1, 1), Eigen::Vector3d(0, -1, camera.height)}) {
    planes.push_back(camera.ViewingPlane(line));
  }
  return planes;
}

struct Edge2 {
  Eigen::Vector2d a, b;
};

}  // namespace

void RenderOptions::Check() const {
  if (!(min_depth >= 0.0) || !std::isfinite(min_depth)) {
    throw std::invalid_argument("render option min_depth must be >= 0");
  }
}

Eigen::Vector3d NewellNormal(const std::vector<Eigen::Vector3d>& loop) {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  const size_t n = loop.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = loop[i];
    const Eigen::Vector3d& b = loop[(i + 1) % n];
    normal.x() += (a.y() - b.y()) * (a.z() + b.z());
    normal.y() += (a.z() - b.z()) * (a.x() + b.x());
    normal.z() += (a.x() - b.x()) * (a.y() + b.y());
  }
  return normal;
}

RenderResult RenderFaces(const std::vector<RenderFace>& faces,
                         const Camera& camera, const RenderOptions& options) {
  options.Check();
  camera.Check();
  RenderResult result;
  result.width = camera.width;
  result.height = camera.height;
  const size_t n_pixels = static_cast<size_t>(camera.width) * camera.height;
  result.depth.assign(n_pixels, std::numeric_limits<double>::quiet_NaN());
  result.face.assign(n_pixels, -1);
  std::vector<double> crossings;
  const std::vector<Eigen::Vector4d> frustum =
      FrustumPlanes(camera, std::max(options.min_depth, 1e-9));

  for (size_t f = 0; f < faces.size(); ++f) {
    const RenderFace& face = faces[f];
    if (face.loops.empty() || face.loops[0].size() < 3) continue;
    const Eigen::Vector3d normal = NewellNormal(face.loops[0]);
    const double norm = normal.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) continue;
    const Eigen::Vector3d n = normal / norm;
    // Plane through the loop's centroid: robust to slightly non-planar input.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& p : face.loops[0]) centroid += p;
    centroid /= static_cast<double>(face.loops[0].size());
    const double d = -n.dot(centroid);
    // Front faces have the sensor on their outer side.
    const bool front = camera.IsPinhole() ? d > 0.0 : n.z() < 0.0;
    if (options.front_faces_only && !front) continue;

    // The face's loops in the image, clipped to the view frustum.
    std::vector<Edge2> edges;
    double v_min = std::numeric_limits<double>::infinity();
    double v_max = -v_min;
    for (const Loop3& loop_cam : face.loops) {
      Loop3 loop = loop_cam;
      for (const Eigen::Vector4d& plane : frustum) {
        if (loop.size() < 3) break;
        loop = Clip(loop, plane);
      }
      if (loop.size() < 3) continue;
      for (size_t i = 0; i < loop.size(); ++i) {
        Edge2 e{camera.Project(loop[i]),
                camera.Project(loop[(i + 1) % loop.size()])};
        if (!e.a.allFinite() || !e.b.allFinite()) continue;
        v_min = std::min(v_min, e.a.y());
        v_max = std::max(v_max, e.a.y());
        edges.push_back(e);
      }
    }
    if (edges.empty()) continue;
    const int row_begin = std::max(0, static_cast<int>(std::ceil(v_min)));
    const int row_end =
        std::min(camera.height - 1, static_cast<int>(std::floor(v_max)));

    for (int v = row_begin; v <= row_end; ++v) {
      // Even-odd scanline: pixel u is inside when an odd number of edges
      // cross the row to its right (the half-open rule of PNPOLY, so a pixel
      // centre on an edge shared by two faces goes to exactly one of them).
      // Each crossing is computed from the edge's upper end, so a face
      // sharing the edge the other way round gets the same value.
      crossings.clear();
      for (const Edge2& e : edges) {
        if ((e.a.y() > v) == (e.b.y() > v)) continue;
        const bool a_up = e.a.y() < e.b.y();
        const Eigen::Vector2d& up = a_up ? e.a : e.b;
        const Eigen::Vector2d& down = a_up ? e.b : e.a;
        crossings.push_back(up.x() + (v - up.y()) * (down.x() - up.x()) /
                                         (down.y() - up.y()));
      }
      std::sort(crossings.begin(), crossings.end());
      for (size_t k = 0; k + 1 < crossings.size(); k += 2) {
        const int u_begin =
            std::max(0, static_cast<int>(std::floor(crossings[k])) + 1);
        const int u_end =
            std::min(camera.width - 1,
                     static_cast<int>(std::ceil(crossings[k + 1])) - 1);
        for (int u = u_begin - 1; u <= u_end; ++u) {
          // Exact form of crossings[k] <= u < crossings[k + 1].
          if (u < 0 || !(crossings[k] <= u && u < crossings[k + 1])) continue;
          const Ray ray = camera.RayThrough(Eigen::Vector2d(u, v));
          const double denom = n.dot(ray.direction_cam);
          if (denom == 0.0) continue;  // seen exactly edge-on
          const double t = -(n.dot(ray.origin_cam) + d) / denom;
          const double depth = ray.origin_cam.z() + t * ray.direction_cam.z();
          if (!(depth >= options.min_depth) || !std::isfinite(depth)) continue;
          const size_t i = static_cast<size_t>(v) * camera.width + u;
          if (result.face[i] < 0 || depth < result.depth[i]) {
            result.depth[i] = depth;
            result.face[i] = static_cast<int>(f);
          }
        }
      }
    }
  }
  return result;
}

}  // namespace rangebrep
