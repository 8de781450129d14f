#include "eval/plane_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <utility>

namespace rangebrep::eval_internal {

std::optional<Plane> FitPlaneTls(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) return std::nullopt;
  // Two passes (centroid, then scatter about it): range points lie far from
  // the origin, where one-pass sums lose digits.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = p - centroid;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  if (solver.info() != Eigen::Success) return std::nullopt;
  // Eigenvalues come in increasing order: column 0 is the normal.
  Plane plane{solver.eigenvectors().col(0).normalized(), centroid};
  if (!plane.normal.allFinite()) return std::nullopt;
  return plane;
}

std::optional<Plane> FitPlaneRobust(
    const std::vector<Eigen::Vector3d>& points) {
  std::optional<Plane> plane = FitPlaneTls(points);
  std::vector<Eigen::Vector3d> inliers = points;
  for (int round = 0; plane && round < 3; ++round) {
    double sum2 = 0.0;
    for (const auto& p : inliers) {
      const double d = plane->normal.dot(p - plane->centroid);
      sum2 += d * d;
    }
    const double limit = 2.5 * std::sqrt(sum2 / inliers.size());
    std::vector<Eigen::Vector3d> next;
    for (const auto& p : points) {
      if (std::abs(plane->normal.dot(p - plane->centroid)) <= limit) {
        next.push_back(p);
      }
    }
    // Nothing to drop (or too little left): the plane stands.
    if (next.size() == inliers.size() || next.size() < 3) break;
    const std::optional<Plane> refit = FitPlaneTls(next);
    if (!refit) break;
    plane = refit;
    inliers = std::move(next);
  }
  return plane;
}

double MaxDistance(const Plane& plane,
                   const std::vector<Eigen::Vector3d>& points) {
  double worst = 0.0;
  for (const auto& p : points) {
    worst = std::max(worst, std::abs(plane.normal.dot(p - plane.centroid)));
  }
  return worst;
}

Eigen::Vector3d TowardsSensor(const Eigen::Vector3d& normal,
                              const Eigen::Vector3d& point_cam,
                              const Camera& camera) {
  // The viewing direction at the point: along the ray for a pinhole, +z for
  // an orthographic camera.
  const Eigen::Vector3d view =
      camera.IsPinhole() ? point_cam : Eigen::Vector3d(0.0, 0.0, 1.0);
  return normal.dot(view) > 0.0 ? Eigen::Vector3d(-normal) : normal;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) *
         (180.0 / 3.14159265358979323846);
}

}  // namespace rangebrep::eval_internal
