// Where four or more fitted planes meet at almost one point (a pyramid's
// apex, a box corner on a floor), they miss each other by a little: each
// face's arrangement would see its own corner, and the B-rep a sliver edge.
// The cluster is snapped once, by one rule, before any line is made
// (DESIGN.md "unification"): the three best-supported planes fix the exact
// point, and every other plane of the cluster is moved along its normal to
// pass through it, if that moves it no farther than its pixels allow.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "geom/exact_geometry.h"

namespace rangebrep::geom {
namespace {

// The exact point of three planes; false if they do not meet in one.
bool Meet(const ExactPlane& a, const ExactPlane& b, const ExactPlane& c,
          Point3* p) {
  const FT det = a.nx * (b.ny * c.nz - b.nz * c.ny) -
                 a.ny * (b.nx * c.nz - b.nz * c.nx) +
                 a.nz * (b.nx * c.ny - b.ny * c.nx);
  if (CGAL::is_zero(det)) return false;
  // Cramer's rule for n . X = -d.
  const FT da = -a.d, db = -b.d, dc = -c.d;
  const FT x =
      (da * (b.ny * c.nz - b.nz * c.ny) - a.ny * (db * c.nz - b.nz * dc) +
       a.nz * (db * c.ny - b.ny * dc)) /
      det;
  const FT y =
      (a.nx * (db * c.nz - b.nz * dc) - da * (b.nx * c.nz - b.nz * c.nx) +
       a.nz * (b.nx * dc - db * c.nx)) /
      det;
  const FT z =
      (a.nx * (b.ny * dc - db * c.ny) - a.ny * (b.nx * dc - db * c.nx) +
       da * (b.nx * c.ny - b.ny * c.nx)) /
      det;
  *p = Point3(x, y, z);
  return true;
}

Eigen::Vector4d ToDouble(const ExactPlane& p) {
  const Eigen::Vector4d v(CGAL::to_double(p.nx), CGAL::to_double(p.ny),
                          CGAL::to_double(p.nz), CGAL::to_double(p.d));
  return v / v.head<3>().norm();
}

// The point of three unit planes, if they meet at a good angle.
bool MeetDouble(const Eigen::Vector4d& a, const Eigen::Vector4d& b,
                const Eigen::Vector4d& c, Eigen::Vector3d* p) {
  Eigen::Matrix3d n;
  n << a.head<3>().transpose(), b.head<3>().transpose(),
      c.head<3>().transpose();
  if (std::abs(n.determinant()) < 0.05) return false;  // ~3 degrees apart
  *p = n.partialPivLu().solve(Eigen::Vector3d(-a.w(), -b.w(), -c.w()));
  return p->allFinite();
}

}  // namespace

int SnapPlaneClusters(const ExactStageInput& input,
                      const ExactStageOptions& options,
                      std::vector<ExactPlane>* planes) {
  if (options.snap_px <= 0) return 0;
  const int faces = static_cast<int>(input.faces.size());
  const std::map<int, int> index_of_label = FaceIndexOfLabel(input);
  std::vector<std::vector<int>> roof(faces);
  for (const RegionAdjacency& a : input.adjacency) {
    if (a.kind == BorderKind::kJump) continue;
    const auto i = index_of_label.find(a.label_a);
    const auto j = index_of_label.find(a.label_b);
    if (i == index_of_label.end() || j == index_of_label.end()) continue;
    roof[i->second].push_back(j->second);
    roof[j->second].push_back(i->second);
  }
  std::vector<Eigen::Vector4d> unit(faces);
  for (int f = 0; f < faces; ++f) unit[f] = ToDouble((*planes)[f]);
  // Corners: face f with two of its roof neighbours.
  struct Corner {
    std::array<int, 3> planes;
    Eigen::Vector3d point;
  };
  std::vector<Corner> corners;
  for (int f = 0; f < faces; ++f) {
    for (size_t a = 0; a < roof[f].size(); ++a) {
      for (size_t b = a + 1; b < roof[f].size(); ++b) {
        std::array<int, 3> three = {f, roof[f][a], roof[f][b]};
        std::sort(three.begin(), three.end());
        Eigen::Vector3d p;
        if (!MeetDouble(unit[three[0]], unit[three[1]], unit[three[2]], &p)) {
          continue;
        }
        if (input.camera.IsPinhole() && !(p.z() > 0)) continue;
        corners.push_back({three, p});
      }
    }
  }
  // Clusters: corners within snap_px pixel footprints of each other that
  // share two planes.
  std::vector<int> parent(corners.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  for (size_t a = 0; a < corners.size(); ++a) {
    for (size_t b = a + 1; b < corners.size(); ++b) {
      int shared = 0;
      for (int x : corners[a].planes) {
        for (int y : corners[b].planes) shared += x == y;
      }
      if (shared < 2 || shared == 3) continue;
      const double reach =
          options.snap_px *
          input.camera.Footprint(std::abs(corners[a].point.z()));
      if ((corners[a].point - corners[b].point).norm() <= reach) {
        parent[find(static_cast<int>(a))] = find(static_cast<int>(b));
      }
    }
  }
  std::map<int, std::vector<int>> members;  // root -> planes
  for (size_t c = 0; c < corners.size(); ++c) {
    auto& list = members[find(static_cast<int>(c))];
    list.insert(list.end(), corners[c].planes.begin(), corners[c].planes.end());
  }
  std::vector<uint8_t> fixed(faces, 0);
  int moved = 0;
  for (auto& [root, list] : members) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    if (list.size() < 4) continue;
    // Best supported first: planes already snapped, then pixel count.
    std::sort(list.begin(), list.end(), [&](int a, int b) {
      if (fixed[a] != fixed[b]) return fixed[a] > fixed[b];
      if (input.faces[a].pixel_count != input.faces[b].pixel_count) {
        return input.faces[a].pixel_count > input.faces[b].pixel_count;
      }
      return a < b;
    });
    Point3 point;
    std::array<int, 3> base{};
    bool found = false;
    for (size_t i = 0; i < list.size() && !found; ++i) {
      for (size_t j = i + 1; j < list.size() && !found; ++j) {
        for (size_t k = j + 1; k < list.size() && !found; ++k) {
          Eigen::Vector3d p;
          if (!MeetDouble(unit[list[i]], unit[list[j]], unit[list[k]], &p)) {
            continue;
          }
          found = Meet((*planes)[list[i]], (*planes)[list[j]],
                       (*planes)[list[k]], &point);
          base = {list[i], list[j], list[k]};
        }
      }
    }
    if (!found) continue;
    const double depth = std::abs(CGAL::to_double(point.z()));
    for (int f : list) {
      if (f == base[0] || f == base[1] || f == base[2]) continue;
      ExactPlane& plane = (*planes)[f];
      const FT d =
          -(plane.nx * point.x() + plane.ny * point.y() + plane.nz * point.z());
      // The move along the unit normal, against what its pixels allow.
      const double n_length = std::sqrt(CGAL::to_double(
          plane.nx * plane.nx + plane.ny * plane.ny + plane.nz * plane.nz));
      const double shift = std::abs(CGAL::to_double(d - plane.d)) / n_length;
      const double allowed =
          std::max(options.snap_rms_factor * input.faces[f].rms_residual,
                   options.snap_px * input.camera.Footprint(depth));
      if (fixed[f] || !(shift <= allowed)) continue;
      plane.d = d;
      fixed[f] = 1;
      ++moved;
    }
    for (int f : base) fixed[f] = 1;
  }
  return moved;
}

}  // namespace rangebrep::geom
