// Planar polygons with bridged holes as triangles (polygon_triangles.h).
#include "solid/polygon_triangles.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <Eigen/Geometry>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <stdexcept>

namespace rangebrep::solid {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<
    K, CGAL::Triangulation_face_base_with_info_2<int, K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact predicates only: crossing constraints are refused, not computed.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<
    K, Tds, CGAL::No_constraint_intersection_tag>;

// Each face's nesting level: how many constraints a path from outside
// crosses to reach it (CGAL's polygon-with-holes recipe).
void MarkNesting(Cdt* cdt) {
  for (auto f = cdt->all_faces_begin(); f != cdt->all_faces_end(); ++f) {
    f->info() = -1;
  }
  std::deque<std::pair<Cdt::Face_handle, int>> seeds = {
      {cdt->infinite_face(), 0}};
  while (!seeds.empty()) {
    auto [start, level] = seeds.front();
    seeds.pop_front();
    if (start->info() != -1) continue;
    std::deque<Cdt::Face_handle> queue = {start};
    start->info() = level;
    while (!queue.empty()) {
      const Cdt::Face_handle f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        const Cdt::Face_handle n = f->neighbor(i);
        if (n->info() != -1) continue;
        if (cdt->is_constrained({f, i})) {
          seeds.push_back({n, level + 1});
        } else {
          n->info() = level;
          queue.push_back(n);
        }
      }
    }
  }
}

}  // namespace

std::vector<std::array<int, 3>> TrianglesOfLoop(
    const std::vector<Eigen::Vector3d>& points, const std::vector<int>& loop) {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // Newell's
  for (size_t k = 0; k < loop.size(); ++k) {
    normal += points[loop[k]].cross(points[loop[(k + 1) % loop.size()]]);
  }
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(normal[k]) > std::abs(normal[axis])) axis = k;
  }
  auto plane_point = [&](int v) {
    return K::Point_2(points[v][(axis + 1) % 3], points[v][(axis + 2) % 3]);
  };
  std::set<std::pair<int, int>> edges;
  for (size_t k = 0; k < loop.size(); ++k) {
    edges.insert({loop[k], loop[(k + 1) % loop.size()]});
  }
  Cdt cdt;
  std::map<int, Cdt::Vertex_handle> handle;
  for (int v : loop) {
    if (handle.count(v) > 0) continue;
    handle[v] = cdt.insert(plane_point(v));
    handle[v]->info() = v;
  }
  try {
    for (const auto& [a, b] : edges) {
      // A cut run both ways joins a hole to the outer loop: not a side.
      if (a == b || edges.count({b, a}) > 0) continue;
      cdt.insert_constraint(handle[a], handle[b]);
    }
  } catch (const std::exception&) {
    throw std::invalid_argument("a face whose sides cross");
  }
  MarkNesting(&cdt);
  std::vector<std::array<int, 3>> out;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() % 2 != 1) continue;
    std::array<int, 3> tri = {f->vertex(0)->info(), f->vertex(1)->info(),
                              f->vertex(2)->info()};
    const Eigen::Vector3d n = (points[tri[1]] - points[tri[0]])
                                  .cross(points[tri[2]] - points[tri[0]]);
    if (n.dot(normal) < 0) std::swap(tri[1], tri[2]);
    out.push_back(tri);
  }
  return out;
}

}  // namespace rangebrep::solid
