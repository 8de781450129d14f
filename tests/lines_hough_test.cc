// DetectJumpLines (thesis 3.2.2) on hand-drawn jump edge maps: ideal bands
// like the ones Sobel marks at a depth step, with the gradient direction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "rangebrep/lines.h"

namespace rangebrep {
namespace {

constexpr double kPi = 3.14159265358979323846;

JumpEdgeMap EmptyMap(int width, int height) {
  JumpEdgeMap map;
  map.width = width;
  map.height = height;
  map.magnitude.assign(width * height, 0.0f);
  map.direction.assign(width * height, 0.0f);
  map.is_jump.assign(width * height, 0);
  return map;
}

// Marks the pixels whose centres are within half_width of segment p0-p1
// (and project onto it), with the gradient direction the normal to the
// right of p0 -> p1 in image coordinates (the deeper side).
void DrawBand(JumpEdgeMap* map, const Eigen::Vector2d& p0,
              const Eigen::Vector2d& p1, double half_width = 1.0) {
  const Eigen::Vector2d along = (p1 - p0).normalized();
  const Eigen::Vector2d normal(-along.y(), along.x());
  const double length = (p1 - p0).norm();
  const float direction =
      static_cast<float>(std::atan2(normal.y(), normal.x()));
  for (int v = 0; v < map->height; ++v) {
    for (int u = 0; u < map->width; ++u) {
      const Eigen::Vector2d q = Eigen::Vector2d(u, v) - p0;
      const double t = q.dot(along);
      if (std::abs(q.dot(normal)) < half_width && t >= 0.0 && t <= length) {
        const int i = v * map->width + u;
        map->is_jump[i] = 1;
        map->direction[i] = direction;
        map->magnitude[i] = 1.0f;
      }
    }
  }
}

double DistanceToLine(const JumpLine& line, const Eigen::Vector2d& p) {
  return std::abs(line.line_uv.x() * p.x() + line.line_uv.y() * p.y() +
                  line.line_uv.z());
}

// The two end points match (p0, p1) in either order within tol.
void ExpectEnds(const JumpLine& line, const Eigen::Vector2d& p0,
                const Eigen::Vector2d& p1, double tol) {
  const double forward =
      std::max((line.start_uv - p0).norm(), (line.end_uv - p1).norm());
  const double backward =
      std::max((line.start_uv - p1).norm(), (line.end_uv - p0).norm());
  EXPECT_LT(std::min(forward, backward), tol)
      << "start " << line.start_uv.transpose() << " end "
      << line.end_uv.transpose() << " want " << p0.transpose() << " - "
      << p1.transpose();
}

// The index of the line whose end points are nearest (p0, p1), or -1.
int FindLine(const std::vector<JumpLine>& lines, const Eigen::Vector2d& p0,
             const Eigen::Vector2d& p1) {
  int best = -1;
  double best_error = 1e9;
  for (size_t k = 0; k < lines.size(); ++k) {
    const JumpLine& l = lines[k];
    const double e =
        std::min(std::max((l.start_uv - p0).norm(), (l.end_uv - p1).norm()),
                 std::max((l.start_uv - p1).norm(), (l.end_uv - p0).norm()));
    if (e < best_error) {
      best_error = e;
      best = static_cast<int>(k);
    }
  }
  return best;
}

void ExpectNormalised(const JumpLine& line) {
  EXPECT_NEAR(line.line_uv.head<2>().norm(), 1.0, 1e-12);
  // End points lie on the line.
  EXPECT_LT(DistanceToLine(line, line.start_uv), 1e-9);
  EXPECT_LT(DistanceToLine(line, line.end_uv), 1e-9);
}

TEST(DetectJumpLines, HorizontalBandGivesOneCentredLine) {
  JumpEdgeMap map = EmptyMap(256, 256);
  const Eigen::Vector2d p0(20, 40.5), p1(200, 40.5);
  DrawBand(&map, p0, p1);
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 1u);
  const JumpLine& line = lines[0];
  ExpectNormalised(line);
  // The gradient points down (+v), so the normal does: (0, 1, -40.5).
  EXPECT_NEAR(line.line_uv.x(), 0.0, 1e-9);
  EXPECT_NEAR(line.line_uv.y(), 1.0, 1e-9);
  EXPECT_NEAR(line.line_uv.z(), -40.5, 1e-9);
  ExpectEnds(line, p0, p1, 1.0);
  EXPECT_EQ(line.pixels.size(), 2u * 181u);  // rows 40 and 41, u 20..200
  EXPECT_NEAR(line.rms_px, 0.5, 1e-9);
  EXPECT_GT(line.votes, 150);
  EXPECT_EQ(line.face_label, 0);
  // start -> end runs along (-b, a).
  const Eigen::Vector2d along(-line.line_uv.y(), line.line_uv.x());
  EXPECT_GT((line.end_uv - line.start_uv).dot(along), 0.0);
}

TEST(DetectJumpLines, VerticalBandNeedsNoSpecialCase) {
  JumpEdgeMap map = EmptyMap(200, 300);
  const Eigen::Vector2d p0(120.5, 250), p1(120.5, 10);  // gradient +u
  DrawBand(&map, p0, p1);
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 1u);
  ExpectNormalised(lines[0]);
  EXPECT_NEAR(lines[0].line_uv.x(), 1.0, 1e-9);
  EXPECT_NEAR(lines[0].line_uv.y(), 0.0, 1e-9);
  EXPECT_NEAR(lines[0].line_uv.z(), -120.5, 1e-9);
  ExpectEnds(lines[0], p0, p1, 1.0);
  // Pixels are ordered from start to end.
  const std::vector<int>& px = lines[0].pixels;
  ASSERT_GE(px.size(), 2u);
  const double t_first = (px.front() / 200) * lines[0].line_uv.x();
  const double t_last = (px.back() / 200) * lines[0].line_uv.x();
  EXPECT_LT(t_first, t_last);  // t = a*v for a vertical line
}

