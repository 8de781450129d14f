// Jump lines made to meet the corners they end at (DESIGN.md
// "unification"): each face's own jump line from the Hough transform ends
// near, not at, the point where its roof lines meet or where the
// neighbouring face's jump line ends, so two faces would see two corners a
// fraction of a pixel apart. Thesis 3.2.9 merges such vertices by an
// epsilon; here the lines are turned once so the corners are one exact
// point.
#include <algorithm>
#include <cmath>
#include <map>

#include "geom/exact_geometry.h"

namespace rangebrep::geom {

namespace {

Eigen::Vector2d ToDouble(const Point2& p) {
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y())};
}

// The distance from p to the nearer end of a jump line's pixels; infinite
// where its extent is unknown (exact inputs: their lines are not snapped).
double DistanceToEnd(const ExactStageInput::Line& line,
                     const Eigen::Vector2d& p) {
  if (line.start_uv == line.end_uv) return HUGE_VAL;
  return std::min((p - line.start_uv).norm(), (p - line.end_uv).norm());
}

}  // namespace

void SnapJumpLines(const ExactStageInput& input,
                   const ExactStageOptions& options, CandidateLines* lines) {
  const std::map<int, int> index_of_label = FaceIndexOfLabel(input);
  auto owner = [&](int id) {
    const CandidateLine& c = lines->lines[id];
    if (c.kind != LineKind::kJump || c.jump < 0) return -1;
    const auto found = index_of_label.find(input.jump_lines[c.jump].face_label);
    return found == index_of_label.end() ? -1 : found->second;
  };
  // A corner is near both lines' ends: their pixels stop a little short of
  // it (Sobel bands, mixed pixels), hence the slack.
  const double near_end = 2.0 * options.snap_px + 2.0;
  std::map<int, std::vector<Point2>> snaps;  // jump line -> points
  auto snapped_near = [&](int id, const Eigen::Vector2d& p) {
    const auto found = snaps.find(id);
    if (found == snaps.end()) return false;
    for (const Point2& q : found->second) {
      if ((ToDouble(q) - p).norm() <= options.snap_px) return true;
    }
    return false;
  };
  // First the face's corners where two roof lines meet (three planes, the
  // best-determined points there are): a jump line of the face ending
  // there passes through it.
  const int faces = static_cast<int>(input.faces.size());
  for (int f = 0; f < faces; ++f) {
    std::vector<int> roofs, jumps;
    for (int id : lines->per_face[f]) {
      if (lines->lines[id].kind == LineKind::kRoof) roofs.push_back(id);
      if (owner(id) == f) jumps.push_back(id);
    }
    for (size_t i = 0; i < roofs.size(); ++i) {
      for (size_t j = i + 1; j < roofs.size(); ++j) {
        const auto cut = CGAL::intersection(lines->lines[roofs[i]].line,
                                            lines->lines[roofs[j]].line);
        if (!cut) continue;
        const Point2* corner = boost::get<Point2>(&*cut);
        if (corner == nullptr) continue;
        const Eigen::Vector2d c = ToDouble(*corner);
        for (int id : jumps) {
          const Line2& line = lines->lines[id].line;
          const double a = CGAL::to_double(line.a()),
                       b = CGAL::to_double(line.b()),
                       cc = CGAL::to_double(line.c());
          if (std::abs(a * c.x() + b * c.y() + cc) >
                  options.snap_px * std::hypot(a, b) ||
              DistanceToEnd(input.jump_lines[lines->lines[id].jump], c) >
                  near_end ||
              snapped_near(id, c)) {
            continue;
          }
          snaps[id].push_back(*corner);
        }
      }
    }
  }
  // Then the ends of roof lines at the outline, where each of the two
  // faces has its own jump line.
  for (const CandidateLine& roof : lines->lines) {
    if (roof.kind != LineKind::kRoof) continue;
    for (int a : lines->per_face[roof.face_a]) {
      if (owner(a) != roof.face_a) continue;
      for (int b : lines->per_face[roof.face_b]) {
        if (owner(b) != roof.face_b || a == b) continue;
        const auto cut_a = CGAL::intersection(roof.line, lines->lines[a].line);
        const auto cut_b = CGAL::intersection(roof.line, lines->lines[b].line);
        if (!cut_a || !cut_b) continue;
        const Point2* pa = boost::get<Point2>(&*cut_a);
        const Point2* pb = boost::get<Point2>(&*cut_b);
        if (pa == nullptr || pb == nullptr) continue;
        const Eigen::Vector2d da = ToDouble(*pa), db = ToDouble(*pb);
        if ((da - db).norm() > options.snap_px) continue;
        if (DistanceToEnd(input.jump_lines[lines->lines[a].jump], da) >
                near_end ||
            DistanceToEnd(input.jump_lines[lines->lines[b].jump], db) >
                near_end) {
          continue;
        }
        if (snapped_near(a, da) || snapped_near(b, db)) continue;
        const Point2 mid = CGAL::midpoint(*pa, *pb);
        snaps[a].push_back(mid);
        snaps[b].push_back(mid);
      }
    }
  }
  for (auto& [id, points] : snaps) {
    CandidateLine& candidate = lines->lines[id];
    const ExactStageInput::Line& jump = input.jump_lines[candidate.jump];
    Line2 moved;
    if (points.size() >= 2) {
      // Through the two snap points farthest apart (one at each end).
      size_t best_i = 0, best_j = 1;
      double best = -1;
      for (size_t i = 0; i < points.size(); ++i) {
        for (size_t j = i + 1; j < points.size(); ++j) {
          const double d = (ToDouble(points[i]) - ToDouble(points[j])).norm();
          if (d > best) best = d, best_i = i, best_j = j;
        }
      }
      if (points[best_i] == points[best_j]) {
        moved = Line2(points[best_i], candidate.line.direction());
      } else {
        moved = Line2(points[best_i], points[best_j]);
      }
    } else if (jump.start_uv == jump.end_uv) {
      moved = Line2(points[0], candidate.line.direction());
    } else {
      // Turned about its far end.
      const Eigen::Vector2d p = ToDouble(points[0]);
      const Eigen::Vector2d far =
          (p - jump.start_uv).norm() > (p - jump.end_uv).norm() ? jump.start_uv
                                                                : jump.end_uv;
      const Point2 far_point(far.x(), far.y());
      if (far_point == points[0]) continue;
      moved = Line2(points[0], far_point);
    }
    // Keep the side the line's owner is on (its near side).
    if (CGAL::is_negative(
            moved.direction().dx() * candidate.line.direction().dx() +
            moved.direction().dy() * candidate.line.direction().dy())) {
      moved = moved.opposite();
    }
    candidate.line = moved;
  }
}

}  // namespace rangebrep::geom
