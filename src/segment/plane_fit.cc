#include "segment/plane_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace rangebrep::segment_internal {

void PointMoments::Merge(const PointMoments& other) {
  // Move the other's moments to this origin: p' = p + delta.
  const Eigen::Vector3d delta = other.origin_ - origin_;
  count_ += other.count_;
  outer_ += other.outer_ + other.sum_ * delta.transpose() +
            delta * other.sum_.transpose() +
            other.count_ * delta * delta.transpose();
  sum_ += other.sum_ + other.count_ * delta;
}

PointMoments MomentSums::Moments() const {
  const double xx = sq_xy.x(), yy = sq_xy.y(), xz = z_xy.x(), yz = z_xy.y();
  Eigen::Matrix3d outer;
  outer << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return PointMoments(origin, count, Eigen::Vector3d(s_xy.x(), s_xy.y(), sz),
                      outer);
}

double PointMoments::MeanSquaredDistance(const Plane& plane) const {
  if (count_ == 0) return 0.0;
  // E[(n.p + d)^2] with p = origin + q: n^T E[q q^T] n + 2 e n^T E[q] + e^2,
  // e = n.origin + d.
  const Eigen::Vector3d& n = plane.normal_cam;
  const double e = n.dot(origin_) + plane.d;
  return std::max(
      0.0, n.dot(outer_ * n) / count_ + 2.0 * e * n.dot(sum_) / count_ + e * e);
}

bool PointMoments::Fit(const Camera& camera, Plane* plane, double* rms) const {
  if (count_ < 3) return false;
  const Eigen::Vector3d mean = sum_ / count_;
  const Eigen::Matrix3d covariance = outer_ / count_ - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  if (solver.info() != Eigen::Success) return false;
  const Eigen::Vector3d eigenvalues = solver.eigenvalues();  // ascending
  // Collinear (or coincident) points fix no plane.
  if (!(eigenvalues(1) > 1e-12 * std::max(1.0, eigenvalues(2)))) return false;
  Plane fitted;
  fitted.normal_cam = solver.eigenvectors().col(0).normalized();
  const Eigen::Vector3d centroid = Centroid();
  fitted.d = -fitted.normal_cam.dot(centroid);
  *plane = FacingSensor(fitted, centroid, camera);
  *rms = std::sqrt(std::max(0.0, eigenvalues(0)));
  return true;
}

Plane FacingSensor(const Plane& plane, const Eigen::Vector3d& point_cam,
                   const Camera& camera) {
  // Pinhole: the centre (origin) must be on the positive side, d > 0.
  // Orthographic: the normal must point along -z.
  const bool facing =
      camera.IsPinhole()
          ? plane.d > 0.0 ||
                (plane.d == 0.0 && -plane.normal_cam.dot(point_cam) > 0.0)
          : plane.normal_cam.z() < 0.0;
  if (facing) return plane;
  Plane flipped;
  flipped.normal_cam = -plane.normal_cam;
  flipped.d = -plane.d;
  return flipped;
}

}  // namespace rangebrep::segment_internal
