// LabelJumpLines (thesis 3.2.6) on a hand-made scene: a slanted near plane
// (region 1) in front of a far plane (region 2), seen orthographically.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rangebrep/lines.h"

namespace rangebrep {
namespace {

constexpr int kSize = 80;
// The near face covers u in [20, 50), v in [16, 56): its outline runs
// through the pixel boundaries u = 19.5 and 49.5, v = 15.5 and 55.5.
constexpr int kU0 = 20, kU1 = 50, kV0 = 16, kV1 = 56;

bool InNear(int u, int v) { return u >= kU0 && u < kU1 && v >= kV0 && v < kV1; }

double NearZ(int u, int v) { return 60.0 + 0.3 * u + 0.1 * v; }

Plane PlaneOf(double zu, double zv, double z0) {
  // Z = z0 + zu * X + zv * Y (X = u, Y = v): zu X + zv Y - Z + z0 = 0,
  // normal towards the sensor (negative z).
  const Eigen::Vector3d n(zu, zv, -1.0);
  Plane plane;
  plane.normal_cam = n.normalized();
  plane.d = z0 / n.norm();
  return plane;
}

struct Scene {
  PointGrid grid;
  Segmentation segmentation;
};

// far_valid = false: the far plane is unmeasured background.
Scene MakeScene(bool far_valid = true) {
  Scene s;
  Camera& c = s.grid.camera;
  c.model = CameraModel::kOrthographic;
  c.width = c.height = kSize;
  c.cx = c.cy = 0.0;
  c.pixel_size = 1.0;
  s.grid.width = s.grid.height = kSize;
  s.grid.point_cam.resize(kSize * kSize);
  s.grid.valid.assign(kSize * kSize, 1);
  Segmentation& seg = s.segmentation;
  seg.width = seg.height = kSize;
  seg.labels.assign(kSize * kSize, 0);
  for (int v = 0; v < kSize; ++v) {
    for (int u = 0; u < kSize; ++u) {
      const int i = v * kSize + u;
      const bool near = InNear(u, v);
      s.grid.point_cam[i] = {double(u), double(v), near ? NearZ(u, v) : 100.0};
      if (!near && !far_valid) s.grid.valid[i] = 0;
      // Pixels next to the step are jump pixels, left unlabelled.
      const bool band = InNear(u, v) != InNear(u - 1, v) ||
                        InNear(u, v) != InNear(u + 1, v) ||
                        InNear(u, v) != InNear(u, v - 1) ||
                        InNear(u, v) != InNear(u, v + 1);
      if (s.grid.valid[i] && !band) seg.labels[i] = near ? 1 : 2;
    }
  }
  Region r1, r2;
  r1.label = 1;
  r1.plane = PlaneOf(0.3, 0.1, 60.0);
  r1.rms_residual = 0.01;
  r2.label = 2;
  r2.plane = PlaneOf(0.0, 0.0, 100.0);
  r2.rms_residual = 0.01;
  seg.regions = {r1, r2};
  return s;
}

// A line through p0 and p1, normal (a, b) to the right of p0 -> p1 on
// screen, as DetectJumpLines would report it.
JumpLine MakeLine(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1) {
  const Eigen::Vector2d along = (p1 - p0).normalized();
  const Eigen::Vector2d normal(-along.y(), along.x());
  JumpLine line;
  line.line_uv = {normal.x(), normal.y(), -normal.dot(p0)};
  line.start_uv = p0;
  line.end_uv = p1;
  return line;
}

TEST(LabelJumpLines, StepEdgeBelongsToTheNearFace) {
  const Scene s = MakeScene();
  std::vector<JumpLine> lines = {
      MakeLine({19.5, 16}, {19.5, 55}),  // left side of the near face
      MakeLine({49.5, 55}, {49.5, 16}),  // right side, other orientation
      MakeLine({20, 15.5}, {49, 15.5}),  // top
  };
  const std::vector<JumpLine> kept =
      LabelJumpLines(s.grid, s.segmentation, lines);
  ASSERT_EQ(kept.size(), 3u);
  for (const JumpLine& line : kept) {
    EXPECT_EQ(line.face_label, 1);
    EXPECT_GE(line.face_support, 0.9);
  }
}

TEST(LabelJumpLines, NearFaceAgainstUnmeasuredBackground) {
  const Scene s = MakeScene(/*far_valid=*/false);
  const std::vector<JumpLine> kept = LabelJumpLines(
      s.grid, s.segmentation, {MakeLine({20, 55.5}, {49, 55.5})});
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].face_label, 1);
}

TEST(LabelJumpLines, LinesWithOnePlaneOnBothSidesAreDropped) {
  const Scene s = MakeScene();
  const std::vector<JumpLine> kept =
      LabelJumpLines(s.grid, s.segmentation,
                     {MakeLine({10.5, 5}, {10.5, 70}),   // in the far plane
                      MakeLine({35.5, 20}, {35.5, 50}),  // across the near face
                      MakeLine({19.5, 16}, {19.5, 55})});  // a real jump, kept
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].face_label, 1);
  EXPECT_EQ(kept[0].start_uv, Eigen::Vector2d(19.5, 16));
}

