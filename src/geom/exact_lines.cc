// Exact planes, the camera's exact image map, and each face's candidate
// boundary lines (thesis 3.2.7, "combine").
#include <gmp.h>
#include <gmpxx.h>
#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <type_traits>

#include "geom/exact_geometry.h"

namespace rangebrep::geom {

ExactCamera::ExactCamera(const Camera& camera)
    : pinhole(camera.IsPinhole()),
      cx(camera.cx),
      cy(camera.cy),
      fx(camera.fx),
      fy(camera.fy),
      pixel_size(camera.pixel_size) {}

std::array<FT, 3> ExactCamera::Alpha(const ExactPlane& p) const {
  if (!pinhole) return {FT(0), FT(0), p.nz};
  const FT a = p.nx / fx, b = p.ny / fy;
  return {a, b, p.nz - a * cx - b * cy};
}

std::array<FT, 3> ExactCamera::Beta(const ExactPlane& p) const {
  if (pinhole) return {FT(0), FT(0), p.d};
  const FT a = p.nx * pixel_size, b = p.ny * pixel_size;
  return {a, b, p.d - a * cx - b * cy};
}

bool ExactCamera::RoofLine(const ExactPlane& p, const ExactPlane& q,
                           Line2* line) const {
  // alpha_p beta_q - alpha_q beta_p = 0, where one factor of each product is
  // a constant (the c of its coefficients).
  const std::array<FT, 3> alpha_p = Alpha(p), alpha_q = Alpha(q);
  const std::array<FT, 3> beta_p = Beta(p), beta_q = Beta(q);
  std::array<FT, 3> m;
  for (int k = 0; k < 3; ++k) {
    m[k] = pinhole ? alpha_p[k] * beta_q[2] - alpha_q[k] * beta_p[2]
                   : alpha_p[2] * beta_q[k] - alpha_q[2] * beta_p[k];
  }
  if (CGAL::is_zero(m[0]) && CGAL::is_zero(m[1])) return false;
  *line = Line2(m[0], m[1], m[2]);
  return true;
}

bool ExactCamera::BackProject(const ExactPlane& plane, const Point2& uv,
                              Point3* point) const {
  const std::array<FT, 3> alpha = Alpha(plane), beta = Beta(plane);
  const FT a = alpha[0] * uv.x() + alpha[1] * uv.y() + alpha[2];
  if (CGAL::is_zero(a)) return false;
  const FT t = -(beta[0] * uv.x() + beta[1] * uv.y() + beta[2]) / a;
  if (pinhole) {
    if (!CGAL::is_positive(t)) return false;
    *point = Point3(t * (uv.x() - cx) / fx, t * (uv.y() - cy) / fy, t);
  } else {
    *point = Point3((uv.x() - cx) * pixel_size, (uv.y() - cy) * pixel_size, t);
  }
  return true;
}

std::map<int, int> FaceIndexOfLabel(const ExactStageInput& input) {
  std::map<int, int> index;
  for (size_t f = 0; f < input.faces.size(); ++f) {
    index[input.faces[f].label] = static_cast<int>(f);
  }
  return index;
}

ExactPlane MakeExactPlane(const ExactStageInput::Face& face,
                          const ExactCamera& camera) {
  ExactPlane plane{FT(face.normal_cam.x()), FT(face.normal_cam.y()),
                   FT(face.normal_cam.z()), FT(face.d)};
  // The sensor on the positive side: the camera centre (pinhole), or
  // z = -infinity (orthographic).
  const bool flip =
      camera.pinhole ? CGAL::is_negative(plane.d) : CGAL::is_positive(plane.nz);
  if (flip) plane = ExactPlane{-plane.nx, -plane.ny, -plane.nz, -plane.d};
  return plane;
}

namespace {

using BorderSamples =
    std::map<std::pair<int, int>, std::vector<Eigen::Vector2d>>;

// Where two regions meet: the midpoint of every row and column step from a
// pixel of one to the next labelled pixel, when that is another region's,
// at most max_gap pixels on.
BorderSamples FindBorderSamples(const ExactStageInput& input, int max_gap) {
  BorderSamples out;
  const int w = input.width, h = input.height;
  auto scan = [&](int count, int length, auto at) {
    for (int line = 0; line < count; ++line) {
      int last_label = 0, last_pos = -1;
      for (int pos = 0; pos < length; ++pos) {
        const auto [index, uv] = at(line, pos);
        const int label = input.labels[index];
        if (label == 0) continue;
        if (last_label != 0 && label != last_label &&
            pos - last_pos <= max_gap + 1) {
          const Eigen::Vector2d mid = 0.5 * (uv + at(line, last_pos).second);
          out[std::minmax(label, last_label)].push_back(mid);
        }
        last_label = label;
        last_pos = pos;
      }
    }
  };
  scan(h, w, [&](int v, int u) {
    return std::make_pair(v * w + u, Eigen::Vector2d(u, v));
  });
  scan(w, h, [&](int u, int v) {
    return std::make_pair(v * w + u, Eigen::Vector2d(u, v));
  });
  return out;
}

// Thesis 3.2.7 "compare": a roof line is kept where the two regions'
// border runs along it, which a line of two nearly parallel planes, or of
// regions that meet at a jump, does not.
// The supported extent, when given, is where the near samples project onto
// the line (their extreme ones).
bool BorderFollows(const Line2& line,
                   const std::vector<Eigen::Vector2d>& border,
                   const ExactStageOptions& options,
                   std::array<Eigen::Vector2d, 2>* extent = nullptr) {
  const double a = CGAL::to_double(line.a()), b = CGAL::to_double(line.b());
  const double c = CGAL::to_double(line.c());
  const double norm = std::hypot(a, b);
  const Eigen::Vector2d normal(a / norm, b / norm),
      along(-normal.y(), normal.x());
  int near = 0;
  double t_min = HUGE_VAL, t_max = -HUGE_VAL;
  for (const Eigen::Vector2d& p : border) {
    const double distance = normal.dot(p) + c / norm;
    if (std::abs(distance) > options.roof_support_px) continue;
    ++near;
    t_min = std::min(t_min, along.dot(p));
    t_max = std::max(t_max, along.dot(p));
  }
  if (extent != nullptr && near > 0) {
    const Eigen::Vector2d foot = -(c / norm) * normal;  // nearest the origin
    *extent = {foot + t_min * along, foot + t_max * along};
  }
  return near > 0 && near >= options.min_roof_support * border.size();
}

// Which side of a roof line face a's pixels lie on along its supported
// extent: the sign of a u + b v + c there, by the pixels of both regions
// within reach_px of the line (a's on one side, b's on the other); 0 if
// they do not tell.
int SideOfFaceA(const ExactStageInput& input, const Line2& line,
                const std::array<Eigen::Vector2d, 2>& extent, int label_a,
                int label_b, double reach_px) {
  const double a = CGAL::to_double(line.a()), b = CGAL::to_double(line.b());
  const double c = CGAL::to_double(line.c());
  const double norm = std::hypot(a, b);
  const Eigen::Vector2d normal(a / norm, b / norm),
      along(-normal.y(), normal.x());
  const double t0 = std::min(along.dot(extent[0]), along.dot(extent[1]));
  const double t1 = std::max(along.dot(extent[0]), along.dot(extent[1]));
  const int u0 = std::max(
      0, static_cast<int>(
             std::floor(std::min(extent[0].x(), extent[1].x()) - reach_px)));
  const int u1 = std::min(
      input.width - 1, static_cast<int>(std::ceil(
                           std::max(extent[0].x(), extent[1].x()) + reach_px)));
  const int v0 = std::max(
      0, static_cast<int>(
             std::floor(std::min(extent[0].y(), extent[1].y()) - reach_px)));
  const int v1 = std::min(
      input.height - 1,
      static_cast<int>(
          std::ceil(std::max(extent[0].y(), extent[1].y()) + reach_px)));
  int score = 0;  // pixels saying a is on the positive side, minus contrary
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const int l = input.labels[static_cast<size_t>(v) * input.width + u];
      if (l != label_a && l != label_b) continue;
      const Eigen::Vector2d p(u, v);
      const double distance = normal.dot(p) + c / norm;
      const double t = along.dot(p);
      if (std::abs(distance) > reach_px || t < t0 || t > t1 || distance == 0) {
        continue;
      }
      score += (distance > 0) == (l == label_a) ? 1 : -1;
    }
  }
  return score > 0 ? 1 : score < 0 ? -1 : 0;
}

