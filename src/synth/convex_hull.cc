// The convex hull of points as a polyhedron with polygonal faces: the only
// CGAL translation unit of the synth stage (DESIGN.md keeps CGAL out of
// headers and in few, slow-to-compile files).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

#include "geom/cgal_lock.h"
#include "rangebrep/synth.h"

namespace rangebrep {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangle = std::array<std::size_t, 3>;

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// True when the points span 3D (exact predicates on the given doubles).
bool SpansSpace(const std::vector<Point>& p) {
  size_t i1 = 1;
  while (i1 < p.size() && p[i1] == p[0]) ++i1;
  size_t i2 = i1 + 1;
  while (i2 < p.size() && CGAL::collinear(p[0], p[i1], p[i2])) ++i2;
  size_t i3 = i2 + 1;
  while (i3 < p.size() && CGAL::coplanar(p[0], p[i1], p[i2], p[i3])) ++i3;
  return i3 < p.size();
}

}  // namespace

Polyhedron MakeConvexHull(const std::vector<Eigen::Vector3d>& points) {
  const std::lock_guard<std::recursive_mutex> hold(geom::CgalLock());
  std::vector<Point> input;
  for (const auto& q : points) {
    if (!q.allFinite()) {
      throw std::invalid_argument("hull point is not finite");
    }
    input.emplace_back(q.x(), q.y(), q.z());
  }
  if (input.size() < 4 || !SpansSpace(input)) {
    throw std::invalid_argument(
        "hull points are all coplanar (need 4 points not in one plane)");
  }
  std::vector<Point> hull_points;
  std::vector<Triangle> triangles;
  CGAL::convex_hull_3(input.begin(), input.end(), hull_points, triangles);

  // Merge neighbouring triangles whose fourth point lies exactly in their
  // plane: on a convex hull these groups are exactly the polygonal faces.
  std::map<std::pair<std::size_t, std::size_t>, int> edge_triangle;
  for (size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      edge_triangle[{triangles[t][k], triangles[t][(k + 1) % 3]}] =
          static_cast<int>(t);
    }
  }
  std::vector<int> parent(triangles.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    for (int k = 0; k < 3; ++k) {
      auto it = edge_triangle.find({tri[(k + 1) % 3], tri[k]});
      if (it == edge_triangle.end()) {
        throw std::logic_error("convex hull is not closed");
      }
      const Triangle& other = triangles[it->second];
      std::size_t apex = other[0];
      for (std::size_t v : other) {
        if (v != tri[k] && v != tri[(k + 1) % 3]) apex = v;
      }
      if (CGAL::coplanar(hull_points[tri[0]], hull_points[tri[1]],
                         hull_points[tri[2]], hull_points[apex])) {
        parent[Find(parent, static_cast<int>(t))] = Find(parent, it->second);
      }
    }
  }

  // Each group's boundary, chained into one CCW loop (triangles come
  // outward-oriented, so their boundary edges run CCW seen from outside).
  Polyhedron hull;
  std::map<int, std::map<std::size_t, std::size_t>> boundary;  // root: a->b
  std::vector<int> group_order;
  for (size_t t = 0; t < triangles.size(); ++t) {
    const int root = Find(parent, static_cast<int>(t));
    if (!boundary.count(root)) group_order.push_back(root);
    auto& next = boundary[root];
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      if (Find(parent, edge_triangle.at({b, a})) != root) next[a] = b;
    }
  }
  std::vector<std::vector<std::size_t>> faces;
  std::vector<bool> used(hull_points.size(), false);
  for (int root : group_order) {
    const auto& next = boundary[root];
    std::vector<std::size_t> loop;
    const std::size_t start = next.begin()->first;
    std::size_t v = start;
    do {
      loop.push_back(v);
      v = next.at(v);
    } while (v != start && loop.size() <= next.size());
    // Points strictly inside an edge are no corners.
    std::vector<std::size_t> face;
    for (size_t i = 0; i < loop.size(); ++i) {
      const Point& a = hull_points[loop[(i + loop.size() - 1) % loop.size()]];
      const Point& b = hull_points[loop[i]];
      const Point& c = hull_points[loop[(i + 1) % loop.size()]];
      if (CGAL::collinear(a, b, c)) continue;
      used[loop[i]] = true;
      face.push_back(loop[i]);
    }
    faces.push_back(std::move(face));
  }
  // Vertices in the hull's order, those used by a face only.
  std::vector<int> new_index(hull_points.size(), -1);
  for (size_t i = 0; i < hull_points.size(); ++i) {
    if (!used[i]) continue;
    new_index[i] = static_cast<int>(hull.vertices.size());
    const Point& q = hull_points[i];
    hull.vertices.emplace_back(q.x(), q.y(), q.z());
  }
  for (const auto& face : faces) {
    PolyFace f;
    for (std::size_t i : face) f.outer.push_back(new_index[i]);
    hull.faces.push_back(std::move(f));
  }
  // The output's orientation is not the same for every input (a lone
  // tetrahedron comes inward): make it outward by the signed volume.
  double six_volume = 0.0;
  for (const PolyFace& f : hull.faces) {
    const Eigen::Vector3d& a = hull.vertices[f.outer[0]];
    for (size_t i = 1; i + 1 < f.outer.size(); ++i) {
      six_volume +=
          a.dot(hull.vertices[f.outer[i]].cross(hull.vertices[f.outer[i + 1]]));
    }
  }
  if (six_volume < 0) {
    for (PolyFace& f : hull.faces) std::reverse(f.outer.begin(), f.outer.end());
  }
  return hull;
}

}  // namespace rangebrep
