// The B-rep as a polygon mesh, and its check as a CGAL Surface_mesh before
// it is written (issue 4, "The B-rep and its outputs").
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <list>
#include <map>
#include <stdexcept>

#include "geom/cgal_lock.h"
#include "geom/rounded_loops.h"
#include "rangebrep/brep.h"

namespace rangebrep {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, Epick>;
using Fb0 = CGAL::Constrained_triangulation_face_base_2<Epick>;
using Fb = CGAL::Triangulation_face_base_with_info_2<int, Epick, Fb0>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt =
    CGAL::Constrained_Delaunay_triangulation_2<Epick, Tds,
                                               CGAL::Exact_predicates_tag>;

// Nesting level of every triangle: 0 outside the outer loop, 1 inside it,
// 2 inside a hole, ... (crossing a constrained edge adds one).
void MarkNesting(Cdt* cdt) {
  for (auto f = cdt->all_faces_begin(); f != cdt->all_faces_end(); ++f) {
    f->info() = -1;
  }
  std::list<Cdt::Face_handle> border = {cdt->infinite_face()};
  cdt->infinite_face()->info() = 0;
  while (!border.empty()) {
    std::list<Cdt::Face_handle> queue = {border.front()};
    border.pop_front();
    const int level = queue.front()->info();
    while (!queue.empty()) {
      const Cdt::Face_handle f = queue.front();
      queue.pop_front();
      for (int k = 0; k < 3; ++k) {
        const Cdt::Face_handle n = f->neighbor(k);
        if (n->info() != -1) continue;
        if (cdt->is_constrained({f, k})) {
          n->info() = level + 1;
          border.push_back(n);
        } else {
          n->info() = level;
          queue.push_back(n);
        }
      }
    }
  }
}

// A face as triangles: its constrained Delaunay triangulation (in the
// image, where the face is a plane's one-to-one picture; holes respected),
// and with merge the triangles joined again across their shared edges while
// both ends stay convex (Hertel and Mehlhorn): simple convex polygons cut
// along edges between the face's own exact vertices. CCW seen from the
// sensor, as its loops.
std::vector<std::vector<int>> SplitFace(const BRep& brep, const BRepFace& face,
                                        bool merge) {
  Cdt cdt;
  std::vector<const BRepLoop*> loops = {&face.outer};
  for (const BRepLoop& hole : face.holes) loops.push_back(&hole);
  std::map<int, Cdt::Vertex_handle> handle;
  for (const BRepLoop* loop : loops) {
    for (int v : loop->vertices) {
      const Eigen::Vector2d& uv = brep.vertices[v].uv;
      const Cdt::Vertex_handle h = cdt.insert(Epick::Point_2(uv.x(), uv.y()));
      h->info() = v;
      handle[v] = h;
    }
  }
  for (const BRepLoop* loop : loops) {
    const size_t n = loop->vertices.size();
    for (size_t k = 0; k < n; ++k) {
      cdt.insert_constraint(handle[loop->vertices[k]],
                            handle[loop->vertices[(k + 1) % n]]);
    }
  }
  // Crossing constraints add vertices, coincident points merge them: the
  // exact stage leaves out such faces (RoundedLoopsAreSimple), so this is a
  // B-rep from elsewhere.
  if (cdt.number_of_vertices() != handle.size()) {
    throw std::invalid_argument(
        "BRepToMesh: a face's loops are not simple polygons in the image");
  }
  MarkNesting(&cdt);
  // Polygons as CCW (image axes) cycles; start with the triangles inside.
  std::vector<std::vector<int>> polygons;
  std::map<std::pair<int, int>, int> owner;  // directed edge -> polygon
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() % 2 != 1) continue;
    std::vector<int> triangle = {f->vertex(0)->info(), f->vertex(1)->info(),
                                 f->vertex(2)->info()};
    for (int k = 0; k < 3; ++k) {
      owner[{triangle[k], triangle[(k + 1) % 3]}] =
          static_cast<int>(polygons.size());
    }
    polygons.push_back(triangle);
  }
  auto point = [&](int v) {
    return Epick::Point_2(brep.vertices[v].uv.x(), brep.vertices[v].uv.y());
  };
  auto convex_at = [&](const std::vector<int>& cycle, size_t k) {
    const size_t n = cycle.size();
    return CGAL::orientation(point(cycle[(k + n - 1) % n]), point(cycle[k]),
                             point(cycle[(k + 1) % n])) == CGAL::LEFT_TURN;
  };
  std::vector<std::pair<int, int>> diagonals;
  for (const auto& [edge, p] : owner) {
    if (edge.first < edge.second && owner.count({edge.second, edge.first})) {
      diagonals.push_back(edge);
    }
  }
  std::vector<int> merged_into(polygons.size());
  for (size_t p = 0; p < polygons.size(); ++p) merged_into[p] = p;
  auto find = [&](int p) {
    while (merged_into[p] != p) p = merged_into[p];
    return p;
  };
  if (!merge) diagonals.clear();
  for (const auto& [a, b] : diagonals) {
    const int p = find(owner[{a, b}]), q = find(owner[{b, a}]);
    if (p == q) continue;
    // p holds a -> b, q holds b -> a: join them along it.
    const std::vector<int>& P = polygons[p];
    const std::vector<int>& Q = polygons[q];
    const size_t ia = std::find(P.begin(), P.end(), a) - P.begin();
    const size_t jb = std::find(Q.begin(), Q.end(), b) - Q.begin();
    if (ia == P.size() || jb == Q.size() || P[(ia + 1) % P.size()] != b ||
        Q[(jb + 1) % Q.size()] != a) {
      continue;
    }
    std::vector<int> joined;
    for (size_t k = 0; k < P.size(); ++k) {
      joined.push_back(P[(ia + 1 + k) % P.size()]);  // b ... a
    }
    for (size_t k = 2; k < Q.size(); ++k) {
      joined.push_back(Q[(jb + k) % Q.size()]);  // after a ... before b
    }
    const size_t at_b = 0, at_a = P.size() - 1;
    if (!convex_at(joined, at_a) || !convex_at(joined, at_b)) continue;
    polygons[p] = joined;
    polygons[q].clear();
    merged_into[q] = p;
  }
  std::vector<std::vector<int>> out;
  for (std::vector<int>& polygon : polygons) {
    if (polygon.empty()) continue;
    std::reverse(polygon.begin(), polygon.end());  // the image's v is down
    out.push_back(polygon);
  }
  return out;
}

}  // namespace