// The total-least-squares line of a region border's samples, if it is
// straight: enough samples, all within max_px of the line.
bool FitBorderLine(const std::vector<Eigen::Vector2d>& border,
                   const ExactStageOptions& options, double max_px,
                   Line2* line) {
  if (options.min_border_line_samples == 0 ||
      static_cast<int>(border.size()) < options.min_border_line_samples) {
    return false;
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : border) mean += p;
  mean /= static_cast<double>(border.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : border) {
    scatter += (p - mean) * (p - mean).transpose();
  }
  // The normal is the eigenvector of the smaller eigenvalue.
  const double sxx = scatter(0, 0), syy = scatter(1, 1), sxy = scatter(0, 1);
  const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);  // of the line
  const Eigen::Vector2d normal(-std::sin(angle), std::cos(angle));
  const double c = -normal.dot(mean);
  for (const Eigen::Vector2d& p : border) {
    if (std::abs(normal.dot(p) + c) > max_px) return false;
  }
  *line = Line2(FT(normal.x()), FT(normal.y()), FT(c));
  return true;
}

// A larger face gets a border's stretches too unless it has this many
// times the smaller's pixels (see MakeCandidateLines; on 1,309 random
// scenes: 4 -> 20 -> 100, corners 0.8490, 0.8497, 0.8498, and an ABW region
// lost at 100).
constexpr int kStretchesForBothRatio = 20;

