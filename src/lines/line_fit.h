// Total least squares line fits (orthogonal regression) for the lines stage.
#ifndef RANGEBREP_LINES_LINE_FIT_H_
#define RANGEBREP_LINES_LINE_FIT_H_

#include <Eigen/Core>

namespace rangebrep::lines_internal {

// The line a*u + b*v + c = 0 (a^2 + b^2 = 1) minimising the sum of squared
// orthogonal distances of the points added: through their centroid, normal
// to the principal axis of their scatter.
class LineMoments {
 public:
  // Coordinates are taken relative to origin, for precision.
  explicit LineMoments(const Eigen::Vector2d& origin = Eigen::Vector2d::Zero())
      : origin_(origin) {}

  void Add(double u, double v) {
    const double x = u - origin_.x(), y = v - origin_.y();
    ++count_;
    su_ += x;
    sv_ += y;
    suu_ += x * x;
    suv_ += x * y;
    svv_ += y * y;
  }
  int count() const { return count_; }

  struct Fit {
    bool ok = false;  // at least two distinct points
    Eigen::Vector3d line = Eigen::Vector3d::Zero();
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    double rms = 0.0;  // root mean square orthogonal distance
  };
  Fit Solve() const;

 private:
  Eigen::Vector2d origin_;
  int count_ = 0;
  double su_ = 0, sv_ = 0, suu_ = 0, suv_ = 0, svv_ = 0;
};

}  // namespace rangebrep::lines_internal

#endif  // RANGEBREP_LINES_LINE_FIT_H_
