// Small 2D geometry helpers of the synth stage: polygons in a face's plane.
#ifndef RANGEBREP_SYNTH_PLANE2D_H_
#define RANGEBREP_SYNTH_PLANE2D_H_

#include <Eigen/Core>
#include <string>
#include <vector>

namespace rangebrep {

inline double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// True when the closed segments ab and cd share a point.
bool SegmentsTouch(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                   const Eigen::Vector2d& c, const Eigen::Vector2d& d);

// Every point in 2D coordinates of a plane with normal `normal`: the two
// coordinates other than the normal's largest, ordered so that a loop CCW
// seen from the side the normal points to stays CCW.
std::vector<Eigen::Vector2d> ProjectToPlane(
    const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal);
Eigen::Vector2d ProjectPoint(const Eigen::Vector3d& point,
                             const Eigen::Vector3d& normal);

// Twice the signed area (positive for CCW).
double TwiceArea(const std::vector<Eigen::Vector2d>& loop);

// Even-odd rule over all loops (so holes are outside).
bool InsideLoops(const Eigen::Vector2d& p,
                 const std::vector<std::vector<Eigen::Vector2d>>& loops);

// "" when the loop is a simple polygon of non-zero area, else the problem.
std::string SimplePolygonProblem(const std::vector<Eigen::Vector2d>& loop);

}  // namespace rangebrep

#endif  // RANGEBREP_SYNTH_PLANE2D_H_