// A face-face border is one line when a line fits all its samples within
// this, else its straight stretches (random scenes, corners found: 3 px
// 0.8816, 1.5 px 0.8827; at 1.5 px a border only bent at a corner of the
// smaller face gets that corner).
constexpr double kStraightBorderPx = 1.5;

struct Stretch {
  Line2 line;
  std::vector<Eigen::Vector2d> samples;  // those within half a pixel
};

// A border that is not straight as a whole (a face's outline around an
// end, or along two sides) can still have a straight stretch that no jump
// line covers (too short for Hough): the line through the most samples
// within half a pixel, when it has at least min_border_line_samples of
// them, refitted to them. Up to four such lines, each from the samples the
// ones before leave (random scenes, corners found: 0.834 with none, 0.845
// with two, 0.849 with four). Deterministic: candidate lines through pairs
// of up to kPairSamples evenly spaced samples, ranked by their inliers
// among kVoters evenly spaced ones (as good as all of them on the random
// scenes, and this step 85 M -> 18 M instructions on ABW image 1).
std::vector<Stretch> FitBorderStretches(std::vector<Eigen::Vector2d> border,
                                        const ExactStageOptions& options) {
  constexpr int kPairSamples = 16;
  constexpr int kVoters = 128;
  constexpr double kInlierPx = 0.5;
  std::vector<Stretch> out;
  const int min_samples = options.min_border_line_samples;
  if (min_samples == 0) return out;
  for (int round = 0; round < 4; ++round) {
    const int n = static_cast<int>(border.size());
    if (n < min_samples) break;
    const int step = std::max(1, n / kPairSamples);
    // Candidates are ranked by their inliers among at most kVoters evenly
    // spaced samples (a long border, around a large face, has thousands).
    const int vote_step = std::max(1, n / kVoters);
    int best = 0;
    Eigen::Vector3d best_line = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; i += step) {
      for (int j = i + step; j < n; j += step) {
        const Eigen::Vector2d d = border[j] - border[i];
        if (d.squaredNorm() < 4.0) continue;  // too close to fix a direction
        const Eigen::Vector2d normal =
            Eigen::Vector2d(-d.y(), d.x()).normalized();
        const double c = -normal.dot(border[i]);
        int inliers = 0;
        for (int k = 0; k < n; k += vote_step) {
          inliers += std::abs(normal.dot(border[k]) + c) <= kInlierPx;
        }
        if (inliers > best) {
          best = inliers;
          best_line = {normal.x(), normal.y(), c};
        }
      }
    }
    if (best * vote_step < min_samples) break;
    std::vector<Eigen::Vector2d> inliers, rest;
    for (const Eigen::Vector2d& p : border) {
      (std::abs(best_line.head<2>().dot(p) + best_line.z()) <= kInlierPx
           ? inliers
           : rest)
          .push_back(p);
    }
    Line2 line;
    if (!FitBorderLine(inliers, options, 2 * kInlierPx, &line)) break;
    out.push_back({line, std::move(inliers)});
    border = std::move(rest);
  }
  return out;
}