TEST(LabelJumpLines, PieceOfALongerLineIsFittedToItsOwnPixels) {
  // A line a little tilted against the near face's top edge (as one Hough
  // line along two faces' nearly collinear edges is), reaching past it over
  // the far plane, with the edge's pixels: the face's piece is the line of
  // its own pixels, v = 15, from where its samples start to where they end.
  const Scene s = MakeScene();
  JumpLine line = MakeLine({5, 14.5}, {75, 16.5});
  for (int u = kU0; u < kU1; ++u) line.pixels.push_back(15 * kSize + u);
  std::vector<JumpLine> kept = LabelJumpLines(s.grid, s.segmentation, {line});
  ASSERT_EQ(kept.size(), 1u);
  const JumpLine& piece = kept[0];
  EXPECT_EQ(piece.face_label, 1);
  EXPECT_NEAR(piece.line_uv.x(), 0.0, 1e-9);
  EXPECT_NEAR(piece.line_uv.z() / piece.line_uv.y(), -15.0, 1e-9);
  // Same orientation as the line it came from.
  EXPECT_GT(piece.line_uv.y() * line.line_uv.y(), 0.0);
  EXPECT_NEAR(piece.start_uv.y(), 15.0, 1e-9);
  EXPECT_NEAR(piece.end_uv.y(), 15.0, 1e-9);
  EXPECT_GT(piece.start_uv.x(), kU0 - 4.0);
  EXPECT_LT(piece.end_uv.x(), kU1 + 4.0);
  // With a threshold above the gain, the piece keeps the whole line.
  JumpLabelOptions keep;
  keep.piece_refit_px = 1.0;
  kept = LabelJumpLines(s.grid, s.segmentation, {line}, keep);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].line_uv, line.line_uv);
}

TEST(LabelJumpLines, LineOverDifferentSurfacesIsNoise) {
  // Thesis figure 3.11: a declared edge made of pixels of several surfaces
  // (here diagonal through the near face and the far plane) fits no face.
  const Scene s = MakeScene();
  const std::vector<JumpLine> kept =
      LabelJumpLines(s.grid, s.segmentation, {MakeLine({5, 5}, {75, 75})});
  EXPECT_TRUE(kept.empty());
}

TEST(LabelJumpLines, NearPointOffThePlaneIsNoise) {
  Scene s = MakeScene();
  s.segmentation.regions[0].plane = PlaneOf(0.3, 0.1, 58.0);  // 2 off
  const std::vector<JumpLine> kept = LabelJumpLines(
      s.grid, s.segmentation, {MakeLine({19.5, 16}, {19.5, 55})});
  EXPECT_TRUE(kept.empty());
  // A larger tolerance (noisier region) accepts it.
  s.segmentation.regions[0].rms_residual = 1.0;
  EXPECT_EQ(
      LabelJumpLines(s.grid, s.segmentation, {MakeLine({19.5, 16}, {19.5, 55})})
          .size(),
      1u);
}

TEST(LabelJumpLines, DetectedOutlineIsLabelledWithTheNearFace) {
  // The jump band of the scene, with the gradient towards the far side.
  const Scene s = MakeScene();
  JumpEdgeMap map;
  map.width = map.height = kSize;
  map.is_jump.assign(kSize * kSize, 0);
  map.direction.assign(kSize * kSize, 0.0f);
  for (int v = 1; v + 1 < kSize; ++v) {
    for (int u = 1; u + 1 < kSize; ++u) {
      auto z = [&](int uu, int vv) {
        return s.grid.point_cam[vv * kSize + uu].z();
      };
      const double gu = z(u + 1, v) - z(u - 1, v);
      const double gv = z(u, v + 1) - z(u, v - 1);
      if (std::hypot(gu, gv) > 5.0) {
        map.is_jump[v * kSize + u] = 1;
        map.direction[v * kSize + u] = static_cast<float>(std::atan2(gv, gu));
      }
    }
  }
  const std::vector<JumpLine> lines = DetectJumpLines(map);
  ASSERT_EQ(lines.size(), 4u);
  const std::vector<JumpLine> kept =
      LabelJumpLines(s.grid, s.segmentation, lines);
  ASSERT_EQ(kept.size(), 4u);
  for (const JumpLine& line : kept) {
    EXPECT_EQ(line.face_label, 1);
    // The near side is where a*u + b*v + c < 0: the face's centre.
    EXPECT_LT(line.line_uv.dot(Eigen::Vector3d(35, 36, 1)), 0.0);
  }
}

TEST(LabelJumpLines, SizeMismatchAndBadOptionsThrow) {
  Scene s = MakeScene();
  s.segmentation.width = 10;
  EXPECT_THROW(LabelJumpLines(s.grid, s.segmentation, {}),
               std::invalid_argument);
  const Scene ok = MakeScene();
  EXPECT_TRUE(LabelJumpLines(ok.grid, ok.segmentation, {}).empty());
  JumpLabelOptions o;
  EXPECT_NO_THROW(o.Check());
  o.step_px = 0.0;
  try {
    o.Check();
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step_px"), std::string::npos);
  }
  o = {};
  o.max_probe_px = 1.0;  // < probe_px
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o = {};
  o.min_support = 1.5;
  EXPECT_THROW(o.Check(), std::invalid_argument);
  o = {};
  o.fit_rms_factor = -1.0;
  EXPECT_THROW(LabelJumpLines(ok.grid, ok.segmentation, {}, o),
               std::invalid_argument);
}

}  // namespace
}  // namespace rangebrep