TEST(DetectJumpLines, ThirtyDegreeLineIsSubpixelAccurate) {
  JumpEdgeMap map = EmptyMap(256, 256);
  const double angle = 30.0 * kPi / 180.0;
  const Eigen::Vector2d p0(30.3, 40.7);
  const Eigen::Vector2d p1 =
      p0 + 180.0 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  DrawBand(&map, p0, p1);
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 1u);
  ExpectNormalised(lines[0]);
  EXPECT_LT(DistanceToLine(lines[0], p0), 0.1);
  EXPECT_LT(DistanceToLine(lines[0], p1), 0.1);
  ExpectEnds(lines[0], p0, p1, 1.5);
  // Normal at 30 + 90 degrees, along the gradient.
  const double normal_angle =
      std::atan2(lines[0].line_uv.y(), lines[0].line_uv.x());
  EXPECT_NEAR(normal_angle * 180.0 / kPi, 120.0, 0.05);
}

TEST(DetectJumpLines, CrossingLinesAreBothWhole) {
  JumpEdgeMap map = EmptyMap(256, 256);
  const Eigen::Vector2d a0(20.5, 100.5), a1(230.5, 120.5);
  const Eigen::Vector2d b0(60.2, 220.1), b1(180.7, 15.4);
  DrawBand(&map, a0, a1);
  DrawBand(&map, b0, b1);
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 2u);
  const int ia = FindLine(lines, a0, a1), ib = FindLine(lines, b0, b1);
  ASSERT_NE(ia, ib);
  ExpectEnds(lines[ia], a0, a1, 1.5);
  ExpectEnds(lines[ib], b0, b1, 1.5);
  EXPECT_LT(DistanceToLine(lines[ia], a0), 0.2);
  EXPECT_LT(DistanceToLine(lines[ib], b1), 0.2);
}

TEST(DetectJumpLines, RectangleOutlineGivesFourLinesWithTheirCorners) {
  JumpEdgeMap map = EmptyMap(256, 200);
  // Counter-clockwise on screen (v down), so the gradient points outwards:
  // the rectangle is the near surface.
  const std::vector<Eigen::Vector2d> corners = {
      {60.5, 50.5}, {60.5, 150.5}, {190.5, 150.5}, {190.5, 50.5}};
  for (int k = 0; k < 4; ++k) DrawBand(&map, corners[k], corners[(k + 1) % 4]);
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 4u);
  std::vector<bool> used(4, false);
  for (int k = 0; k < 4; ++k) {
    const int i = FindLine(lines, corners[k], corners[(k + 1) % 4]);
    ASSERT_GE(i, 0);
    EXPECT_FALSE(used[i]);
    used[i] = true;
    ExpectNormalised(lines[i]);
    ExpectEnds(lines[i], corners[k], corners[(k + 1) % 4], 1.5);
    // The inside is the near side: a*u + b*v + c < 0 there.
    const Eigen::Vector3d& l = lines[i].line_uv;
    EXPECT_LT(l.x() * 125.0 + l.y() * 100.0 + l.z(), 0.0);
  }
  // Each jump pixel belongs to at most one line.
  std::vector<int> owner(map.is_jump.size(), -1);
  for (size_t k = 0; k < lines.size(); ++k) {
    for (int i : lines[k].pixels) {
      EXPECT_EQ(owner[i], -1) << "pixel " << i << " in two lines";
      EXPECT_EQ(map.is_jump[i], 1);
      owner[i] = static_cast<int>(k);
    }
  }
}

