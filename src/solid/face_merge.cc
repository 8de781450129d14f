// Faces of one plane merged (issue 5): consensus planes, an arrangement of
// planes, and the cells of it that lie in the solid. See face_merge.h.
#include "solid/face_merge.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "solid/plane_cells.h"
#include "solid/polygon_triangles.h"

namespace rangebrep::solid {
namespace {

Eigen::Vector3d ToEigen(const Point3& p) {
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y()),
          CGAL::to_double(p.z())};
}

// The boundary's polygons on one exact plane, within one connected part;
// in doubles for the grouping decisions (a tolerance, as the
// segmentation's).
struct PlaneGroup {
  Plane3 plane;
  std::vector<std::size_t> polygons;
  int part = 0;
  double area = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();         // unit, outward
  Eigen::Vector3d area_centroid = Eigen::Vector3d::Zero();  // sum area * c
  bool measured = false;  // on a plane some view measured
};

// Groups taken for one face, and its plane.
struct Cluster {
  std::vector<int> groups;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // sum area * n
  double area = 0.0;
  Eigen::Vector3d area_centroid = Eigen::Vector3d::Zero();
  bool measured = false;
  Plane3 plane;
};

struct Part {
  std::vector<int> groups;
  std::vector<int> clusters;  // whose planes may cut it
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(HUGE_VAL);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-HUGE_VAL);
  double area = 0.0;
  Soup soup;  // its polygons, with its points only
};

// The point of triangle abc nearest to p (Ericson, Real-Time Collision
// Detection, 5.1.5).
Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p,
                                  const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// The largest distance of a point of soup a from the surface of soup b
// (doubles: a tolerance on the merge, not a decision on the geometry).
double Farthest(const Soup& a, const Soup& b) {
  std::vector<Eigen::Vector3d> b_points;
  for (const Point3& p : b.points) b_points.push_back(ToEigen(p));
  std::vector<std::array<int, 3>> triangles;
  for (const auto& polygon : b.polygons) {
    const std::vector<int> loop(polygon.begin(), polygon.end());
    for (const auto& t : TrianglesOfLoop(b_points, loop)) {
      triangles.push_back(t);
    }
  }
  double farthest = 0.0;
  for (const Point3& exact : a.points) {
    const Eigen::Vector3d p = ToEigen(exact);
    double nearest = HUGE_VAL;
    for (const auto& t : triangles) {
      nearest = std::min(
          nearest, (p - ClosestOnTriangle(p, b_points[t[0]], b_points[t[1]],
                                          b_points[t[2]]))
                       .squaredNorm());
    }
    farthest = std::max(farthest, nearest);
  }
  return std::sqrt(farthest);
}

// The integer plane nearest to normal . X = offset (normal unit): its
// coefficients are small, so the corners the cells meet at are small
// rationals too.
Plane3 RoundedPlane(const Eigen::Vector3d& normal, const Eigen::Vector3d& at) {
  const double scale = 1 << 20;
  const Eigen::Vector3d n = (normal * scale).array().round();
  return Plane3(FT(n.x()), FT(n.y()), FT(n.z()), FT(std::round(-n.dot(at))));
}