namespace geom {

bool RoundedLoopsAreSimple(
    const std::vector<std::vector<Eigen::Vector2d>>& loops) {
  const std::lock_guard<std::recursive_mutex> hold(CgalLock());
  Cdt cdt;
  std::map<std::pair<double, double>, Cdt::Vertex_handle> handle;
  std::vector<std::vector<Cdt::Vertex_handle>> handles;
  for (const auto& loop : loops) {
    handles.emplace_back();
    for (const Eigen::Vector2d& uv : loop) {
      auto [it, added] = handle.try_emplace({uv.x(), uv.y()});
      if (added) it->second = cdt.insert(Epick::Point_2(uv.x(), uv.y()));
      handles.back().push_back(it->second);
    }
    // Within a loop, no point twice (two exact points rounded to one).
    std::vector<Cdt::Vertex_handle> sorted = handles.back();
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      return false;
    }
  }
  for (const auto& loop : handles) {
    if (loop.size() < 3) return false;
    for (size_t k = 0; k < loop.size(); ++k) {
      cdt.insert_constraint(loop[k], loop[(k + 1) % loop.size()]);
    }
  }
  // Crossing edges, or a point on another loop's edge, add vertices.
  return cdt.number_of_vertices() == handle.size();
}

}  // namespace geom

PolygonMesh BRepToMesh(const BRep& brep, std::vector<int>* face_of_polygon,
                       bool triangulate) {
  const std::lock_guard<std::recursive_mutex> hold(geom::CgalLock());
  PolygonMesh mesh;
  for (const BRepVertex& v : brep.vertices)
    mesh.vertices.push_back(v.point_cam);
  if (face_of_polygon != nullptr) face_of_polygon->clear();
  for (size_t f = 0; f < brep.faces.size(); ++f) {
    const BRepFace& face = brep.faces[f];
    std::vector<std::vector<int>> pieces = {face.outer.vertices};
    if (triangulate || !face.holes.empty()) {
      pieces = SplitFace(brep, face, /*merge=*/!triangulate);
    }
    for (std::vector<int>& piece : pieces) {
      mesh.faces.push_back(std::move(piece));
      if (face_of_polygon != nullptr) {
        face_of_polygon->push_back(static_cast<int>(f));
      }
    }
  }
  return mesh;
}

std::string CheckBRepMesh(const BRep& brep, const PolygonMesh& mesh,
                          const std::vector<int>& face_of_polygon) {
  const std::lock_guard<std::recursive_mutex> hold(geom::CgalLock());
  using Mesh = CGAL::Surface_mesh<Epick::Point_3>;
  Mesh surface;
  std::vector<Mesh::Vertex_index> index;
  for (const Eigen::Vector3d& p : mesh.vertices) {
    index.push_back(surface.add_vertex(Epick::Point_3(p.x(), p.y(), p.z())));
  }
  double scale = 1.0;
  for (const Eigen::Vector3d& p : mesh.vertices) {
    scale = std::max(scale, p.cwiseAbs().maxCoeff());
  }
  char text[160];
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    std::vector<Mesh::Vertex_index> loop;
    for (int v : mesh.faces[f]) loop.push_back(index[v]);
    if (surface.add_face(loop) == Mesh::null_face()) {
      std::snprintf(text, sizeof text,
                    "polygon %zu (of face %d) makes a non-manifold or "
                    "misoriented edge",
                    f, face_of_polygon[f]);
      return text;
    }
    const BRepFace& face = brep.faces[face_of_polygon[f]];
    for (int v : mesh.faces[f]) {
      const double off = face.normal_cam.dot(mesh.vertices[v]) + face.d;
      if (std::abs(off) > 1e-9 * scale) {
        std::snprintf(text, sizeof text,
                      "vertex %d is %.3g off the plane of face %d", v, off,
                      face_of_polygon[f]);
        return text;
      }
    }
  }
  if (!surface.is_valid(false)) return "the mesh is not a valid Surface_mesh";
  return "";
}

}  // namespace rangebrep
