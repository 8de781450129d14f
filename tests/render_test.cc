// The rasterizer against analytic answers.
#include "rangebrep/render.h"

#include <gtest/gtest.h>

#include <cmath>

#include "grid_fixture.h"

namespace rangebrep {
namespace {

Camera Ortho(int w, int h) { return ::rangebrep::testing::OrthoCamera(w, h); }

// An axis-aligned rectangle at depth z facing the camera (normal -z),
// CCW seen from the camera (y down: clockwise in x-y as drawn).
RenderFace Rect(double x0, double y0, double x1, double y1, double z) {
  return {{{{x0, y0, z}, {x0, y1, z}, {x1, y1, z}, {x1, y0, z}}}};
}

int Count(const RenderResult& r, int face) {
  return static_cast<int>(std::count(r.face.begin(), r.face.end(), face));
}

TEST(Render, FacingPlaneHasItsDepthEverywhere) {
  const Camera c = Ortho(20, 10);
  const RenderResult r = RenderFaces({Rect(-100, -100, 100, 100, 42.0)}, c);
  for (size_t i = 0; i < r.face.size(); ++i) {
    ASSERT_EQ(r.face[i], 0);
    ASSERT_EQ(r.depth[i], 42.0);
  }
}

TEST(Render, BackFaceIsCulledUnlessAsked) {
  const Camera c = Ortho(8, 8);
  RenderFace back = Rect(-100, -100, 100, 100, 5.0);
  std::reverse(back.loops[0].begin(), back.loops[0].end());
  EXPECT_EQ(Count(RenderFaces({back}, c), 0), 0);
  RenderOptions both;
  both.front_faces_only = false;
  EXPECT_EQ(Count(RenderFaces({back}, c, both), 0), 64);
}

TEST(Render, RectangleCoversThePixelCentresInsideIt) {
  // Image x = u - 9.5: the rectangle x in [-4, 3] holds centres u = 6..12
  // (x = -3.5..2.5), y = v - 4.5 in [-2, 2] holds v = 3..6.
  const Camera c = Ortho(20, 10);
  const RenderResult r = RenderFaces({Rect(-4, -2, 3, 2, 10)}, c);
  EXPECT_EQ(Count(r, 0), 7 * 4);
  EXPECT_EQ(r.face[3 * 20 + 6], 0);
  EXPECT_EQ(r.face[3 * 20 + 5], -1);
  EXPECT_EQ(r.face[2 * 20 + 6], -1);
}

TEST(Render, NearestFaceWinsAndHolesShowWhatIsBehind) {
  const Camera c = Ortho(20, 20);
  RenderFace frame = Rect(-8, -8, 8, 8, 10);
  // A hole, the other way round.
  frame.loops.push_back({{-3, -3, 10}, {3, -3, 10}, {3, 3, 10}, {-3, 3, 10}});
  const RenderFace far = Rect(-50, -50, 50, 50, 20);
  const RenderResult r = RenderFaces({far, frame}, c);
  // Centre pixel (u = 10, x = 0.5) is in the hole: sees the far plane.
  EXPECT_EQ(r.face[10 * 20 + 10], 0);
  EXPECT_EQ(r.depth[10 * 20 + 10], 20.0);
  // u = 5 (x = -4.5) is on the frame.
  EXPECT_EQ(r.face[10 * 20 + 5], 1);
  EXPECT_EQ(r.depth[10 * 20 + 5], 10.0);
  // Frame: 16x16 centres minus the 6x6 hole.
  EXPECT_EQ(Count(r, 1), 16 * 16 - 6 * 6);
}

TEST(Render, SharedEdgeGivesEachPixelToOneFace) {
  // Two triangles of one square, split along a diagonal through centres.
  const Camera c = Ortho(11, 11);
  const double z = 3.0;
  RenderFace a{{{{-5, -5, z}, {-5, 5, z}, {5, 5, z}}}};
  RenderFace b{{{{-5, -5, z}, {5, 5, z}, {5, -5, z}}}};
  RenderOptions both;
  both.front_faces_only = false;
  const RenderResult r = RenderFaces({a, b}, c, both);
  const RenderResult whole = RenderFaces({Rect(-5, -5, 5, 5, z)}, c, both);
  EXPECT_EQ(Count(r, 0) + Count(r, 1), Count(whole, 0));
}

// Pairs of triangles sharing an edge through pixel centres at awkward
// angles, each rendered alone: every centre of their union is covered by
// exactly one of them (no gap, no double cover), for both camera models.
TEST(Render, SharedEdgesThroughPixelCentresCoverEachCentreOnce) {
  Camera ortho = Ortho(64, 64);
  ortho.pixel_size = 0.37;
  Camera pinhole;
  pinhole.model = CameraModel::kPinhole;
  pinhole.width = pinhole.height = 64;
  pinhole.cx = pinhole.cy = 31.5;
  pinhole.fx = pinhole.fy = 57.3;
  RenderOptions both;
  both.front_faces_only = false;
  uint64_t state = 12345;
  auto uniform = [&state] {  // a fixed LCG: the same cases every run
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / static_cast<double>(1ULL << 53);
  };
  int doubles = 0, gaps = 0, covered = 0;
  for (const Camera& camera : {ortho, pinhole}) {
    for (int trial = 0; trial < 300; ++trial) {
      const double depth = 50.0 + 10.0 * uniform();
      // The shared edge runs through two pixel centres.
      const Eigen::Vector2d p0(5 + static_cast<int>(50 * uniform()),
                               5 + static_cast<int>(50 * uniform()));
      const Eigen::Vector2d p1(5 + static_cast<int>(50 * uniform()),
                               5 + static_cast<int>(50 * uniform()));
      if (p0 == p1) continue;
      const Eigen::Vector2d side(-(p1 - p0).y(), (p1 - p0).x());
      const Eigen::Vector2d q0 = 0.5 * (p0 + p1) + 0.6 * side;
      const Eigen::Vector2d q1 = 0.5 * (p0 + p1) - 0.4 * side;
      auto point = [&](const Eigen::Vector2d& uv) {
        return camera.Backproject(uv, depth + 0.05 * uv.x());
      };
      const RenderFace a{{{point(p0), point(p1), point(q0)}}};
      const RenderFace b{{{point(p1), point(p0), point(q1)}}};
      const RenderResult ra = RenderFaces({a}, camera, both);
      const RenderResult rb = RenderFaces({b}, camera, both);
      // The union, as one quadrilateral.
      const RenderFace quad{{{point(p0), point(q1), point(p1), point(q0)}}};
      const RenderResult rq = RenderFaces({quad}, camera, both);
      for (size_t i = 0; i < ra.face.size(); ++i) {
        const int count = (ra.face[i] >= 0) + (rb.face[i] >= 0);
        doubles += count == 2;
        covered += count > 0;
        gaps += count == 0 && rq.face[i] >= 0;
      }
    }
  }
  EXPECT_GT(covered, 10000);
  EXPECT_EQ(doubles, 0);
  EXPECT_EQ(gaps, 0);
}

TEST(Render, PinholeTiltedPlaneDepthIsExactAlongEachRay) {
  Camera c;
  c.model = CameraModel::kPinhole;
  c.width = 64;
  c.height = 48;
  c.cx = 31.5;
  c.cy = 23.5;
  c.fx = c.fy = 50.0;
  // The plane Z = 100 + 0.5 X, facing the camera.
  auto z = [](double x) { return 100.0 + 0.5 * x; };
  RenderFace plane{{{{-500, -500, z(-500)},
                     {-500, 500, z(-500)},
                     {500, 500, z(500)},
                     {500, -500, z(500)}}}};
  const RenderResult r = RenderFaces({plane}, c);
  for (int v = 0; v < c.height; v += 7) {
    for (int u = 0; u < c.width; u += 5) {
      const int i = v * c.width + u;
      ASSERT_EQ(r.face[i], 0);
      const Eigen::Vector3d p =
          c.Backproject({double(u), double(v)}, r.depth[i]);
      EXPECT_NEAR(p.z(), z(p.x()), 1e-9);
    }
  }
}

TEST(Render, PartlyBehindThePinholeIsClipped) {
  Camera c;
  c.model = CameraModel::kPinhole;
  c.width = c.height = 9;
  c.cx = c.cy = 4.0;
  c.fx = c.fy = 4.0;
  // A floor Y = 10 under the camera reaching from behind it to Z = 100.
  RenderFace floor{
      {{{-50, 10, -20}, {50, 10, -20}, {50, 10, 100}, {-50, 10, 100}}}};
  RenderOptions both;
  both.front_faces_only = false;
  const RenderResult r = RenderFaces({floor}, c, both);
  // Rows below the centre see it (Y > 0), up to depth 100: v - 4 >= 0.4.
  EXPECT_EQ(r.face[0], -1);
  EXPECT_EQ(r.face[8 * 9 + 4], 0);
  EXPECT_NEAR(r.depth[8 * 9 + 4], 10.0, 1e-12);  // Y = (v - cy) Z / fy
  EXPECT_EQ(r.face[4 * 9 + 4], -1);
}

TEST(Render, NewellNormalIsTwiceTheArea) {
  const std::vector<Eigen::Vector3d> square{
      {0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 0}};
  EXPECT_EQ(NewellNormal(square), Eigen::Vector3d(0, 0, 12));
}

}  // namespace
}  // namespace rangebrep