// Whether line passes within 1.5 pixels of four in five of the samples (a
// stretch's samples, within half a pixel of their own line: an existing
// line that close bounds the face there already; exact inputs' jump lines
// run there, and a second line beside them would only add slivers).
bool LineFollows(const Line2& line,
                 const std::vector<Eigen::Vector2d>& samples) {
  const double a = CGAL::to_double(line.a()), b = CGAL::to_double(line.b()),
               c = CGAL::to_double(line.c());
  const double norm = std::hypot(a, b);
  size_t near = 0;
  for (const Eigen::Vector2d& p : samples) {
    near += std::abs(a * p.x() + b * p.y() + c) <= 1.5 * norm;
  }
  return 5 * near >= 4 * samples.size();
}

// Whether p lies within max_px of line.
bool NearLine(const Line2& line, const Eigen::Vector2d& p, double max_px) {
  const double a = CGAL::to_double(line.a()), b = CGAL::to_double(line.b()),
               c = CGAL::to_double(line.c());
  return std::abs(a * p.x() + b * p.y() + c) <= max_px * std::hypot(a, b);
}

void AddUnique(const std::vector<CandidateLine>& lines, int id,
               std::vector<int>* face_lines) {
  const Line2& line = lines[id].line;
  for (int other : *face_lines) {
    const Line2& l = lines[other].line;
    if (l == line || l == line.opposite()) return;
  }
  face_lines->push_back(id);
}

}  // namespace