TEST(DetectJumpLines, LongGapSplitsShortGapDoesNot) {
  JumpEdgeMap map = EmptyMap(256, 128);
  // Gap of 10 pixels (> max_gap_pixels = 4) on row 30.5 ...
  DrawBand(&map, {20, 30.5}, {100, 30.5});
  DrawBand(&map, {111, 30.5}, {200, 30.5});
  // ... and of 3 pixels on row 90.5.
  DrawBand(&map, {20, 90.5}, {100, 90.5});
  DrawBand(&map, {104, 90.5}, {200, 90.5});
  std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 3u);
  const int left = FindLine(lines, {20, 30.5}, {100, 30.5});
  const int right = FindLine(lines, {111, 30.5}, {200, 30.5});
  const int whole = FindLine(lines, {20, 90.5}, {200, 90.5});
  ExpectEnds(lines[left], {20, 30.5}, {100, 30.5}, 1.0);
  ExpectEnds(lines[right], {111, 30.5}, {200, 30.5}, 1.0);
  ExpectEnds(lines[whole], {20, 90.5}, {200, 90.5}, 1.0);
  // A larger max_gap_pixels bridges the long gap too.
  HoughOptions options;
  options.max_gap_pixels = 12;
  lines = DetectJumpLines(map, options);
  ASSERT_EQ(lines.size(), 2u);
  ExpectEnds(lines[FindLine(lines, {20, 30.5}, {200, 30.5})], {20, 30.5},
             {200, 30.5}, 1.0);
}

TEST(DetectJumpLines, DashesAndScatteredNoiseAreNoLines) {
  JumpEdgeMap map = EmptyMap(256, 256);
  // Collinear dashes of 3 pixels, 7 pixels apart: short runs only.
  for (int u = 10; u < 240; u += 10) {
    for (int du = 0; du < 3; ++du) {
      const int i = 60 * 256 + u + du;
      map.is_jump[i] = 1;
      map.direction[i] = static_cast<float>(kPi / 2);
    }
  }
  // A diagonal dotted line: isolated pixels every 6 along it.
  for (int s = 0; s < 30; ++s) {
    const int i = (100 + 4 * s) * 256 + (20 + 4 * s);
    map.is_jump[i] = 1;
    map.direction[i] = static_cast<float>(-kPi / 4);
  }
  // 1.5% isolated pixels with random gradient directions.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pixel(0, 256 * 256 - 1);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int n = 0; n < 1000; ++n) {
    const int i = pixel(rng);
    map.is_jump[i] = 1;
    map.direction[i] = static_cast<float>(angle(rng));
  }
  EXPECT_TRUE(DetectJumpLines(map).empty());
}

TEST(DetectJumpLines, OneLineAmongIsolatedNoise) {
  JumpEdgeMap map = EmptyMap(256, 256);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> pixel(0, 256 * 256 - 1);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int n = 0; n < 1300; ++n) {  // 2%
    const int i = pixel(rng);
    map.is_jump[i] = 1;
    map.direction[i] = static_cast<float>(angle(rng));
  }
  const Eigen::Vector2d p0(40.2, 200.9), p1(210.6, 70.3);
  DrawBand(&map, p0, p1);
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_LT(DistanceToLine(lines[0], p0), 0.3);
  EXPECT_LT(DistanceToLine(lines[0], p1), 0.3);
  ExpectEnds(lines[0], p0, p1, 2.0);
}

