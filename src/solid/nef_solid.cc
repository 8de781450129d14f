// The one translation unit that instantiates CGAL's Nef_polyhedron_3
// (exact booleans of solids, issue 5).
// Sorted output: the same solid gives the same text, byte for byte.
#define CGAL_NEF3_SORT_OUTPUT 1

#include "solid/nef_solid.h"

#include <CGAL/IO/Nef_polyhedron_iostream_3.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/convert_nef_polyhedron_to_polygon_mesh.h>
#include <gmpxx.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "geom/exact_geometry.h"
#include "solid/polygon_triangles.h"

namespace rangebrep::solid {

using Nef = CGAL::Nef_polyhedron_3<Kernel>;
using Mesh = CGAL::Surface_mesh<Point3>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct NefSolid::Impl {
  Nef nef;
};

namespace {

NefSolid::Impl* NewImpl(Nef nef) { return new NefSolid::Impl{std::move(nef)}; }

// The soup in canonical order (distinct points).
Soup Canonical(const Soup& soup) {
  std::vector<std::size_t> order(soup.points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return CGAL::compare_xyz(soup.points[a], soup.points[b]) == CGAL::SMALLER;
  });
  Soup out;
  std::vector<std::size_t> renumber(soup.points.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    renumber[order[k]] = k;
    out.points.push_back(soup.points[order[k]]);
  }
  for (const auto& polygon : soup.polygons) {
    std::vector<std::size_t> loop;
    for (std::size_t v : polygon) loop.push_back(renumber[v]);
    std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()),
                loop.end());
    out.polygons.push_back(std::move(loop));
  }
  std::sort(out.polygons.begin(), out.polygons.end());
  return out;
}

}  // namespace

NefSolid::NefSolid() : impl_(NewImpl(Nef())) {}

namespace {

// Six times the signed volume a closed soup bounds.
Kernel::Exact_kernel::FT SixVolume(const Soup& soup) {
  using Exact = Kernel::Exact_kernel;
  std::vector<Exact::Vector_3> exact;
  for (const Point3& p : soup.points) {
    exact.push_back(CGAL::exact(p) - CGAL::ORIGIN);
  }
  Exact::FT six_volume(0);
  for (const auto& polygon : soup.polygons) {
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
      six_volume += CGAL::scalar_product(
          exact[polygon[0]],
          CGAL::cross_product(exact[polygon[k]], exact[polygon[k + 1]]));
    }
  }
  return six_volume;
}

