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
  void Add(const Eigen::Vector3d& point_cam) {
    const Eigen::Vector3d p = point_cam - origin_;
    ++count_;
    sum_ += p;
    outer_ += p * p.transpose();
  }
  void Merge(const PointMoments& other);
  int count() const { return count_; }
  Eigen::Vector3d Centroid() const { return origin_ + sum_ / count_; }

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

// Turns a plane to face the sensor (FORMAT.md: a visible face's outward
// normal points at the camera).
Plane FacingSensor(const Plane& plane, const Eigen::Vector3d& point_cam,
                   const Camera& camera);

}  // namespace rangebrep::segment_internal

#endif  // RANGEBREP_SEGMENT_PLANE_FIT_H_
