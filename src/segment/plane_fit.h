// Total least squares plane fits from accumulated moments (thesis 3.2.5.3,
// in 3D instead of z = ax + by + c, so steep planes fit too).
#ifndef RANGEBREP_SEGMENT_PLANE_FIT_H_
#define RANGEBREP_SEGMENT_PLANE_FIT_H_

#include <Eigen/Core>

#include "rangebrep/camera.h"
#include "rangebrep/segment.h"

namespace rangebrep::segment_internal {

// First and second moments of points, taken about a fixed origin near them
// so the sums do not cancel.
class PointMoments {
 public:
  explicit PointMoments(const Eigen::Vector3d& origin = Eigen::Vector3d::Zero())
      : origin_(origin) {}
  PointMoments(const Eigen::Vector3d& origin, int count,
               const Eigen::Vector3d& sum, const Eigen::Matrix3d& outer)
      : origin_(origin), count_(count), sum_(sum), outer_(outer) {}
  void Add(const Eigen::Vector3d& point_cam) {
    const Eigen::Vector3d p = point_cam - origin_;
    ++count_;
    sum_ += p;
    outer_ += p * p.transpose();
  }
  void Merge(const PointMoments& other);
  int count() const { return count_; }
  Eigen::Vector3d Centroid() const { return origin_ + sum_ / count_; }
  // The points' covariance about their centroid (count() > 0).
  Eigen::Matrix3d Covariance() const {
    const Eigen::Vector3d mean = sum_ / count_;
    return outer_ / count_ - mean * mean.transpose();
  }

  // Mean squared distance of the points from a plane.
  double MeanSquaredDistance(const Plane& plane) const;

  // The plane through the centroid along the least-variance direction,
  // turned to face the sensor; rms is the points' distance from it.
  // Returns false for fewer than 3 points or collinear ones.
  bool Fit(const Camera& camera, Plane* plane, double* rms) const;

 private:
  Eigen::Vector3d origin_;
  int count_ = 0;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer_ = Eigen::Matrix3d::Zero();
};

// The moments of many points added one at a time, kept by hand as the six
// distinct products: the same additions in the same order as
// PointMoments::Add, so Moments() is bitwise what Add would have given, for a
// fraction of the work per point.
struct MomentSums {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  int count = 0;
  // x and y side by side, two sums in one instruction: (x, y), (xx, yy) and
  // (xz, yz).
  Eigen::Array2d s_xy = Eigen::Array2d::Zero();
  Eigen::Array2d sq_xy = Eigen::Array2d::Zero();
  Eigen::Array2d z_xy = Eigen::Array2d::Zero();
  double sz = 0.0, xy = 0.0, zz = 0.0;

  void Add(const Eigen::Vector3d& point_cam) {
    const Eigen::Array2d d =
        point_cam.head<2>().array() - origin.head<2>().array();
    const double z = point_cam.z() - origin.z();
    ++count;
    s_xy += d;
    sq_xy += d * d;
    z_xy += d * z;
    sz += z;
    xy += d.x() * d.y();
    zz += z * z;
  }
  PointMoments Moments() const;
};

// Turns a plane to face the sensor (FORMAT.md: a visible face's outward
// normal points at the camera).
Plane FacingSensor(const Plane& plane, const Eigen::Vector3d& point_cam,
                   const Camera& camera);

}  // namespace rangebrep::segment_internal

#endif  // RANGEBREP_SEGMENT_PLANE_FIT_H_