// The soup with a copy of a point for each fan of polygons around it, so
// that every edge is run by one pair of polygons and every point has one
// fan: where surfaces touch at a point or along an edge, each gets its own
// copies. Around an edge run by several pairs, the polygons are taken in
// order of angle about it (exactly), and each one running it b -> a is
// paired with the next running it a -> b: between them is solid.
Soup SplitFans(const Soup& soup) {
  using Vector3 = Kernel::Vector_3;
  // Corners: (polygon, index) numbered consecutively.
  std::vector<std::size_t> first(soup.polygons.size() + 1, 0);
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    first[f + 1] = first[f] + soup.polygons[f].size();
  }
  std::vector<std::size_t> parent(first.back());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&parent](std::size_t c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  auto corner = [&](std::size_t f, std::size_t k) {
    return first[f] + k % soup.polygons[f].size();
  };
  // Each undirected edge's uses: (polygon, index of its first corner).
  std::map<std::pair<std::size_t, std::size_t>,
           std::vector<std::pair<std::size_t, std::size_t>>>
      uses;
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    const auto& loop = soup.polygons[f];
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const std::size_t a = loop[k], b = loop[(k + 1) % loop.size()];
      uses[std::minmax(a, b)].push_back({f, k});
    }
  }
  auto join = [&](std::pair<std::size_t, std::size_t> p,
                  std::pair<std::size_t, std::size_t> q) {
    // p runs a -> b, q runs b -> a: their corners at a and at b are one.
    parent[root(corner(p.first, p.second))] =
        root(corner(q.first, q.second + 1));
    parent[root(corner(p.first, p.second + 1))] =
        root(corner(q.first, q.second));
  };
  for (const auto& [edge, list] : uses) {
    if (list.size() == 2) {
      join(list[0], list[1]);
      continue;
    }
    const auto [a, b] = edge;
    const Vector3 e = soup.points[b] - soup.points[a];
    const Vector3 u = CGAL::cross_product(
        e, e.x() != 0 || e.y() != 0 ? Vector3(0, 0, 1) : Vector3(1, 0, 0));
    const Vector3 w = CGAL::cross_product(e, u);
    struct Use {
      std::pair<std::size_t, std::size_t> at;
      bool forward;  // runs a -> b
      FT x, y;       // its direction into the polygon, about e
    };
    std::vector<Use> around;
    for (const auto& use : list) {
      const auto& loop = soup.polygons[use.first];
      std::vector<Point3> corners;
      for (std::size_t v : loop) corners.push_back(soup.points[v]);
      Kernel::Plane_3 plane;
      LoopPlane(corners, &plane);
      const bool forward = loop[use.second] == a;
      // Into the polygon: left of its edge, n x (its direction).
      const Vector3 into =
          CGAL::cross_product(plane.orthogonal_vector(), forward ? e : -e);
      around.push_back({use, forward, into * u, into * w});
    }
    auto upper = [](const Use& p) { return p.y > 0 || (p.y == 0 && p.x > 0); };
    std::sort(around.begin(), around.end(), [&](const Use& p, const Use& q) {
      if (upper(p) != upper(q)) return upper(p);
      return p.x * q.y - p.y * q.x > 0;
    });
    // b -> a (solid on its side of larger angle) with the next a -> b.
    for (std::size_t k = 0; k < around.size(); ++k) {
      if (around[k].forward) continue;
      const Use& next = around[(k + 1) % around.size()];
      if (!next.forward) {
        throw std::invalid_argument("a surface that bounds no solid");
      }
      join(next.at, around[k].at);
    }
  }
  Soup out;
  out.points.reserve(soup.points.size());
  std::map<std::size_t, std::size_t> copy_of;  // corner class -> point
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    std::vector<std::size_t> loop;
    for (std::size_t k = 0; k < soup.polygons[f].size(); ++k) {
      const auto [it, added] =
          copy_of.emplace(root(corner(f, k)), out.points.size());
      if (added) out.points.push_back(soup.points[soup.polygons[f][k]]);
      loop.push_back(it->second);
    }
    out.polygons.push_back(std::move(loop));
  }
  return out;
}

Nef NefOfManifoldSoup(const Soup& soup) {
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(soup.points, soup.polygons, mesh);
  return Nef(mesh);
}

// Whether every directed edge is run as often as its reverse: the soup
// closes up (however its surfaces touch).
bool ClosesUp(const Soup& soup) {
  std::map<std::pair<std::size_t, std::size_t>, int> uses;
  for (const auto& polygon : soup.polygons) {
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      ++uses[{polygon[k], polygon[(k + 1) % polygon.size()]}];
    }
  }
  for (const auto& [edge, count] : uses) {
    const auto reverse = uses.find({edge.second, edge.first});
    if (reverse == uses.end() || reverse->second != count) return false;
  }
  return true;
}

constexpr std::size_t kMaxParityTriangles = 64;

// The solid a closed, outward soup of triangles bounds, however its
// surface touches itself: the points that an odd number of the tetrahedra
// (apex, triangle) hold, a ray from the apex crossing the surface an odd
// number of times to reach them. Slower than building from a mesh (a
// symmetric difference per triangle), for the soups no mesh takes.
Nef NefByParity(const Soup& soup) {
  const Point3& apex = soup.points[soup.polygons[0][0]];
  std::vector<Nef> level;
  for (const auto& t : soup.polygons) {
    const Point3 &a = soup.points[t[0]], &b = soup.points[t[1]],
                 &c = soup.points[t[2]];
    const CGAL::Orientation turn = CGAL::orientation(apex, a, b, c);
    if (turn == CGAL::COPLANAR) continue;
    Soup tetra;
    tetra.points = {apex, a, b, c};
    // Outward faces of the tetrahedron (0 apex, 1 2 3 the triangle).
    tetra.polygons = turn == CGAL::NEGATIVE
                         ? std::vector<std::vector<std::size_t>>{{1, 2, 3},
                                                                 {0, 2, 1},
                                                                 {0, 3, 2},
                                                                 {0, 1, 3}}
                         : std::vector<std::vector<std::size_t>>{
                               {3, 2, 1}, {0, 1, 2}, {0, 2, 3}, {0, 3, 1}};
    level.push_back(NefOfManifoldSoup(tetra));
  }
  if (level.empty()) return Nef();
  while (level.size() > 1) {
    std::vector<Nef> next;
    for (std::size_t k = 0; k + 1 < level.size(); k += 2) {
      next.push_back(level[k].symmetric_difference(level[k + 1]));
    }
    if (level.size() % 2 == 1) next.push_back(level.back());
    level = std::move(next);
  }
  return level[0].regularization();
}

}  // namespace