// The boundary's polygons in connected parts and, per part, grouped by
// their exact plane.
void GroupPolygons(const Soup& boundary, const std::vector<bool>& on_seen,
                   std::vector<PlaneGroup>* groups, std::vector<Part>* parts,
                   std::vector<int>* group_of) {
  std::vector<std::size_t> parent(boundary.points.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&parent](std::size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& polygon : boundary.polygons) {
    for (std::size_t v : polygon) parent[root(v)] = root(polygon[0]);
  }
  std::vector<Eigen::Vector3d> xyz;
  for (const Point3& p : boundary.points) xyz.push_back(ToEigen(p));
  std::map<std::size_t, int> part_of_root;
  std::vector<std::map<std::size_t, std::size_t>> point_index;
  group_of->assign(boundary.polygons.size(), -1);
  for (std::size_t f = 0; f < boundary.polygons.size(); ++f) {
    const auto& polygon = boundary.polygons[f];
    std::vector<Point3> corners;
    for (std::size_t v : polygon) corners.push_back(boundary.points[v]);
    Plane3 plane;
    if (!LoopPlane(corners, &plane)) continue;
    auto [it, added] =
        part_of_root.emplace(root(polygon[0]), static_cast<int>(parts->size()));
    if (added) {
      parts->emplace_back();
      point_index.emplace_back();
    }
    const int p = it->second;
    Part& part = (*parts)[p];
    std::vector<std::size_t> loop;
    for (std::size_t v : polygon) {
      auto [at, new_point] = point_index[p].emplace(v, part.soup.points.size());
      if (new_point) part.soup.points.push_back(boundary.points[v]);
      loop.push_back(at->second);
      part.lo = part.lo.cwiseMin(xyz[v]);
      part.hi = part.hi.cwiseMax(xyz[v]);
    }
    part.soup.polygons.push_back(std::move(loop));
    int g = 0;
    while (g < static_cast<int>(groups->size()) &&
           !((*groups)[g].part == p && (*groups)[g].plane == plane)) {
      ++g;
    }
    if (g == static_cast<int>(groups->size())) {
      groups->push_back({plane, {}, p});
      part.groups.push_back(g);
    }
    (*group_of)[f] = g;
    PlaneGroup& group = (*groups)[g];
    group.polygons.push_back(f);
    group.measured = group.measured || on_seen[f];
    Eigen::Vector3d twice_area = Eigen::Vector3d::Zero();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      twice_area +=
          xyz[polygon[k]].cross(xyz[polygon[(k + 1) % polygon.size()]]);
      mean += xyz[polygon[k]];
    }
    mean /= static_cast<double>(polygon.size());
    const double area = 0.5 * twice_area.norm();
    group.area += area;
    group.area_centroid += area * mean;
    group.normal += 0.5 * twice_area;
    part.area += area;
  }
  for (PlaneGroup& g : *groups) g.normal.normalize();
}

