// The convex cells of an arrangement of planes in a box (issue 5), built
// by cutting every cell by every plane in turn; see plane_cells.h.
#include "solid/plane_cells.h"

#include <CGAL/intersections.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>

namespace rangebrep::solid {
namespace {

using Vector3 = Kernel::Vector_3;

std::vector<int> Shared(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(),
                        std::back_inserter(out));
  return out;
}

std::optional<Point3> MeetingPoint(const Plane3& a, const Plane3& b,
                                   const Plane3& c) {
  const auto meet = CGAL::intersection(a, b, c);
  if (!meet) return std::nullopt;
  if (const Point3* p = boost::get<Point3>(&*meet)) return *p;
  return std::nullopt;
}

// The cell cut by plane k into the parts on either side; false if the plane
// misses the cell's interior. Two corners of a convex cell that share two
// of its planes are the ends of an edge (the line those planes meet in
// holds at most two of its corners); the plane cuts each edge whose ends
// lie on its two sides at the point where the edge's planes meet it.
bool Split(const PlaneCell& cell, const std::vector<Plane3>& planes, int k,
           PlaneCell* positive, PlaneCell* negative) {
  const Plane3& cut = planes[k];
  std::vector<CGAL::Oriented_side> side;
  bool any_positive = false, any_negative = false;
  for (const CellCorner& c : cell.corners) {
    side.push_back(cut.oriented_side(c.point));
    any_positive = any_positive || side.back() == CGAL::ON_POSITIVE_SIDE;
    any_negative = any_negative || side.back() == CGAL::ON_NEGATIVE_SIDE;
  }
  if (!any_positive || !any_negative) return false;
  *positive = PlaneCell();
  *negative = PlaneCell();
  for (std::size_t i = 0; i < cell.corners.size(); ++i) {
    CellCorner c = cell.corners[i];
    if (side[i] == CGAL::ON_ORIENTED_BOUNDARY) {
      c.planes.insert(std::upper_bound(c.planes.begin(), c.planes.end(), k), k);
      positive->corners.push_back(c);
      negative->corners.push_back(c);
    } else {
      (side[i] == CGAL::ON_POSITIVE_SIDE ? positive : negative)
          ->corners.push_back(c);
    }
  }
  for (std::size_t i = 0; i < cell.corners.size(); ++i) {
    if (side[i] != CGAL::ON_POSITIVE_SIDE) continue;
    for (std::size_t j = 0; j < cell.corners.size(); ++j) {
      if (side[j] != CGAL::ON_NEGATIVE_SIDE) continue;
      std::vector<int> edge =
          Shared(cell.corners[i].planes, cell.corners[j].planes);
      if (edge.size() < 2) continue;
      const std::optional<Point3> p =
          MeetingPoint(planes[edge[0]], planes[edge[1]], cut);
      if (!p) throw std::logic_error("face merge: an edge misses its cut");
      edge.insert(std::upper_bound(edge.begin(), edge.end(), k), k);
      positive->corners.push_back({*p, edge});
      negative->corners.push_back({*p, edge});
    }
  }
  positive->bounds = negative->bounds = cell.bounds;
  positive->bounds.push_back({k, CGAL::ON_POSITIVE_SIDE});
  negative->bounds.push_back({k, CGAL::ON_NEGATIVE_SIDE});
  return true;
}

}  // namespace

Point3 InsidePoint(const PlaneCell& cell) {
  FT x = 0, y = 0, z = 0;
  for (const CellCorner& c : cell.corners) {
    x += c.point.x();
    y += c.point.y();
    z += c.point.z();
  }
  const FT n = static_cast<int>(cell.corners.size());
  return Point3(x / n, y / n, z / n);
}

namespace {

// The cell's facet on its bounding plane (plane, side): its corners on the
// plane, CCW seen from outside the cell (indices into cell.corners).
std::vector<std::size_t> Facet(const PlaneCell& cell, int plane,
                               CGAL::Oriented_side side,
                               const std::vector<Plane3>& planes) {
  std::vector<std::size_t> loop;
  for (std::size_t i = 0; i < cell.corners.size(); ++i) {
    const auto& on = cell.corners[i].planes;
    if (std::binary_search(on.begin(), on.end(), plane)) loop.push_back(i);
  }
  if (loop.size() < 3) return {};
  // Outward: away from the side the cell lies on.
  const Vector3 normal = side == CGAL::ON_POSITIVE_SIDE
                             ? -planes[plane].orthogonal_vector()
                             : planes[plane].orthogonal_vector();
  const auto first = std::min_element(
      loop.begin(), loop.end(), [&](std::size_t a, std::size_t b) {
        return CGAL::compare_xyz(cell.corners[a].point,
                                 cell.corners[b].point) == CGAL::SMALLER;
      });
  std::iter_swap(loop.begin(), first);
  const Point3& o = cell.corners[loop[0]].point;
  // Convex: every other corner is within half a turn of the first.
  std::sort(loop.begin() + 1, loop.end(), [&](std::size_t a, std::size_t b) {
    const Vector3 turn = CGAL::cross_product(cell.corners[a].point - o,
                                             cell.corners[b].point - o);
    return CGAL::is_positive(turn * normal);
  });
  return loop;
}

}  // namespace

