// Solids fused from noisy synthetic views (issue 5, "Noisy"): objects on a
// floor, 5 to 8 views around them rendered by the synthetic renderer, each
// view reconstructed, the solids fused and scored against the true object
// by exact volumes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rangebrep/fuse.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/reconstruction.h"
#include "rangebrep/solid.h"
#include "rangebrep/synth.h"

namespace rangebrep {
namespace {

// The scene's objects on a floor slab (top at z = 0; wide enough that no
// view sees its edge), seen by `views`
// cameras evenly around `target` at `elevation_deg`, `distance` away, each
// reconstructed from its rendered depth image.
std::vector<ReconstructedView> ViewsAround(Scene scene, int views,
                                           double elevation_deg,
                                           double distance,
                                           const Eigen::Vector3d& target) {
  Polyhedron floor = MakeBox({4000, 4000, 6});
  floor.name = "floor";
  scene.objects.push_back(
      TransformPolyhedron(floor, Eigen::Matrix3d::Identity(), {0, 0, -3}));
  std::vector<ReconstructedView> out;
  const double el = elevation_deg * M_PI / 180.0;
  for (int k = 0; k < views; ++k) {
    const double az = 2 * M_PI * (k + 0.3) / views;
    const Eigen::Vector3d eye =
        target + distance * Eigen::Vector3d(std::cos(el) * std::sin(az),
                                            -std::cos(el) * std::cos(az),
                                            std::sin(el));
    // Camera to world, as a scene file's look_at: z along the view, x to
    // the right, y down.
    const Eigen::Vector3d z = (target - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    scene.camera_rotation << x, z.cross(x), z;
    scene.camera_position = eye;
    scene.seed = 100 + k;
    const SynthResult rendered = RenderScene(scene);
    RangeImage image;
    image.width = rendered.width;
    image.height = rendered.height;
    for (uint16_t raw : rendered.depth_raw) {
      image.raw.push_back(raw);
      image.valid.push_back(raw != 0);
    }
    ReconstructedView view;
    view.measured = MakePointGrid(image, rendered.camera);
    view.brep = Reconstruct(view.measured).exact.brep;
    view.camera = rendered.camera;
    view.deepest_z = view.measured.DeepestZ();
    view.pose.rotation = scene.camera_rotation;
    view.pose.translation = eye;
    view.pose.depth_path = "view " + std::to_string(k);
    out.push_back(std::move(view));
  }
  return out;
}

Camera Orthographic() {
  Camera camera;
  camera.width = camera.height = 256;
  camera.cx = camera.cy = 127.5;
  camera.pixel_size = 0.6;
  camera.depth_scale = 0.05;
  return camera;
}

Camera Kinect() {
  Camera camera;
  camera.width = 640;
  camera.height = 480;
  camera.cx = 319.5;
  camera.cy = 239.5;
  camera.fx = camera.fy = 525.0;
  camera.depth_scale = 1.0;
  return camera;
}

// Fused, closed, outward, scored: the targets are IoU at least
// 0.95 and at least 0.98 of the object inside. The fused B-rep has the
// object's faces, one per plane (each view's planes of a face merged), and
// each one seen by some view.
SolidScore FuseAndScore(const std::vector<ReconstructedView>& views,
                        const Polyhedron& object, size_t faces) {
  const FusedSolid fused = FuseReconstructed(views);
  EXPECT_EQ(fused.faces.size(), faces);
  EXPECT_EQ(fused.unmerged_parts, 0);
  for (const FusedFace& face : fused.faces) {
    EXPECT_NE(face.seen_by.empty(), face.support_of.empty());
  }
  EXPECT_EQ(fused.views.size(), views.size());
  for (const FusedView& view : fused.views) {
    EXPECT_FALSE(view.disagrees) << view.depth_path;
  }
  for (const FusedView& view : fused.views) {
    EXPECT_TRUE(view.support) << view.depth_path;  // the floor
  }
  EXPECT_GT(fused.volume, 0.0);
  const SolidScore score = ScoreSolid(fused.Mesh(), PolyhedraToMesh({object}));
  EXPECT_TRUE(score.closed);
  EXPECT_NEAR(score.volume, fused.volume, 1e-6 * fused.volume);
  std::printf("fused %zu views: %zu faces, IoU %.4f, contained %.4f\n",
              views.size(), fused.faces.size(), score.iou, score.contained);
  return score;
}

// The object on the floor in orthographic views with Gaussian noise.
Scene OrthographicScene(const Polyhedron& object) {
  Scene scene;
  scene.camera = Orthographic();
  scene.noise.sigma = 0.15;
  scene.objects = {object};
  return scene;
}

Polyhedron LPrism() {
  return MakePrism(
      {{-45, -40}, {45, -40}, {45, -10}, {-15, -10}, {-15, 40}, {-45, 40}},
      45.0);
}

void ExpectTargets(const SolidScore& score) {
  EXPECT_GE(score.iou, 0.95);
  EXPECT_GE(score.contained, 0.98);
}

TEST(FusedSynth, LPrismFromSixOrthographicViews) {
  ExpectTargets(FuseAndScore(
      ViewsAround(OrthographicScene(LPrism()), 6, 45.0, 500.0, {0, 0, 20}),
      LPrism(), 8));
}

TEST(FusedSynth, RotatedBoxFromFivePinholeViews) {
  Scene scene;
  scene.camera = Kinect();
  scene.noise.sigma_z2 = 1.43e-6;
  Eigen::Matrix3d turn;
  turn = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  const Polyhedron box =
      TransformPolyhedron(MakeBox({80, 60, 50}), turn, {0, 0, 25});
  scene.objects = {box};
  ExpectTargets(
      FuseAndScore(ViewsAround(scene, 5, 40.0, 450.0, {0, 0, 25}), box, 6));
}

// A pyramid's faces are seen obliquely from every side: where a view's
// segmentation loses a face seen nearly edge-on, its unexplained pixels
// keep the solid conservative.
TEST(FusedSynth, PyramidFromEightOrthographicViews) {
  const Polyhedron pyramid = MakeConvexHull(
      {{-50, -40, 0}, {50, -40, 0}, {50, 40, 0}, {-50, 40, 0}, {5, 0, 70}});
  ExpectTargets(FuseAndScore(
      ViewsAround(OrthographicScene(pyramid), 8, 50.0, 500.0, {0, 0, 25}),
      pyramid, 5));
}

// A view whose pose is turned by 0.3 degree about its camera's centre: its
// faces lie off the other views' planes by several times their noise. It
// is reported and left out, and the solid still holds the object; kept, it
// would cut 3.6% of the object away.
TEST(FusedSynth, AViewWhosePoseIsOffIsReportedAndLeftOut) {
  std::vector<ReconstructedView> views =
      ViewsAround(OrthographicScene(LPrism()), 6, 45.0, 500.0, {0, 0, 20});
  views[2].pose.rotation =
      Eigen::AngleAxisd(0.3 * M_PI / 180,
                        Eigen::Vector3d(1, 2, 0.5).normalized())
          .toRotationMatrix() *
      views[2].pose.rotation;
  const FusedSolid fused = FuseReconstructed(views);
  for (size_t v = 0; v < views.size(); ++v) {
    EXPECT_EQ(fused.views[v].disagrees, v == 2) << v;
    EXPECT_EQ(fused.views[v].used, v != 2) << v;
    EXPECT_GT(fused.views[v].shared_faces, 0) << v;
  }
  EXPECT_GT(fused.views[2].offset_sigmas, 3.0);
  const PolygonMesh truth = PolyhedraToMesh({LPrism()});
  ExpectTargets(ScoreSolid(fused.Mesh(), truth));
  FuseOptions keep;
  keep.keep_disagreeing = true;
  const FusedSolid kept = FuseReconstructed(views, keep);
  EXPECT_TRUE(kept.views[2].disagrees);
  EXPECT_TRUE(kept.views[2].used);
  EXPECT_LT(ScoreSolid(kept.Mesh(), truth).contained, 0.98);
}

}  // namespace
}  // namespace rangebrep
