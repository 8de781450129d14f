// A boundary's polygons gathered into faces with loops; see face_loops.h.
#include "solid/face_loops.h"

#include <Eigen/Geometry>
#include <map>
#include <numeric>

namespace rangebrep::solid {

using Plane3 = Kernel::Plane_3;

std::vector<LoopFace> FacesOfBoundary(const Soup& boundary) {
  const std::size_t n = boundary.polygons.size();
  std::vector<Plane3> planes(n);
  std::vector<bool> planar(n, false);
  for (std::size_t f = 0; f < n; ++f) {
    std::vector<Point3> corners;
    for (std::size_t v : boundary.polygons[f]) {
      corners.push_back(boundary.points[v]);
    }
    planar[f] = LoopPlane(corners, &planes[f]);
  }
  // Polygons of one plane that share an edge: one face.
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&parent](std::size_t f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>> users;
  for (std::size_t f = 0; f < n; ++f) {
    const auto& loop = boundary.polygons[f];
    for (std::size_t k = 0; k < loop.size(); ++k) {
      users[std::minmax(loop[k], loop[(k + 1) % loop.size()])].push_back(f);
    }
  }
  for (const auto& [edge, list] : users) {
    if (list.size() == 2 && planar[list[0]] && planar[list[1]] &&
        planes[list[0]] == planes[list[1]]) {
      parent[root(list[0])] = root(list[1]);
    }
  }
  std::map<std::size_t, std::size_t> face_of_root;
  std::vector<LoopFace> faces;
  for (std::size_t f = 0; f < n; ++f) {
    auto [it, added] = face_of_root.emplace(root(f), faces.size());
    if (added) faces.emplace_back();
    faces[it->second].polygons.push_back(f);
  }
  for (LoopFace& face : faces) {
    // Its edges run once: those run both ways lie between its polygons.
    std::multimap<std::size_t, std::size_t> next;
    for (std::size_t f : face.polygons) {
      const auto& loop = boundary.polygons[f];
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const std::size_t a = loop[k], b = loop[(k + 1) % loop.size()];
        auto back = next.end();
        for (auto [it, end] = next.equal_range(b); it != end; ++it) {
          if (it->second == a) back = it;
        }
        if (back != next.end()) {
          next.erase(back);
        } else {
          next.emplace(a, b);
        }
      }
    }
    const Eigen::Vector3d normal(CGAL::to_double(planes[face.polygons[0]].a()),
                                 CGAL::to_double(planes[face.polygons[0]].b()),
                                 CGAL::to_double(planes[face.polygons[0]].c()));
    double outer_area = -1.0;
    while (!next.empty()) {
      std::vector<std::size_t> loop;
      auto it = next.begin();
      const std::size_t start = it->first;
      while (it != next.end()) {
        loop.push_back(it->first);
        const std::size_t to = it->second;
        next.erase(it);
        if (to == start) break;
        it = next.find(to);
      }
      // Seen from outside, the outer loop turns CCW, holes CW.
      Eigen::Vector3d twice_area = Eigen::Vector3d::Zero();
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const Point3& p = boundary.points[loop[k]];
        const Point3& q = boundary.points[loop[(k + 1) % loop.size()]];
        twice_area +=
            Eigen::Vector3d(CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                            CGAL::to_double(p.z()))
                .cross(Eigen::Vector3d(CGAL::to_double(q.x()),
                                       CGAL::to_double(q.y()),
                                       CGAL::to_double(q.z())));
      }
      const double area = twice_area.dot(normal);
      if (area > outer_area) {
        if (!face.outer.empty()) face.holes.push_back(face.outer);
        face.outer = std::move(loop);
        outer_area = area;
      } else {
        face.holes.push_back(std::move(loop));
      }
    }
  }
  return faces;
}

}  // namespace rangebrep::solid