NefSolid NefSolid::FromClosedSoup(const Soup& soup) {
  NefSolid out;
  if (soup.polygons.empty()) return out;
  if (!ClosesUp(soup)) {
    throw std::invalid_argument("a surface that bounds no solid (not closed)");
  }
  if (PMP::is_polygon_soup_a_polygon_mesh(soup.polygons)) {
    out.impl_.reset(NewImpl(NefOfManifoldSoup(soup)));
    return out;
  }
  // Closed surfaces that touch at a vertex or an edge (Nef takes no mesh
  // with two copies of a point): the touching points split one copy per
  // fan, then each connected surface made a solid of its own, turned
  // outward, and the solids united.
  Soup split = SplitFans(soup);
  std::vector<std::size_t> parent(split.points.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&parent](std::size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& polygon : split.polygons) {
    for (std::size_t v : polygon) parent[root(v)] = root(polygon[0]);
  }
  std::map<std::size_t, Soup> parts;
  std::map<std::size_t, std::map<std::size_t, std::size_t>> index;
  for (const auto& polygon : split.polygons) {
    const std::size_t r = root(polygon[0]);
    Soup& part = parts[r];
    std::vector<std::size_t> loop;
    for (std::size_t v : polygon) {
      auto [it, added] = index[r].emplace(v, part.points.size());
      if (added) part.points.push_back(split.points[v]);
      loop.push_back(it->second);
    }
    part.polygons.push_back(loop);
  }
  for (auto& [r, part] : parts) {
    auto less = [](const Point3& a, const Point3& b) {
      return CGAL::compare_xyz(a, b) == CGAL::SMALLER;
    };
    std::vector<Point3> sorted = part.points;
    std::sort(sorted.begin(), sorted.end(), less);
    if (!PMP::is_polygon_soup_a_polygon_mesh(part.polygons) ||
        std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      // Touching itself along an edge, or pinched at a point of its own:
      // no mesh takes it, but a closed soup of triangles still bounds a
      // solid.
      // The parity costs a symmetric difference per triangle, and they
      // grow with the triangles' overlaps: small soups only (a fused
      // solid of 700 triangles took over ten minutes).
      const bool triangles = std::all_of(
          soup.polygons.begin(), soup.polygons.end(),
          [](const std::vector<std::size_t>& p) { return p.size() == 3; });
      if (!triangles || soup.polygons.size() > kMaxParityTriangles) {
        throw std::invalid_argument("a surface that bounds no solid");
      }
      NefSolid whole;
      whole.impl_.reset(NewImpl(NefByParity(soup)));
      return whole;
    }
    if (SixVolume(part) < 0) {
      for (auto& polygon : part.polygons) {
        std::reverse(polygon.begin(), polygon.end());
      }
    }
    NefSolid piece;
    piece.impl_.reset(NewImpl(NefOfManifoldSoup(part)));
    out = out.Union(piece);
  }
  return out;
}

NefSolid NefSolid::UnionAll(const std::vector<Soup>& soups) {
  std::vector<NefSolid> level;
  for (const Soup& soup : soups) level.push_back(FromClosedSoup(soup));
  while (level.size() > 1) {
    std::vector<NefSolid> next;
    for (size_t k = 0; k + 1 < level.size(); k += 2) {
      next.push_back(level[k].Union(level[k + 1]));
    }
    if (level.size() % 2 == 1) next.push_back(level.back());
    level = std::move(next);
  }
  return level.empty() ? NefSolid() : level[0];
}