namespace {

// The convex hull of integer points sorted by (y, x), counter-clockwise,
// by Andrew's monotone chain (exact: integer cross products).
std::vector<Eigen::Vector2i> ConvexHull(const std::vector<Eigen::Vector2i>& p) {
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2i& o, const Eigen::Vector2i& a,
                  const Eigen::Vector2i& b) {
    return static_cast<int64_t>(a.x() - o.x()) * (b.y() - o.y()) -
           static_cast<int64_t>(a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2i> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {  // one chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // the other
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

// A line that passes farther than options.line_reach_px from every border
// pixel of a face, without crossing it, can only split cells outside the
// face: it is dropped from that face's arrangement (fewer lines, a smaller
// sweep). The signed distances' extremes over the border pixels are those
// over their convex hull: the line is kept where the least is at most the
// reach and the greatest at least minus the reach.
void DropFarLines(const ExactStageInput& input,
                  const ExactStageOptions& options, CandidateLines* lines) {
  if (options.line_reach_px <= 0) return;
  const int w = input.width, h = input.height;
  const std::map<int, int> face_of_label = FaceIndexOfLabel(input);
  std::vector<std::vector<Eigen::Vector2i>> border(input.faces.size());
  for (int v = 0; v < h; ++v) {
    int last_label = 0;
    std::vector<Eigen::Vector2i>* pixels = nullptr;
    for (int u = 0; u < w; ++u) {
      const int l = input.labels[v * w + u];
      if (l <= 0) continue;
      const bool edge = u == 0 || v == 0 || u + 1 == w || v + 1 == h ||
                        input.labels[v * w + u - 1] != l ||
                        input.labels[v * w + u + 1] != l ||
                        input.labels[(v - 1) * w + u] != l ||
                        input.labels[(v + 1) * w + u] != l;
      if (!edge) continue;
      if (l != last_label) {
        last_label = l;
        const auto face = face_of_label.find(l);
        pixels = face == face_of_label.end() ? nullptr : &border[face->second];
      }
      if (pixels != nullptr) pixels->emplace_back(u, v);
    }
  }
  for (size_t f = 0; f < input.faces.size(); ++f) {
    const std::vector<Eigen::Vector2i> hull = ConvexHull(border[f]);
    std::vector<int> kept;
    for (int id : lines->per_face[f]) {
      const Line2& line = lines->lines[id].line;
      bool keep = lines->lines[id].kind == LineKind::kBorder;
      if (!keep && !hull.empty()) {
        const double a = CGAL::to_double(line.a()),
                     b = CGAL::to_double(line.b()),
                     c = CGAL::to_double(line.c());
        const double norm = std::hypot(a, b);
        double least = HUGE_VAL, greatest = -HUGE_VAL;
        for (const Eigen::Vector2i& p : hull) {
          const double d = (a * p.x() + b * p.y() + c) / norm;
          least = std::min(least, d);
          greatest = std::max(greatest, d);
        }
        keep = least <= options.line_reach_px &&
               greatest >= -options.line_reach_px;
      }
      if (keep) kept.push_back(id);
    }
    lines->per_face[f] = std::move(kept);
  }
}

}  // namespace

CandidateLines MakeCandidateLines(const ExactStageInput& input,
                                  const std::vector<ExactPlane>& planes,
                                  const ExactCamera& camera,
                                  const ExactStageOptions& options) {
  const BorderSamples border = FindBorderSamples(input, options.border_gap_px);
  const int faces = static_cast<int>(input.faces.size());
  CandidateLines out;
  out.per_face.resize(faces);
  out.box_per_face.resize(faces);
  const std::map<int, int> index_of_label = FaceIndexOfLabel(input);

  // The image border: pixel centres are integers, so the frame is half a
  // pixel outside them.
  const FT half(0.5);
  const FT right = FT(input.width) - half, bottom = FT(input.height) - half;
  for (const Line2& border :
       {Line2(FT(1), FT(0), half), Line2(FT(1), FT(0), -right),
        Line2(FT(0), FT(1), half), Line2(FT(0), FT(1), -bottom)}) {
    out.lines.push_back({border, LineKind::kBorder});
  }
  for (int f = 0; f < faces; ++f) {
    for (int k = 0; k < 4; ++k) out.per_face[f].push_back(k);
  }

  std::vector<std::vector<int>> neighbours(faces);
  for (const RegionAdjacency& adjacency : input.adjacency) {
    const auto a = index_of_label.find(adjacency.label_a);
    const auto b = index_of_label.find(adjacency.label_b);
    if (a == index_of_label.end() || b == index_of_label.end()) continue;
    neighbours[a->second].push_back(b->second);
    neighbours[b->second].push_back(a->second);
    if (adjacency.kind == BorderKind::kJump) continue;
    Line2 line;
    if (!camera.RoofLine(planes[a->second], planes[b->second], &line)) continue;
    const auto samples = border.find({adjacency.label_a, adjacency.label_b});
    std::array<Eigen::Vector2d, 2> extent;
    if (samples == border.end() ||
        !BorderFollows(line, samples->second, options, &extent)) {
      continue;
    }
    const int id = static_cast<int>(out.lines.size());
    out.lines.push_back({line, LineKind::kRoof, a->second, b->second});
    out.lines.back().extent = extent;
    out.lines.back().side_a =
        SideOfFaceA(input, line, extent, adjacency.label_a, adjacency.label_b,
                    options.roof_support_px);
    AddUnique(out.lines, id, &out.per_face[a->second]);
    AddUnique(out.lines, id, &out.per_face[b->second]);
  }

  // A jump line bounds its own face, and may bound the faces beside it
  // (an occluded face ends where its occluder's outline passes).
  for (size_t j = 0; j < input.jump_lines.size(); ++j) {
    const ExactStageInput::Line& jump = input.jump_lines[j];
    const auto owner = index_of_label.find(jump.face_label);
    if (owner == index_of_label.end()) continue;
    const int id = static_cast<int>(out.lines.size());
    out.lines.push_back({Line2(FT(jump.line_uv.x()), FT(jump.line_uv.y()),
                               FT(jump.line_uv.z())),
                         LineKind::kJump, -1, -1, static_cast<int>(j)});
    AddUnique(out.lines, id, &out.per_face[owner->second]);
    for (int n : neighbours[owner->second]) {
      AddUnique(out.lines, id, &out.per_face[n]);
    }
  }
  // Two adjacent regions with no roof line along their border (none passed
  // "compare") would each reach into the other's cells: the line fitted to
  // their border separates them, when the border is straight. It is a jump
  // edge of both (their planes do not meet there). A jump line near the
  // border does not make it redundant: Hough voting across a band of close
  // parallel edges (a flight of stairs seen edge-on) can peak on a line
  // that crosses the band, and the thin faces between lose their length.
  // The arrangement keeps whichever lines the pixels support.
  for (const RegionAdjacency& adjacency : input.adjacency) {
    const auto a = index_of_label.find(adjacency.label_a);
    const auto b = index_of_label.find(adjacency.label_b);
    if (a == index_of_label.end() || b == index_of_label.end()) continue;
    const auto samples = border.find({adjacency.label_a, adjacency.label_b});
    if (samples == border.end()) continue;
    // Roof lines of either face that the border runs along.
    std::vector<int> separating;
    for (int face : {a->second, b->second}) {
      for (int id : out.per_face[face]) {
        if (out.lines[id].kind == LineKind::kRoof &&
            BorderFollows(out.lines[id].line, samples->second, options)) {
          separating.push_back(id);
        }
      }
    }
    // A border's straight stretches bound the smaller face there, and the
    // larger one too unless it has kStretchesForBothRatio times the pixels
    // (the background around an object, which a line crossing it would
    // cut, losing the cells along it). Where asked, a stretch that a line
    // of the smaller face runs along already adds nothing.
    const int smaller =
        input.faces[a->second].pixel_count <= input.faces[b->second].pixel_count
            ? a->second
            : b->second;
    const int larger = smaller == a->second ? b->second : a->second;
    const bool both = input.faces[larger].pixel_count <=
                      kStretchesForBothRatio * input.faces[smaller].pixel_count;
    auto add_stretches =
        [&](const std::vector<Eigen::Vector2d>& stretch_samples,
            bool unless_followed) {
          for (const Stretch& stretch :
               FitBorderStretches(stretch_samples, options)) {
            bool followed = false;
            for (int id : out.per_face[smaller]) {
              if (!unless_followed) break;
              followed =
                  followed || LineFollows(out.lines[id].line, stretch.samples);
            }
            if (followed) continue;
            const int id = static_cast<int>(out.lines.size());
            out.lines.push_back({stretch.line, LineKind::kJump});
            AddUnique(out.lines, id, &out.per_face[smaller]);
            if (both) AddUnique(out.lines, id, &out.per_face[larger]);
          }
        };
    if (!separating.empty()) {
      // Part roof, part jump (a box side on the floor, whose outline then
      // passes in front of the floor): the samples away from the roof
      // lines may hold a jump stretch that Hough found too short (random
      // scenes, corners found 0.8667 -> 0.8707).
      std::vector<Eigen::Vector2d> rest;
      for (const Eigen::Vector2d& p : samples->second) {
        bool near = false;
        for (int id : separating) {
          near =
              near || NearLine(out.lines[id].line, p, options.roof_support_px);
        }
        if (!near) rest.push_back(p);
      }
      add_stretches(rest, true);
      continue;
    }
    Line2 line;
    if (FitBorderLine(samples->second, options, kStraightBorderPx, &line)) {
      const int id = static_cast<int>(out.lines.size());
      out.lines.push_back({line, LineKind::kJump});
      AddUnique(out.lines, id, &out.per_face[a->second]);
      AddUnique(out.lines, id, &out.per_face[b->second]);
      continue;
    }
    add_stretches(samples->second, false);
  }
  // A face's border with unlabelled pixels (no data, or pixels no region
  // took) bounds it in the same way, where it has straight stretches. (Of
  // two neighbours one is unlabelled, so l + m is the other's label.)
  std::map<int, std::vector<Eigen::Vector2d>> open_border;
  const int w = input.width, h = input.height;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int l = input.labels[v * w + u];
      if (u + 1 < w) {
        const int m = input.labels[v * w + u + 1];
        if ((l == 0) != (m == 0)) open_border[l + m].emplace_back(u + 0.5, v);
      }
      if (v + 1 < h) {
        const int m = input.labels[(v + 1) * w + u];
        if ((l == 0) != (m == 0)) open_border[l + m].emplace_back(u, v + 0.5);
      }
    }
  }
  for (const auto& [label, samples] : open_border) {
    const auto face = index_of_label.find(label);
    if (face == index_of_label.end()) continue;
    std::vector<int>& face_lines = out.per_face[face->second];
    for (const Stretch& stretch : FitBorderStretches(samples, options)) {
      // Where a line of the face runs along the stretch already (a jump
      // line, exact for exact inputs), it bounds the face there.
      bool followed = false;
      for (int id : face_lines) {
        followed = followed || LineFollows(out.lines[id].line, stretch.samples);
      }
      if (followed) continue;
      const int id = static_cast<int>(out.lines.size());
      out.lines.push_back({stretch.line, LineKind::kJump});
      AddUnique(out.lines, id, &face_lines);
    }
  }
  DropFarLines(input, options, &out);
  return out;
}

namespace {

// The exact value as a GMP rational (Epeck's exact type is gmpxx's
// mpq_class where GMPXX is found, as on Debian; otherwise through text).
template <typename Exact>
void ToMpq(const Exact& x, mpq_t out) {
  if constexpr (std::is_same_v<Exact, mpq_class>) {
    mpq_set(out, x.get_mpq_t());
  } else {
    std::ostringstream text;
    text << x;
    mpq_set_str(out, text.str().c_str(), 10);
    mpq_canonicalize(out);
  }
}

}  // namespace

std::string ExactString(const FT& x) {
  mpq_t q;
  mpq_init(q);
  ToMpq(CGAL::exact(x), q);
  char* digits = mpq_get_str(nullptr, 10, q);
  std::string out(digits);
  void (*free_function)(void*, size_t);
  mp_get_memory_functions(nullptr, nullptr, &free_function);
  free_function(digits, std::strlen(digits) + 1);
  mpq_clear(q);
  return out;
}

double RoundToNearest(const FT& x) {
  mpq_t q;
  mpq_init(q);
  ToMpq(CGAL::exact(x), q);
  mpfr_t f;
  mpfr_init2(f, 53);
  mpfr_set_q(f, q, MPFR_RNDN);
  const double out = mpfr_get_d(f, MPFR_RNDN);
  mpfr_clear(f);
  mpq_clear(q);
  return out;
}

void AddPixelBoxLines(const ExactStageInput& input,
                      const std::vector<PixelBox>& boxes,
                      const std::vector<int>& faces, double margin_px,
                      CandidateLines* lines) {
  for (int f : faces) {
    const int label = input.faces[f].label;
    const PixelBox& box = boxes[f];
    // Calls visit(u, v) for each of the face's pixels (within its box).
    auto for_pixels = [&](auto&& visit) {
      for (int v = box.v0; v <= box.v1; ++v) {
        const int* row =
            input.labels.data() + static_cast<size_t>(v) * input.width;
        for (int u = box.u0; u <= box.u1; ++u) {
          if (row[u] == label) visit(Eigen::Vector2d(u, v));
        }
      }
    };
    // The principal axes from the second moments about the box's corner
    // (shifted sums keep the variances accurate)...
    const Eigen::Vector2d origin(box.u0, box.v0);
    int n = 0;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d square = Eigen::Matrix2d::Zero();
    for_pixels([&](const Eigen::Vector2d& uv) {
      const Eigen::Vector2d d = uv - origin;
      ++n;
      sum += d;
      square += d * d.transpose();
    });
    if (n == 0) continue;
    const Eigen::Vector2d mean = sum / n;
    const Eigen::Matrix2d scatter = square / n - mean * mean.transpose();
    const double angle =
        0.5 * std::atan2(2 * scatter(0, 1), scatter(0, 0) - scatter(1, 1));
    const Eigen::Vector2d d(std::cos(angle), std::sin(angle)), e(-d.y(), d.x());
    // ...then the pixels' extent along each.
    Eigen::Vector4d extent(HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL);
    for_pixels([&](const Eigen::Vector2d& uv) {
      extent[0] = std::min(extent[0], d.dot(uv));
      extent[1] = std::max(extent[1], d.dot(uv));
      extent[2] = std::min(extent[2], e.dot(uv));
      extent[3] = std::max(extent[3], e.dot(uv));
    });
    // d . uv = extent[0] - margin etc., as a u + b v + c = 0.
    const std::array<Eigen::Vector3d, 4> sides = {
        Eigen::Vector3d(d.x(), d.y(), margin_px - extent[0]),
        Eigen::Vector3d(d.x(), d.y(), -extent[1] - margin_px),
        Eigen::Vector3d(e.x(), e.y(), margin_px - extent[2]),
        Eigen::Vector3d(e.x(), e.y(), -extent[3] - margin_px)};
    for (const Eigen::Vector3d& side : sides) {
      const int id = static_cast<int>(lines->lines.size());
      lines->lines.push_back(
          {Line2(FT(side.x()), FT(side.y()), FT(side.z())), LineKind::kJump});
      AddUnique(lines->lines, id, &lines->box_per_face[f]);
    }
  }
}

}  // namespace rangebrep::geom
