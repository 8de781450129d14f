// Internal helpers of the eval stage: total-least-squares planes and angles
// between normals.
#ifndef RANGEBREP_EVAL_PLANE_FIT_H_
#define RANGEBREP_EVAL_PLANE_FIT_H_

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "rangebrep/camera.h"

namespace rangebrep::eval_internal {

struct Plane {
  Eigen::Vector3d normal;  // unit
  Eigen::Vector3d centroid;
};

// Total least squares (PCA): the plane through the centroid normal to the
// direction of least spread. None for fewer than 3 points.
std::optional<Plane> FitPlaneTls(const std::vector<Eigen::Vector3d>& points);

// The TLS plane, refitted up to three times to the points within 2.5 rms
// of the last: a region's plane, not its outliers' (ABW ground-truth
// regions hold wrong depths that tilt a plain TLS plane by up to 68
// degrees). None for fewer than 3 points.
std::optional<Plane> FitPlaneRobust(const std::vector<Eigen::Vector3d>& points);

// The largest distance of a point from the plane.
double MaxDistance(const Plane& plane,
                   const std::vector<Eigen::Vector3d>& points);

// The normal flipped, if needed, to point at the sensor from point_cam.
Eigen::Vector3d TowardsSensor(const Eigen::Vector3d& normal,
                              const Eigen::Vector3d& point_cam,
                              const Camera& camera);

// The angle between two directions in degrees, exactly 0 for equal ones
// (atan2 of |a x b| and a . b, well conditioned near 0 and 180).
double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace rangebrep::eval_internal

#endif  // RANGEBREP_EVAL_PLANE_FIT_H_
