// The two planes of a shallow crease made to meet where their pixels' border
// runs. Two planes a few degrees apart meet on a line that the least change
// of either moves far, so their fits' intersection can lie pixels off the
// border; "compare" (thesis 3.2.7) then rejects it, and the faces meet in a
// jump line with a gap and no shared vertex. The less-supported plane is
// turned about the line under the border on the other plane instead, by
// the least amount its points allow.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "rangebrep/segment.h"
#include "segment/plane_fit.h"

namespace rangebrep {
namespace {

using segment_internal::FacingSensor;
using segment_internal::PointMoments;

// The image line a u + b v + c = 0 (a, b a unit normal) along which planes
// p and q give one depth.
Eigen::Vector3d RoofLineUv(const Camera& camera, const Plane& p,
                           const Plane& q) {
  Eigen::Vector3d line;
  if (camera.IsPinhole()) {
    // Z = -d / (n . ray) on each, ray = ((u - cx) / fx, (v - cy) / fy, 1).
    const Eigen::Vector3d w = p.d * q.normal_cam - q.d * p.normal_cam;
    line = {
        w.x() / camera.fx, w.y() / camera.fy,
        w.z() - w.x() * camera.cx / camera.fx - w.y() * camera.cy / camera.fy};
  } else {
    // Z = -(n.x X + n.y Y + d) / n.z on each, X = (u - cx) s, Y = (v - cy) s.
    const Eigen::Vector3d& np = p.normal_cam;
    const Eigen::Vector3d& nq = q.normal_cam;
    const double a = np.x() * nq.z() - nq.x() * np.z();
    const double b = np.y() * nq.z() - nq.y() * np.z();
    const double c = p.d * nq.z() - q.d * np.z();
    const double s = camera.pixel_size;
    line = {a * s, b * s, c - a * s * camera.cx - b * s * camera.cy};
  }
  const double norm = line.head<2>().norm();
  return norm > 0.0 ? Eigen::Vector3d(line / norm) : Eigen::Vector3d::Zero();
}

// The total-least-squares line of points (unit normal) and the points' rms
// distance from it.
Eigen::Vector3d FitLine(const std::vector<Eigen::Vector2d>& points,
                        double* rms) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : points) {
    scatter += (p - mean) * (p - mean).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(scatter);
  const Eigen::Vector2d normal = solver.eigenvectors().col(0);
  *rms = std::sqrt(std::max(0.0, solver.eigenvalues()(0)) / points.size());
  return {normal.x(), normal.y(), -normal.dot(mean)};
}

// The plane through the line where plane fixed meets the viewing plane of
// image line border_uv that fits the points of moments best; false if the
// two planes do not meet.
bool PlaneThroughBorder(const Camera& camera, const Plane& fixed,
                        const Eigen::Vector3d& border_uv,
                        const PointMoments& moments, Plane* plane,
                        double* rms) {
  const Eigen::Vector4d view = camera.ViewingPlane(border_uv);
  const Eigen::Vector3d view_normal = view.head<3>().normalized();
  const double view_d = view.w() / view.head<3>().norm();
  const Eigen::Vector3d axis = fixed.normal_cam.cross(view_normal);
  if (!(axis.norm() > 1e-9)) return false;
  const Eigen::Vector3d t = axis.normalized();
  const Eigen::Vector3d centroid = moments.Centroid();
  // The line's point nearest the points' centroid.
  Eigen::Matrix3d system;
  system << fixed.normal_cam.transpose(), view_normal.transpose(),
      t.transpose();
  const Eigen::Vector3d on_line = system.fullPivLu().solve(
      Eigen::Vector3d(-fixed.d, -view_d, t.dot(centroid)));
  // Planes through the line: normals in the plane across t. The points'
  // second moments about on_line, in that plane's basis.
  const Eigen::Vector3d e1 = t.unitOrthogonal();
  const Eigen::Vector3d e2 = t.cross(e1);
  const Eigen::Vector3d offset = centroid - on_line;
  const Eigen::Matrix3d second =
      moments.Covariance() + offset * offset.transpose();
  Eigen::Matrix<double, 3, 2> basis;
  basis << e1, e2;
  const Eigen::Matrix2d across = basis.transpose() * second * basis;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(across);
  const Eigen::Vector3d normal =
      (basis * solver.eigenvectors().col(0)).normalized();
  Plane through;
  through.normal_cam = normal;
  through.d = -normal.dot(on_line);
  *plane = FacingSensor(through, centroid, camera);
  *rms = std::sqrt(std::max(0.0, solver.eigenvalues()(0)));
  return true;
}

}  // namespace