// Groups that share an edge, with normals within the angle of their
// cluster's, in clusters grown from the largest group down (a face's plane
// is led by its largest facet); then clusters on one plane joined.
std::vector<Cluster> ClusterGroups(const Soup& boundary,
                                   const std::vector<PlaneGroup>& groups,
                                   const std::vector<int>& group_of,
                                   double max_angle_deg, double max_offset) {
  std::map<std::pair<std::size_t, std::size_t>, std::vector<int>> edge_groups;
  for (std::size_t f = 0; f < boundary.polygons.size(); ++f) {
    if (group_of[f] < 0) continue;
    const auto& polygon = boundary.polygons[f];
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      edge_groups[std::minmax(polygon[k], polygon[(k + 1) % polygon.size()])]
          .push_back(group_of[f]);
    }
  }
  std::vector<std::vector<int>> next_to(groups.size());
  for (const auto& [edge, list] : edge_groups) {
    for (int a : list) {
      for (int b : list) {
        if (a != b) next_to[a].push_back(b);
      }
    }
  }
  const double cos_max = std::cos(max_angle_deg * M_PI / 180.0);
  std::vector<int> by_area(groups.size());
  std::iota(by_area.begin(), by_area.end(), 0);
  std::sort(by_area.begin(), by_area.end(),
            [&](int a, int b) { return groups[a].area > groups[b].area; });
  std::vector<int> cluster_of(groups.size(), -1);
  std::vector<Cluster> clusters;
  for (int seed : by_area) {
    if (cluster_of[seed] >= 0) continue;
    Cluster cluster;
    std::vector<int> todo = {seed};
    cluster_of[seed] = static_cast<int>(clusters.size());
    while (!todo.empty()) {
      const int g = todo.back();
      todo.pop_back();
      cluster.groups.push_back(g);
      cluster.normal += groups[g].area * groups[g].normal;
      cluster.area += groups[g].area;
      cluster.area_centroid += groups[g].area_centroid;
      cluster.measured = cluster.measured || groups[g].measured;
      for (int h : next_to[g]) {
        if (cluster_of[h] >= 0 ||
            groups[h].normal.dot(cluster.normal.normalized()) < cos_max) {
          continue;
        }
        cluster_of[h] = static_cast<int>(clusters.size());
        todo.push_back(h);
      }
    }
    clusters.push_back(std::move(cluster));
  }
  // Clusters of one part apart along one plane (a face whose facets a
  // sliver parts, or two faces of one plane): joined where each one's
  // centroid is within max_offset of the other's plane.
  std::vector<Cluster> joined;
  for (Cluster& cluster : clusters) {
    const int part = groups[cluster.groups[0]].part;
    const Eigen::Vector3d n = cluster.normal.normalized();
    const Eigen::Vector3d c = cluster.area_centroid / cluster.area;
    Cluster* into = nullptr;
    for (Cluster& other : joined) {
      const Eigen::Vector3d m = other.normal.normalized();
      const Eigen::Vector3d o = other.area_centroid / other.area;
      if (max_offset > 0 && groups[other.groups[0]].part == part &&
          m.dot(n) >= cos_max && std::abs(m.dot(c - o)) <= max_offset &&
          std::abs(n.dot(o - c)) <= max_offset) {
        into = &other;
        break;
      }
    }
    if (!into) {
      joined.push_back(std::move(cluster));
      continue;
    }
    into->groups.insert(into->groups.end(), cluster.groups.begin(),
                        cluster.groups.end());
    into->normal += cluster.normal;
    into->area += cluster.area;
    into->area_centroid += cluster.area_centroid;
    into->measured = into->measured || cluster.measured;
  }
  for (Cluster& cluster : joined) {
    // A group's own exact plane where it is alone; else the consensus
    // plane, rounded to small integers.
    cluster.plane = cluster.groups.size() == 1
                        ? groups[cluster.groups[0]].plane
                        : RoundedPlane(cluster.normal.normalized(),
                                       cluster.area_centroid / cluster.area);
  }
  return joined;
}

// The part's cells that lie in the solid, for the part's clusters' planes;
// planes that give the merged part no face, or faces of less than
// min_face_area_share of its area in all, are left out and the cells made
// again (a plane that bounds no face leaves the cells on its two sides
// alike, so leaving it out changes nothing else). active: the clusters
// kept.
// The cells' sides (inside) with every cell of less than min_volume taken
// to the side of the neighbour it shares most area with: thin cells along
// the lines where planes meet at a small angle would be slivers of faces.
std::vector<bool> Slivers(const CellComplex& complex,
                          const std::vector<bool>& inside, double min_volume) {
  std::vector<double> widest(inside.size(), 0.0);
  std::vector<bool> out = inside;
  for (const CellFacet& facet : complex.facets) {
    if (facet.cells[1] == SIZE_MAX) continue;
    for (int k = 0; k < 2; ++k) {
      const std::size_t cell = facet.cells[k], other = facet.cells[1 - k];
      if (complex.volumes[cell] < min_volume && facet.area > widest[cell]) {
        widest[cell] = facet.area;
        out[cell] = inside[other];
      }
    }
  }
  return out;
}