TEST(DetectJumpLines, WideSobelBandGivesOneLine) {
  // Sobel can mark two pixels on each side of a step: a 4-pixel band.
  JumpEdgeMap map = EmptyMap(256, 256);
  const Eigen::Vector2d p0(30.0, 200.5), p1(220.0, 60.5);
  DrawBand(&map, p0, p1, 2.0);
  DrawBand(&map, {50.5, 20.0}, {50.5, 120.0}, 2.0);
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 2u);
  const int i = FindLine(lines, p0, p1);
  EXPECT_LT(DistanceToLine(lines[i], p0), 0.2);
  EXPECT_LT(DistanceToLine(lines[i], p1), 0.2);
  const int j = FindLine(lines, {50.5, 20.0}, {50.5, 120.0});
  EXPECT_NEAR(lines[j].line_uv.z() / -lines[j].line_uv.x(), 50.5, 1e-9);
  ExpectEnds(lines[j], {50.5, 20.0}, {50.5, 120.0}, 1.0);
}

TEST(DetectJumpLines, StrayGradientDirectionsGiveNoSecondLine) {
  // Real Sobel directions scatter along a band: a third of its pixels off by
  // 8-18 degrees (some beyond the voting window).
  JumpEdgeMap map = EmptyMap(256, 256);
  const Eigen::Vector2d p0(20.3, 40.2), p1(230.8, 150.6);
  DrawBand(&map, p0, p1, 2.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> off(8.0, 18.0);
  std::bernoulli_distribution pick(0.33), sign(0.5);
  for (size_t i = 0; i < map.is_jump.size(); ++i) {
    if (map.is_jump[i] && pick(rng)) {
      const double d = off(rng) * kPi / 180.0;
      map.direction[i] += static_cast<float>(sign(rng) ? d : -d);
    }
  }
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_LT(DistanceToLine(lines[0], p0), 0.3);
  EXPECT_LT(DistanceToLine(lines[0], p1), 0.3);
  ExpectEnds(lines[0], p0, p1, 2.0);
}

TEST(DetectJumpLines, TJunctionKeepsBothEnds) {
  JumpEdgeMap map = EmptyMap(256, 256);
  const Eigen::Vector2d a0(20, 100.5), a1(220, 100.5);   // the occluding edge
  const Eigen::Vector2d b0(120.5, 102), b1(120.5, 220);  // ends on it
  DrawBand(&map, a0, a1);
  DrawBand(&map, b0, b1);
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 2u);
  const int ia = FindLine(lines, a0, a1), ib = FindLine(lines, b0, b1);
  ASSERT_NE(ia, ib);
  ExpectEnds(lines[ia], a0, a1, 1.0);  // not split where b meets it
  ExpectEnds(lines[ib], b0, b1, 1.5);
}

TEST(DetectJumpLines, ShallowCrossingIsBridged) {
  JumpEdgeMap map = EmptyMap(256, 256);
  const Eigen::Vector2d a0(10.5, 120.5), a1(240.5, 120.5);
  const double angle = 25.0 * kPi / 180.0;
  const Eigen::Vector2d c(125.0, 120.5);
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  const Eigen::Vector2d b0 = c - 100.0 * d, b1 = c + 100.0 * d;
  DrawBand(&map, a0, a1);
  DrawBand(&map, b0, b1);
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 2u);
  ExpectEnds(lines[FindLine(lines, a0, a1)], a0, a1, 1.5);
  ExpectEnds(lines[FindLine(lines, b0, b1)], b0, b1, 1.5);
}

TEST(DetectJumpLines, NonFiniteDirectionsAreIgnored) {
  JumpEdgeMap map = EmptyMap(128, 128);
  DrawBand(&map, {10, 60.5}, {110, 60.5});
  int dropped = 0;
  for (int u = 10; u <= 110; u += 3) {
    map.direction[60 * 128 + u] = NAN;
    ++dropped;
  }
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].pixels.size(), 2u * 101u - dropped);
  for (int i : lines[0].pixels) EXPECT_TRUE(std::isfinite(map.direction[i]));
}

TEST(DetectJumpLines, SameResultWhateverCameBefore) {
  // The per-thread accumulator is reused between calls of any size.
  JumpEdgeMap small = EmptyMap(64, 48);
  DrawBand(&small, {5, 20.5}, {60, 30.5});
  JumpEdgeMap big = EmptyMap(300, 200);
  DrawBand(&big, {10.5, 10}, {280.5, 190});
  DrawBand(&big, {20, 150.5}, {250, 150.5});
  const std::vector<JumpLine> first = DetectJumpLines(small);
  DetectJumpLines(big);
  HoughOptions unguided;
  unguided.direction_window_deg = 90.0;
  DetectJumpLines(big, unguided);
  const std::vector<JumpLine> again = DetectJumpLines(small);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(again.size(), first.size());
  EXPECT_EQ(again[0].pixels, first[0].pixels);
  EXPECT_EQ(again[0].line_uv, first[0].line_uv);
  EXPECT_EQ(again[0].votes, first[0].votes);
}