NefSolid NefSolid::Union(const NefSolid& other) const {
  if (IsEmpty()) return other;
  if (other.IsEmpty()) return *this;
  NefSolid out;
  out.impl_.reset(NewImpl(impl_->nef + other.impl_->nef));
  return out;
}

NefSolid NefSolid::Intersection(const NefSolid& other) const {
  NefSolid out;
  if (IsEmpty() || other.IsEmpty()) return out;
  out.impl_.reset(NewImpl(impl_->nef * other.impl_->nef));
  return out;
}

NefSolid NefSolid::Difference(const NefSolid& other) const {
  if (IsEmpty() || other.IsEmpty()) return *this;
  NefSolid out;
  out.impl_.reset(NewImpl(impl_->nef - other.impl_->nef));
  return out;
}

bool NefSolid::IsEmpty() const { return impl_->nef.is_empty(); }

bool NefSolid::Bounds(Point3* lo, Point3* hi) const {
  bool any = false;
  for (auto v = impl_->nef.vertices_begin(); v != impl_->nef.vertices_end();
       ++v) {
    const Point3& p = v->point();
    *lo = any ? Point3(CGAL::min(lo->x(), p.x()), CGAL::min(lo->y(), p.y()),
                       CGAL::min(lo->z(), p.z()))
              : p;
    *hi = any ? Point3(CGAL::max(hi->x(), p.x()), CGAL::max(hi->y(), p.y()),
                       CGAL::max(hi->z(), p.z()))
              : p;
    any = true;
  }
  return any;
}

NefSolid NefSolid::Transformed(const std::array<double, 9>& r,
                               const std::array<double, 3>& t) const {
  if (IsEmpty()) return *this;
  Nef moved = impl_->nef;
  moved.transform(Kernel::Aff_transformation_3(
      r[0], r[1], r[2], t[0], r[3], r[4], r[5], t[1], r[6], r[7], r[8], t[2]));
  NefSolid out;
  out.impl_.reset(NewImpl(std::move(moved)));
  return out;
}

Soup NefSolid::Boundary() const {
  Soup soup;
  if (IsEmpty()) return soup;
  Soup nef;
  CGAL::convert_nef_polyhedron_to_polygon_soup(impl_->nef, nef.points,
                                               nef.polygons, false);
  soup.points = std::move(nef.points);
  // A facet that touches itself at a vertex comes as one cycle through it
  // twice: cut into simple loops there (each a polygon of the facet).
  for (const auto& polygon : nef.polygons) {
    std::vector<std::size_t> path;
    std::map<std::size_t, std::size_t> at;  // vertex -> position in path
    for (std::size_t v : polygon) {
      const auto seen = at.find(v);
      if (seen == at.end()) {
        at[v] = path.size();
        path.push_back(v);
        continue;
      }
      std::vector<std::size_t> loop(path.begin() + seen->second, path.end());
      for (std::size_t k = seen->second + 1; k < path.size(); ++k) {
        at.erase(path[k]);
      }
      path.resize(seen->second + 1);
      if (loop.size() >= 3) soup.polygons.push_back(loop);
    }
    if (path.size() >= 3) soup.polygons.push_back(path);
  }
  // The same solid, the same soup: Nef's order of vertices and facets
  // follows the addresses of its handles (a run's heap), so points are
  // sorted (exactly, by x, y, z), each loop starts at its least point and
  // the loops are sorted.
  soup = Canonical(soup);
  // Where the solid touches itself (at a point, along an edge), a copy of
  // the point per fan: a manifold mesh that every reader takes.
  if (!PMP::is_polygon_soup_a_polygon_mesh(soup.polygons)) {
    return SplitFans(soup);
  }
  return soup;
}