Soup CellsInside(const NefSolid& solid, const Part& part,
                 const std::vector<Cluster>& clusters,
                 const FaceMergeOptions& options, std::vector<int>* active) {
  const Eigen::Vector3d margin =
      Eigen::Vector3d::Constant(0.05 * (part.hi - part.lo).norm() + 1.0);
  const Eigen::Vector3d lo_box = (part.lo - margin).array().floor();
  const Eigen::Vector3d hi_box = (part.hi + margin).array().ceil();
  const std::array<int, 3> lo = {static_cast<int>(lo_box.x()),
                                 static_cast<int>(lo_box.y()),
                                 static_cast<int>(lo_box.z())};
  const std::array<int, 3> hi = {static_cast<int>(hi_box.x()),
                                 static_cast<int>(hi_box.y()),
                                 static_cast<int>(hi_box.z())};
  *active = part.clusters;
  const double part_volume = CGAL::to_double(SoupVolume(part.soup));
  for (int round = 0;; ++round) {
    std::vector<Plane3> planes = BoxPlanes(lo, hi);
    for (int c : *active) planes.push_back(clusters[c].plane);
    const std::vector<PlaneCell> cells = CutBox(planes, lo, hi);
    std::vector<Point3> centres;
    for (const PlaneCell& cell : cells) centres.push_back(InsidePoint(cell));
    const CellComplex complex = FacetsOfCells(cells, planes);
    const std::vector<bool> inside =
        Slivers(complex, solid.Contains(centres),
                options.min_cell_volume_share * part_volume);
    std::vector<double> area(planes.size(), 0.0);
    for (const CellFacet& facet : complex.facets) {
      if (facet.cells[1] != SIZE_MAX &&
          inside[facet.cells[0]] != inside[facet.cells[1]]) {
        area[facet.plane] += facet.area;
      }
    }
    std::vector<int> kept;
    for (std::size_t k = 0; k < active->size(); ++k) {
      if (area[6 + k] >= options.min_face_area_share * part.area) {
        kept.push_back((*active)[k]);
      }
    }
    if (kept.size() == active->size() || round == 3) {
      return UnionOfCells(complex, inside, nullptr);
    }
    *active = std::move(kept);
  }
}

}  // namespace

FaceMerge MergeFacesOnOnePlane(const NefSolid& solid, const Soup& boundary,
                               const std::vector<bool>& on_seen,
                               const FaceMergeOptions& options) {
  FaceMerge out;
  out.solid = solid;
  std::vector<PlaneGroup> groups;
  std::vector<Part> parts;
  std::vector<int> group_of;
  GroupPolygons(boundary, on_seen, &groups, &parts, &group_of);
  const std::vector<Cluster> clusters = ClusterGroups(
      boundary, groups, group_of, options.max_angle_deg, options.max_offset);
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    Part& part = parts[groups[clusters[c].groups[0]].part];
    // Planes no view measured, with little area: slivers.
    if (clusters[c].measured ||
        clusters[c].area >= options.min_unseen_area_share * part.area) {
      part.clusters.push_back(static_cast<int>(c));
    }
  }
  out.parts = static_cast<int>(parts.size());
  out.solid = NefSolid();
  for (const Part& part : parts) {
    std::vector<int> active;
    const Soup cells = CellsInside(solid, part, clusters, options, &active);
    // Left unmerged where the cells differ from the part by more than the
    // noise would (a plane left out that mattered): in volume (exact), or
    // where a corner of either lies off the other's surface.
    const double volume = CGAL::to_double(SoupVolume(part.soup));
    const double volume_change =
        std::abs(CGAL::to_double(SoupVolume(cells)) - volume) / volume;
    const double far =
        std::max(Farthest(part.soup, cells), Farthest(cells, part.soup));
    std::optional<NefSolid> merged;
    if (volume_change <= options.max_volume_change &&
        far <= options.max_distance_share * (part.hi - part.lo).norm()) {
      try {
        merged = NefSolid::FromClosedSoup(cells);
      } catch (const std::invalid_argument&) {
      }
    }
    if (merged) {
      for (int c : active) {
        if (clusters[c].groups.size() < 2) continue;
        MergedPlane plane{clusters[c].plane, {}};
        for (int g : clusters[c].groups) {
          plane.polygons.insert(plane.polygons.end(),
                                groups[g].polygons.begin(),
                                groups[g].polygons.end());
        }
        out.planes.push_back(std::move(plane));
      }
    } else {
      ++out.parts_kept;
      try {
        merged = NefSolid::FromClosedSoup(part.soup);
      } catch (const std::invalid_argument&) {
        // The part is no surface of its own (it touches another).
        out.parts_kept = out.parts;
        out.planes.clear();
        out.solid = solid;
        return out;
      }
    }
    out.solid = out.solid.Union(*merged);
  }
  return out;
}

}  // namespace rangebrep::solid