TEST(DetectJumpLines, UnguidedWithoutDirections) {
  JumpEdgeMap map = EmptyMap(256, 200);
  const std::vector<Eigen::Vector2d> corners = {
      {60.5, 50.5}, {190.5, 50.5}, {120.5, 160.5}};
  for (int k = 0; k < 3; ++k) DrawBand(&map, corners[k], corners[(k + 1) % 3]);
  map.direction.clear();
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const int i = FindLine(lines, corners[k], corners[(k + 1) % 3]);
    ExpectEnds(lines[i], corners[k], corners[(k + 1) % 3], 2.0);
  }
}

TEST(DetectJumpLines, DeterministicAndOrderedByStrength) {
  JumpEdgeMap map = EmptyMap(256, 256);
  DrawBand(&map, {10.5, 10.5}, {60.5, 10.5});     // short
  DrawBand(&map, {20.5, 40.5}, {240.5, 200.5});   // long
  DrawBand(&map, {200.5, 20.5}, {200.5, 120.5});  // medium
  const std::vector<JumpLine> a = DetectJumpLines(map);
  const std::vector<JumpLine> b = DetectJumpLines(map);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].line_uv, b[k].line_uv);
    EXPECT_EQ(a[k].pixels, b[k].pixels);
  }
  EXPECT_GT(a[0].pixels.size(), a[1].pixels.size());
  EXPECT_GT(a[1].pixels.size(), a[2].pixels.size());
}

TEST(DetectJumpLines, ShortLineAboveMinPixelsIsFound) {
  JumpEdgeMap map = EmptyMap(64, 64);
  DrawBand(&map, {20, 30.5}, {26, 30.5});  // 2 x 7 pixels
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].pixels.size(), 14u);
  HoughOptions options;
  options.min_pixels = 15;
  EXPECT_TRUE(DetectJumpLines(map, options).empty());
}

TEST(DetectJumpLines, EmptyMapAndBadInput) {
  EXPECT_TRUE(DetectJumpLines(EmptyMap(0, 0)).empty());
  EXPECT_TRUE(DetectJumpLines(EmptyMap(32, 16)).empty());
  JumpEdgeMap map = EmptyMap(32, 16);
  map.is_jump.pop_back();
  EXPECT_THROW(DetectJumpLines(map), std::invalid_argument);
  map = EmptyMap(32, 16);
  map.direction.resize(5);
  EXPECT_THROW(DetectJumpLines(map), std::invalid_argument);
}

void ExpectBadField(const HoughOptions& options, const std::string& field) {
  try {
    options.Check();
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(HoughOptions, CheckNamesTheBadField) {
  EXPECT_NO_THROW(HoughOptions().Check());
  HoughOptions o;
  o.theta_step_deg = 0.0;
  ExpectBadField(o, "theta_step_deg");
  o = {};
  o.rho_step = -1.0;
  ExpectBadField(o, "rho_step");
  o = {};
  o.direction_window_deg = NAN;
  ExpectBadField(o, "direction_window_deg");
  o = {};
  o.neighbourhood = -1;
  ExpectBadField(o, "neighbourhood");
  o = {};
  o.min_pixels = 1;
  ExpectBadField(o, "min_pixels");
  o = {};
  o.max_gap_pixels = 0.0;
  ExpectBadField(o, "max_gap_pixels");
  o = {};
  o.max_distance_px = 0.1;
  ExpectBadField(o, "max_distance_px");
  o = {};
  o.sum_threshold = -3;
  ExpectBadField(o, "sum_threshold");
  o = {};
  o.votes_threshold = -3;
  ExpectBadField(o, "votes_threshold");
  o = {};
  o.suppress_distance_px = -1;
  ExpectBadField(o, "suppress_distance_px");
  o = {};
  o.min_length_px = -1;
  ExpectBadField(o, "min_length_px");
  o = {};
  o.theta_step_deg = 0.5;
  EXPECT_NO_THROW(o.Check());
  o.neighbourhood = 20;
  EXPECT_THROW(DetectJumpLines(EmptyMap(8, 8), o), std::invalid_argument);
}

}  // namespace
}  // namespace rangebrep
