// The synthetic renderer against analytic answers: depths, pixel counts,
// visible corners, occlusion and holes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

#include "grid_fixture.h"
#include "rangebrep/render.h"
#include "rangebrep/synth.h"

namespace rangebrep {
namespace {

Camera Orthographic(int w, int h, double pixel_size, double depth_scale) {
  return ::rangebrep::testing::OrthoCamera(w, h, pixel_size, depth_scale);
}

Camera Pinhole(int w, int h, double f) {
  Camera c = ::rangebrep::testing::PinholeCamera(w, h, f);
  c.depth_scale = 0.1;
  return c;
}

Eigen::Matrix3d Rot(double deg, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(deg * M_PI / 180.0, axis).toRotationMatrix();
}

SynthOptions Clean() {
  SynthOptions o;
  o.add_noise = false;
  return o;
}

int Count(const std::vector<uint16_t>& labels, int label) {
  return static_cast<int>(std::count(labels.begin(), labels.end(), label));
}

// A face's image outline: area and perimeter in pixels.
void ImageAreaPerimeter(const Camera& camera, const Polyhedron& p,
                        const PolyFace& f, double* area, double* perimeter) {
  std::vector<Eigen::Vector2d> uv;
  for (int i : f.outer) uv.push_back(camera.Project(p.vertices[i]));
  double twice = 0, per = 0;
  for (size_t i = 0; i < uv.size(); ++i) {
    const auto& a = uv[i];
    const auto& b = uv[(i + 1) % uv.size()];
    twice += a.x() * b.y() - a.y() * b.x();
    per += (b - a).norm();
  }
  *area = std::abs(twice) / 2;
  *perimeter = per;
}

bool FrontFacing(const Camera& camera, const Polyhedron& p, int face) {
  const Eigen::Vector4d plane = FacePlane(p, face);
  return camera.IsPinhole() ? plane.w() > 0 : plane.z() < 0;
}

// A tilted box seen whole: every front face's pixel count is its projected
// area within a pixel row of its outline, and its corners are exactly the
// vertices on a front face, at their projections.
void CheckTiltedBox(const Camera& camera, const Eigen::Vector3d& centre) {
  Scene scene;
  scene.camera = camera;
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({80, 60, 50}),
      Rot(35, Eigen::Vector3d::UnitX()) * Rot(-125, Eigen::Vector3d::UnitZ()),
      centre));
  scene.objects[0].name = "box";
  const SynthResult r = RenderScene(scene, Clean());
  const Polyhedron& box = r.objects[0];
  int front = 0;
  for (size_t f = 0; f < box.faces.size(); ++f) {
    const int pixels = Count(r.labels, static_cast<int>(f) + 1);
    if (!FrontFacing(camera, box, static_cast<int>(f))) {
      EXPECT_EQ(pixels, 0) << "back face " << f;
      continue;
    }
    ++front;
    double area, perimeter;
    ImageAreaPerimeter(camera, box, box.faces[f], &area, &perimeter);
    EXPECT_LE(std::abs(pixels - area), perimeter) << "face " << f;
    EXPECT_GT(pixels, 100);
  }
  EXPECT_EQ(front, 3);
  ASSERT_EQ(r.face_labels.size(), 3u);
  for (const FaceLabel& l : r.face_labels) {
    EXPECT_EQ(l.pixels, Count(r.labels, l.label));
    EXPECT_NEAR(l.plane.head<3>().norm(), 1.0, 1e-12);
    for (int v : box.faces[l.face].outer) {
      EXPECT_NEAR(l.plane.head<3>().dot(box.vertices[v]) + l.plane.w(), 0,
                  1e-9);
    }
  }
  std::set<int> expected;
  for (size_t f = 0; f < box.faces.size(); ++f) {
    if (!FrontFacing(camera, box, static_cast<int>(f))) continue;
    for (int v : box.faces[f].outer) expected.insert(v);
  }
  std::set<int> found;
  for (const VisibleCorner& c : r.visible_corners) {
    found.insert(c.vertex);
    const Eigen::Vector2d uv = camera.Project(box.vertices[c.vertex]);
    EXPECT_NEAR((c.uv - uv).norm(), 0.0, 1e-9);
    EXPECT_EQ(c.xyz, box.vertices[c.vertex]);
    EXPECT_FALSE(c.labels.empty());
  }
  EXPECT_EQ(found, expected);
  EXPECT_EQ(found.size(), 7u);  // all but the one at the back
}

