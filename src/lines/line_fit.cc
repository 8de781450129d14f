#include "lines/line_fit.h"

#include <algorithm>
#include <cmath>

namespace rangebrep::lines_internal {

LineMoments::Fit LineMoments::Solve() const {
  Fit fit;
  if (count_ < 2) return fit;
  const double n = count_;
  const double mu = su_ / n, mv = sv_ / n;
  // Central second moments of the scatter.
  const double cuu = std::max(0.0, suu_ / n - mu * mu);
  const double cvv = std::max(0.0, svv_ / n - mv * mv);
  const double cuv = suv_ / n - mu * mv;
  const double half_diff = 0.5 * (cuu - cvv);
  const double root = std::hypot(half_diff, cuv);
  const double major = 0.5 * (cuu + cvv) + root;
  if (!(major > 1e-12)) return fit;  // all points coincide
  // The principal axis is at angle phi; the normal is perpendicular to it.
  const double phi = 0.5 * std::atan2(2.0 * cuv, cuu - cvv);
  const double a = -std::sin(phi), b = std::cos(phi);
  fit.centroid = origin_ + Eigen::Vector2d(mu, mv);
  fit.line = {a, b, -(a * fit.centroid.x() + b * fit.centroid.y())};
  fit.rms = std::sqrt(std::max(0.0, 0.5 * (cuu + cvv) - root));
  fit.ok = true;
  return fit;
}

}  // namespace rangebrep::lines_internal