FT NefSolid::Volume() const {
  // The divergence theorem over the boundary's triangles, summed in the
  // exact type (not as a chain of lazy numbers, whose exact evaluation
  // recurses once per term).
  Soup soup;
  if (IsEmpty()) return FT(0);
  CGAL::convert_nef_polyhedron_to_polygon_soup(impl_->nef, soup.points,
                                               soup.polygons, true);
  return FT(SixVolume(soup) / 6);
}

std::vector<bool> NefSolid::Contains(const std::vector<Point3>& points) const {
  std::vector<bool> out;
  for (const Point3& p : points) {
    const Nef::Object_handle located = impl_->nef.locate(p);
    Nef::Volume_const_handle volume;
    Nef::Halffacet_const_handle facet;
    Nef::Halfedge_const_handle edge;
    Nef::Vertex_const_handle vertex;
    if (CGAL::assign(volume, located)) {
      out.push_back(volume->mark());
    } else if (CGAL::assign(facet, located)) {
      out.push_back(facet->mark());
    } else if (CGAL::assign(edge, located)) {
      out.push_back(edge->mark());
    } else {
      out.push_back(CGAL::assign(vertex, located) && vertex->mark());
    }
  }
  return out;
}

std::string NefSolid::Text() const {
  std::ostringstream text;
  Nef copy = impl_->nef;  // CGAL's writer takes a non-const one
  text << copy;
  return text.str();
}

bool LoopPlane(const std::vector<Point3>& corners, Kernel::Plane_3* plane) {
  for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
    if (CGAL::collinear(corners[0], corners[k], corners[k + 1])) continue;
    *plane = Kernel::Plane_3(corners[0], corners[k], corners[k + 1]);
    return true;
  }
  return false;
}

FT RationalFromString(const std::string& text) {
  mpq_class q(text, 10);
  q.canonicalize();
  return FT(q);
}

Point3 ExactPoint(const BRepVertex& vertex) {
  return Point3(RationalFromString(vertex.exact_cam[0]),
                RationalFromString(vertex.exact_cam[1]),
                RationalFromString(vertex.exact_cam[2]));
}

FT SoupVolume(const Soup& soup) { return FT(SixVolume(soup) / 6); }

PolygonMesh RoundedMesh(const Soup& soup) {
  PolygonMesh mesh;
  for (const Point3& p : soup.points) {
    mesh.vertices.emplace_back(geom::RoundToNearest(p.x()),
                               geom::RoundToNearest(p.y()),
                               geom::RoundToNearest(p.z()));
  }
  for (const auto& polygon : soup.polygons) {
    mesh.faces.emplace_back(polygon.begin(), polygon.end());
  }
  return mesh;
}

Soup TriangleSoup(const PolygonMesh& input) {
  // Vertices at one position become one (a file may repeat them; Nef takes
  // no mesh with two vertices at one point).
  PolygonMesh mesh;
  std::map<std::array<double, 3>, int> index_of;
  std::vector<int> index(input.vertices.size());
  for (size_t v = 0; v < input.vertices.size(); ++v) {
    const Eigen::Vector3d& p = input.vertices[v];
    const auto [it, added] =
        index_of.emplace(std::array<double, 3>{p.x(), p.y(), p.z()},
                         static_cast<int>(mesh.vertices.size()));
    if (added) mesh.vertices.push_back(p);
    index[v] = it->second;
  }
  for (const std::vector<int>& face : input.faces) {
    std::vector<int> loop;
    for (int v : face) loop.push_back(index[v]);
    mesh.faces.push_back(loop);
  }
  Soup soup;
  for (const Eigen::Vector3d& p : mesh.vertices) {
    soup.points.emplace_back(p.x(), p.y(), p.z());
  }
  for (const std::vector<int>& face : mesh.faces) {
    if (face.size() == 3) {
      soup.polygons.push_back(
          {std::size_t(face[0]), std::size_t(face[1]), std::size_t(face[2])});
      continue;
    }
    // A polygon of more corners (non-convex, or with holes bridged in):
    // a constrained triangulation in its plane.
    for (const auto& tri : TrianglesOfLoop(mesh.vertices, face)) {
      soup.polygons.push_back(
          {std::size_t(tri[0]), std::size_t(tri[1]), std::size_t(tri[2])});
    }
  }
  return soup;
}

}  // namespace rangebrep::solid