TEST(SynthRender, PlaneFacingOrthographicCameraHasExactDepth) {
  Scene scene;
  scene.camera = Orthographic(64, 48, 1.0, 0.05);
  // Its front face (face 0, normal -z) at Z = 500 fills the image.
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({1000, 1000, 10}), Eigen::Matrix3d::Identity(), {0, 0, 505}));
  scene.objects[0].name = "slab";
  const SynthResult r = RenderScene(scene, Clean());
  ASSERT_EQ(r.depth_raw.size(), 64u * 48u);
  for (size_t i = 0; i < r.depth_raw.size(); ++i) {
    ASSERT_EQ(r.depth_raw[i], 10000) << i;  // 500 / 0.05
    ASSERT_EQ(r.labels[i], 1) << i;
    ASSERT_EQ(r.true_depth[i], 500.0);
  }
  ASSERT_EQ(r.face_labels.size(), 1u);
  EXPECT_EQ(r.face_labels[0].pixels, 64 * 48);
  EXPECT_NEAR(r.face_labels[0].plane.z(), -1.0, 1e-15);
  EXPECT_NEAR(r.face_labels[0].plane.w(), 500.0, 1e-12);
  EXPECT_TRUE(r.visible_corners.empty());  // all outside the image
}

TEST(SynthRender, OrthographicBoxCountsAndCorners) {
  CheckTiltedBox(Orthographic(200, 200, 0.6, 0.05), {0, 0, 600});
}

TEST(SynthRender, PinholeBoxCountsAndCorners) {
  CheckTiltedBox(Pinhole(320, 240, 300), {10, -5, 500});
}

TEST(SynthRender, LabelsNumberFacesAcrossObjects) {
  Scene scene;
  scene.camera = Orthographic(100, 100, 1.0, 0.1);
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({20, 20, 20}), Eigen::Matrix3d::Identity(), {-25, 0, 100}));
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({20, 20, 20}), Eigen::Matrix3d::Identity(), {25, 0, 100}));
  const SynthResult r = RenderScene(scene, Clean());
  ASSERT_EQ(r.face_labels.size(), 2u);
  EXPECT_EQ(r.face_labels[0].label, 1);
  EXPECT_EQ(r.face_labels[1].label, 7);  // object 1 face 0
  EXPECT_EQ(r.face_labels[1].object, 1);
  EXPECT_EQ(r.face_labels[1].face, 0);
  EXPECT_EQ(r.face_count, 12);
  EXPECT_EQ(r.visible_corners.size(), 8u);
}

TEST(SynthRender, CornerBehindAnotherObjectIsHidden) {
  Scene scene;
  scene.camera = Orthographic(200, 200, 1.0, 0.1);
  // Far box: front face at Z = 550 with corners (+-50, +-50); the near box
  // covers x, y in [20, 80], hiding the corner (50, 50).
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({100, 100, 100}), Eigen::Matrix3d::Identity(), {0, 0, 600}));
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({60, 60, 60}), Eigen::Matrix3d::Identity(), {50, 50, 400}));
  const SynthResult r = RenderScene(scene, Clean());
  std::set<std::pair<int, int>> corners;
  for (const auto& c : r.visible_corners) corners.insert({c.object, c.vertex});
  // MakeBox's first four vertices are the z = -size/2 face: (-,-), (+,-),
  // (+,+), (-,+).
  EXPECT_TRUE(corners.count({0, 0}));
  EXPECT_TRUE(corners.count({0, 1}));
  EXPECT_FALSE(corners.count({0, 2}));  // (50, 50, 550): behind the near box
  EXPECT_TRUE(corners.count({0, 3}));
  for (int v = 0; v < 4; ++v) EXPECT_TRUE(corners.count({1, v}));
  EXPECT_FALSE(corners.count({0, 6}));  // the back face: hidden by its own
  EXPECT_EQ(corners.size(), 7u);
  // The hidden corner's pixel sees the near box's front face (label 7).
  const Eigen::Vector2d uv = scene.camera.Project({50, 50, 550});
  EXPECT_EQ(r.labels[std::lround(uv.y()) * 200 + std::lround(uv.x())], 7);
}

