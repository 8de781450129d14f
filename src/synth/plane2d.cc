#include "synth/plane2d.h"

#include <algorithm>
#include <cmath>

namespace rangebrep {
namespace {

double Orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
              const Eigen::Vector2d& c) {
  return Cross2(b - a, c - a);
}

bool OnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
               const Eigen::Vector2d& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

int Sign(double x) { return (x > 0) - (x < 0); }

}  // namespace

bool SegmentsTouch(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                   const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  const int o1 = Sign(Orient(a, b, c)), o2 = Sign(Orient(a, b, d));
  const int o3 = Sign(Orient(c, d, a)), o4 = Sign(Orient(c, d, b));
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && OnSegment(a, b, c)) || (o2 == 0 && OnSegment(a, b, d)) ||
         (o3 == 0 && OnSegment(c, d, a)) || (o4 == 0 && OnSegment(c, d, b));
}

Eigen::Vector2d ProjectPoint(const Eigen::Vector3d& p,
                             const Eigen::Vector3d& normal) {
  int k = 0;
  normal.cwiseAbs().maxCoeff(&k);
  // Cyclic order (k+1, k+2) keeps orientation when normal[k] > 0.
  const double a = p[(k + 1) % 3], b = p[(k + 2) % 3];
  return normal[k] >= 0 ? Eigen::Vector2d(a, b) : Eigen::Vector2d(b, a);
}

std::vector<Eigen::Vector2d> ProjectToPlane(
    const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& normal) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(ProjectPoint(p, normal));
  return out;
}

double TwiceArea(const std::vector<Eigen::Vector2d>& loop) {
  double sum = 0.0;
  for (size_t i = 0; i < loop.size(); ++i) {
    sum += Cross2(loop[i], loop[(i + 1) % loop.size()]);
  }
  return sum;
}

bool InsideLoops(const Eigen::Vector2d& p,
                 const std::vector<std::vector<Eigen::Vector2d>>& loops) {
  bool inside = false;
  for (const auto& loop : loops) {
    for (size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
      const Eigen::Vector2d& a = loop[i];
      const Eigen::Vector2d& b = loop[j];
      if ((a.y() > p.y()) != (b.y() > p.y()) &&
          p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
        inside = !inside;
      }
    }
  }
  return inside;
}

std::string SimplePolygonProblem(const std::vector<Eigen::Vector2d>& loop) {
  const size_t n = loop.size();
  if (n < 3) return "has fewer than 3 vertices";
  for (const auto& p : loop) {
    if (!p.allFinite()) return "has a non-finite coordinate";
  }
  double extent = 0.0;
  for (const auto& p : loop) extent = std::max(extent, (p - loop[0]).norm());
  if (!(std::abs(TwiceArea(loop)) > 1e-12 * extent * extent)) {
    return "has zero area";
  }
  for (size_t i = 0; i < n; ++i) {
    if (loop[i] == loop[(i + 1) % n]) return "repeats a vertex";
    for (size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      const Eigen::Vector2d &a = loop[i], &b = loop[(i + 1) % n];
      const Eigen::Vector2d &c = loop[j], &d = loop[(j + 1) % n];
      if (adjacent) {
        // Neighbours share one vertex; they must not fold back on each other.
        const Eigen::Vector2d& shared = j == i + 1 ? b : a;
        const Eigen::Vector2d& p = j == i + 1 ? a : b;
        const Eigen::Vector2d& q = j == i + 1 ? d : c;
        if (Orient(p, shared, q) == 0.0 && (p - shared).dot(q - shared) > 0) {
          return "folds back on itself";
        }
        continue;
      }
      if (SegmentsTouch(a, b, c, d)) return "intersects itself";
    }
  }
  return "";
}

}  // namespace rangebrep