void CreasePlaneOptions::Check() const {
  if (!(max_angle_deg > 0.0 && max_angle_deg < 90.0)) {
    throw std::invalid_argument(
        "crease planes: max_angle_deg must be in (0, 90)");
  }
  if (min_border_samples < 2) {
    throw std::invalid_argument("crease planes: min_border_samples < 2");
  }
  if (!(max_border_rms_px >= 0.0) || !(min_offset_px >= 0.0) ||
      !(max_rms_rise_sigmas >= 0.0)) {
    throw std::invalid_argument(
        "crease planes: max_border_rms_px, min_offset_px and "
        "max_rms_rise_sigmas must be >= 0");
  }
}

int AlignCreasePlanes(const PointGrid& grid,
                      const std::vector<RegionAdjacency>& adjacency,
                      double noise_sigma, const CreasePlaneOptions& options,
                      Segmentation* segmentation) {
  options.Check();
  if (!options.enabled) return 0;
  std::vector<Region>& regions = segmentation->regions;
  const double min_cos = std::cos(options.max_angle_deg * M_PI / 180.0);
  // The pairs meeting at a roof edge with nearly parallel planes.
  std::map<std::pair<int, int>, std::vector<Eigen::Vector2d>> border;
  for (const RegionAdjacency& a : adjacency) {
    const Plane& p = regions[a.label_a - 1].plane;
    const Plane& q = regions[a.label_b - 1].plane;
    if (a.kind == BorderKind::kJump) continue;
    if (std::abs(p.normal_cam.dot(q.normal_cam)) >= min_cos) {
      border[{a.label_a, a.label_b}];
    }
  }
  if (border.empty()) return 0;
  // Their border samples: midway between 4-neighbours of the two.
  const int w = segmentation->width, h = segmentation->height;
  const std::vector<int>& labels = segmentation->labels;
  auto sample = [&](int l, int m, double u, double v) {
    if (l == 0 || m == 0 || l == m) return;
    const auto it = border.find(std::minmax(l, m));
    if (it != border.end()) it->second.emplace_back(u, v);
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int l = labels[v * w + u];
      if (u + 1 < w) sample(l, labels[v * w + u + 1], u + 0.5, v);
      if (v + 1 < h) sample(l, labels[(v + 1) * w + u], u, v + 0.5);
    }
  }
  // The points of each region, about its centroid.
  std::vector<PointMoments> moments;
  for (const Region& r : regions) moments.emplace_back(r.centroid_cam);
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] > 0 && grid.valid[i]) {
      moments[labels[i] - 1].Add(grid.point_cam[i]);
    }
  }
  std::vector<bool> moved(regions.size(), false);
  int count = 0;
  for (const auto& [pair, samples] : border) {
    if (static_cast<int>(samples.size()) < options.min_border_samples) continue;
    Region* a = &regions[pair.first - 1];
    Region* b = &regions[pair.second - 1];
    double border_rms = 0.0;
    const Eigen::Vector3d border_uv = FitLine(samples, &border_rms);
    if (border_rms > options.max_border_rms_px) continue;
    const Eigen::Vector3d roof_uv = RoofLineUv(grid.camera, a->plane, b->plane);
    double offset = 0.0;
    for (const Eigen::Vector2d& s : samples) {
      offset += std::abs(roof_uv.head<2>().dot(s) + roof_uv.z());
    }
    if (roof_uv.head<2>().isZero() ||
        offset / samples.size() <= options.min_offset_px) {
      continue;
    }
    // The less-supported region moves first.
    if (b->pixel_count > a->pixel_count) std::swap(a, b);
    for (int attempt = 0; attempt < 2; ++attempt, std::swap(a, b)) {
      const int k = b->label - 1;
      if (moved[k] || moments[k].count() < 3) continue;
      Plane plane;
      double rms = 0.0;
      if (!PlaneThroughBorder(grid.camera, a->plane, border_uv, moments[k],
                              &plane, &rms)) {
        continue;
      }
      const double before = std::sqrt(moments[k].MeanSquaredDistance(b->plane));
      if (rms > before + options.max_rms_rise_sigmas * noise_sigma ||
          std::abs(plane.normal_cam.dot(b->plane.normal_cam)) < min_cos) {
        continue;
      }
      b->plane = plane;
      moved[k] = true;
      ++count;
      break;
    }
  }
  return count;
}

}  // namespace rangebrep