TEST(SynthRender, PixelsInsideAHoleSeeWhatIsBehind) {
  Scene scene;
  scene.camera = Orthographic(120, 120, 1.0, 0.05);
  Polyhedron frame =
      MakeExtrusion({{-50, -50}, {50, -50}, {50, 50}, {-50, 50}},
                    {{{-20, -20}, {20, -20}, {20, 20}, {-20, 20}}}, 10);
  // Flip it so its top cap (face 1, with the hole) faces the camera.
  scene.objects.push_back(TransformPolyhedron(
      frame, Rot(180, Eigen::Vector3d::UnitX()), {0, 0, 310}));
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({200, 200, 20}), Eigen::Matrix3d::Identity(), {0, 0, 400}));
  const int frame_faces = static_cast<int>(frame.faces.size());
  ASSERT_EQ(frame_faces, 10);
  ASSERT_EQ(frame.faces[1].holes.size(), 1u);
  const SynthResult r = RenderScene(scene, Clean());
  auto at = [&](double x, double y) {
    const Eigen::Vector2d uv = scene.camera.Project({x, y, 0});
    return std::lround(uv.y()) * 120 + std::lround(uv.x());
  };
  EXPECT_EQ(r.labels[at(0, 0)], frame_faces + 1);  // the floor's face 0
  EXPECT_EQ(r.depth_raw[at(0, 0)], 7800);          // 390 / 0.05
  EXPECT_EQ(r.labels[at(35, 0)], 2);               // the frame's face 1
  EXPECT_EQ(r.depth_raw[at(35, 0)], 6000);
  // The hole's 40 x 40 pixels, within a pixel row of its outline.
  EXPECT_LE(std::abs(Count(r.labels, frame_faces + 1) -
                     (120 * 120 - 100 * 100 + 40 * 40)),
            4 * 40 + 4 * 100);
  // The hole's corners are seen, with the frame's face only.
  int hole_corners = 0;
  for (const auto& c : r.visible_corners) {
    if (c.object == 0 && std::abs(c.xyz.x()) < 25) {
      ++hole_corners;
      EXPECT_EQ(c.labels, std::vector<int>{2});
    }
  }
  EXPECT_EQ(hole_corners, 4);
}

TEST(SynthRender, DepthBeyondTheSensorRangeIsNoMeasurement) {
  Scene scene;
  scene.camera = Orthographic(32, 32, 1.0, 0.01);  // range up to 655.35
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({10, 10, 10}), Eigen::Matrix3d::Identity(), {0, 0, 300}));
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({1000, 1000, 10}), Eigen::Matrix3d::Identity(), {0, 0, 705}));
  const SynthResult r = RenderScene(scene, Clean());
  const int centre = 16 * 32 + 16, corner = 0;
  EXPECT_EQ(r.depth_raw[centre], 29500);
  EXPECT_EQ(r.labels[centre], 1);
  EXPECT_EQ(r.depth_raw[corner], 0);
  EXPECT_EQ(r.labels[corner], 0);
  ASSERT_EQ(r.face_labels.size(), 1u);
}

TEST(SynthRender, CameraPoseMovesTheWorld) {
  // The same box seen from a look-at pose equals the box placed in the
  // camera frame directly.
  Scene world;
  world.camera = Pinhole(160, 120, 150);
  const Eigen::Vector3d eye(0, -400, 300), target(0, 0, 0), up(0, 0, 1);
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();
  world.camera_rotation << x, z.cross(x), z;
  world.camera_position = eye;
  world.objects.push_back(MakeBox({60, 60, 60}));
  Scene direct = world;
  direct.camera_rotation.setIdentity();
  direct.camera_position.setZero();
  direct.objects[0] =
      TransformPolyhedron(world.objects[0], world.camera_rotation.transpose(),
                          -world.camera_rotation.transpose() * eye);
  const SynthResult a = RenderScene(world, Clean());
  const SynthResult b = RenderScene(direct, Clean());
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.depth_raw, b.depth_raw);
  EXPECT_GT(a.face_labels.size(), 1u);
  EXPECT_NEAR(a.objects[0].vertices[0].z(), b.objects[0].vertices[0].z(), 1e-9);
}

TEST(SynthRender, MaskOfObjectsDilated) {
  Scene scene;
  scene.camera = Orthographic(50, 50, 1.0, 0.1);
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({10, 10, 10}), Eigen::Matrix3d::Identity(), {0, 0, 100}));
  scene.mask.kind = SceneMask::Kind::kObjects;
  scene.mask.dilate = 2;
  const SynthResult r = RenderScene(scene, Clean());
  ASSERT_EQ(r.mask_image.size(), 2500u);
  const int inside = Count(r.labels, 1);
  EXPECT_EQ(inside, 100);
  EXPECT_EQ(std::count(r.mask_image.begin(), r.mask_image.end(), 255), 14 * 14);
  scene.mask.kind = SceneMask::Kind::kRect;
  scene.mask.u0 = 5;
  scene.mask.v0 = 6;
  scene.mask.u1 = 14;
  scene.mask.v1 = 10;
  const SynthResult rect = RenderScene(scene, Clean());
  EXPECT_EQ(std::count(rect.mask_image.begin(), rect.mask_image.end(), 255),
            10 * 5);
  EXPECT_EQ(rect.mask_image[6 * 50 + 5], 255);
  EXPECT_EQ(rect.mask_image[5 * 50 + 5], 0);
}

}  // namespace
}  // namespace rangebrep