std::vector<Plane3> BoxPlanes(const std::array<int, 3>& lo,
                              const std::array<int, 3>& hi) {
  std::vector<Plane3> planes;
  for (int axis = 0; axis < 3; ++axis) {
    FT a[3] = {0, 0, 0};
    a[axis] = 1;
    planes.emplace_back(a[0], a[1], a[2], FT(-lo[axis]));  // cell: +
    planes.emplace_back(a[0], a[1], a[2], FT(-hi[axis]));  // cell: -
  }
  return planes;
}

std::vector<PlaneCell> CutBox(const std::vector<Plane3>& planes,
                              const std::array<int, 3>& lo,
                              const std::array<int, 3>& hi) {
  PlaneCell box;
  for (int corner = 0; corner < 8; ++corner) {
    std::vector<int> on;
    FT p[3];
    for (int axis = 0; axis < 3; ++axis) {
      const bool high = (corner >> axis) & 1;
      on.push_back(2 * axis + (high ? 1 : 0));
      p[axis] = FT(high ? hi[axis] : lo[axis]);
    }
    box.corners.push_back({Point3(p[0], p[1], p[2]), on});
  }
  for (int k = 0; k < 6; ++k) {
    box.bounds.push_back(
        {k, k % 2 == 0 ? CGAL::ON_POSITIVE_SIDE : CGAL::ON_NEGATIVE_SIDE});
  }
  std::vector<PlaneCell> cells = {box};
  for (int k = 6; k < static_cast<int>(planes.size()); ++k) {
    std::vector<PlaneCell> next;
    for (const PlaneCell& cell : cells) {
      PlaneCell positive, negative;
      if (Split(cell, planes, k, &positive, &negative)) {
        next.push_back(std::move(positive));
        next.push_back(std::move(negative));
      } else {
        next.push_back(cell);
      }
    }
    cells = std::move(next);
  }
  return cells;
}

CellComplex FacetsOfCells(const std::vector<PlaneCell>& cells,
                          const std::vector<Plane3>& planes) {
  CellComplex out;
  out.volumes.assign(cells.size(), 0.0);
  std::map<Point3, std::size_t, bool (*)(const Point3&, const Point3&)> index(
      [](const Point3& a, const Point3& b) {
        return CGAL::compare_xyz(a, b) == CGAL::SMALLER;
      });
  std::vector<Eigen::Vector3d> xyz;
  // Facets by their sorted corners: the cells on the two sides of one
  // share it corner for corner.
  std::map<std::vector<std::size_t>, std::size_t> facet_of;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    for (const auto& [plane, side] : cells[i].bounds) {
      const std::vector<std::size_t> loop =
          Facet(cells[i], plane, side, planes);
      if (loop.empty()) continue;
      std::vector<std::size_t> ids;
      for (std::size_t c : loop) {
        const Point3& p = cells[i].corners[c].point;
        auto [it, added] = index.emplace(p, out.points.size());
        if (added) {
          out.points.push_back(p);
          xyz.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()),
                           CGAL::to_double(p.z()));
        }
        ids.push_back(it->second);
      }
      // Its area and its share of the cell's volume (a fan from its first
      // corner, a cone from the origin).
      Eigen::Vector3d twice_area = Eigen::Vector3d::Zero();
      for (std::size_t k = 1; k + 1 < ids.size(); ++k) {
        const Eigen::Vector3d& a = xyz[ids[0]];
        const Eigen::Vector3d cross =
            (xyz[ids[k]] - a).cross(xyz[ids[k + 1]] - a);
        twice_area += cross;
        out.volumes[i] += a.dot(cross) / 6.0;
      }
      std::vector<std::size_t> key = ids;
      std::sort(key.begin(), key.end());
      auto [it, added] = facet_of.emplace(key, out.facets.size());
      if (added) {
        out.facets.push_back(
            {std::move(ids), plane, {i, SIZE_MAX}, 0.5 * twice_area.norm()});
      } else {
        out.facets[it->second].cells[1] = i;
      }
    }
  }
  return out;
}

Soup UnionOfCells(const CellComplex& complex, const std::vector<bool>& chosen,
                  std::vector<int>* polygon_plane) {
  Soup soup;
  std::vector<std::size_t> renumber(complex.points.size(), SIZE_MAX);
  if (polygon_plane) polygon_plane->clear();
  for (const CellFacet& facet : complex.facets) {
    const bool first = chosen[facet.cells[0]];
    const bool second = facet.cells[1] != SIZE_MAX && chosen[facet.cells[1]];
    if (first == second) continue;
    std::vector<std::size_t> loop = facet.loop;
    if (second) std::reverse(loop.begin(), loop.end());
    // Only the points the facets kept use.
    for (std::size_t& v : loop) {
      if (renumber[v] == SIZE_MAX) {
        renumber[v] = soup.points.size();
        soup.points.push_back(complex.points[v]);
      }
      v = renumber[v];
    }
    soup.polygons.push_back(std::move(loop));
    if (polygon_plane) polygon_plane->push_back(facet.plane);
  }
  return soup;
}

}  // namespace rangebrep::solid
