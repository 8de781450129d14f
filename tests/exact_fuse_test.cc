// Several views fused into one solid (issue 5) from exact B-reps: a box on
// seen from eight pinhole cameras around it gives exactly the box.
#include <gtest/gtest.h>

#include <set>

#include "exact_fixture.h"
#include "grid_fixture.h"
#include "rangebrep/exact_stage.h"
#include "rangebrep/fuse.h"
#include "rangebrep/solid.h"
#include "rangebrep/step.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::MakeExactScene;
using ::rangebrep::testing::PinholeCamera;

Polyhedron Moved(Polyhedron p, const Eigen::Vector3d& t) {
  for (auto& v : p.vertices) v += t;
  return p;
}

// World frame: z up; an object with integer vertices between z = 0 and 40
// about (cx, cy). Eight pinhole cameras, 260 below it or 300 above, over
// points 60 off (cx, cy) along both axes, look straight down or up: a box
// shows each one three faces and each face is seen by four. Poses are exact
// (signed permutations), so every view's planes are the same exact planes
// in the world frame. (No floor: its outline, hidden by the object, is
// fitted to pixels and not exact.)
std::vector<ReconstructedView> FromEightCorners(const Polyhedron& object,
                                                const Eigen::Vector2d& centre) {
  const Camera camera = PinholeCamera(480, 400, 500.0);
  std::vector<ReconstructedView> views;
  for (int below = 0; below < 2; ++below) {
    Eigen::Matrix3d rotation;  // camera to world: looking down or up
    if (below) {
      rotation = Eigen::Matrix3d::Identity();
    } else {
      rotation << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    }
    for (const Eigen::Vector2d offset :
         {Eigen::Vector2d(60, 60), Eigen::Vector2d(-60, 60),
          Eigen::Vector2d(-60, -60), Eigen::Vector2d(60, -60)}) {
      const Eigen::Vector3d eye(centre.x() + offset.x(),
                                centre.y() + offset.y(), below ? -260 : 300);
      // X_cam = R^T (X_world - eye), exact for integer coordinates.
      const Polyhedron object_cam = TransformPolyhedron(
          object, rotation.transpose(), -rotation.transpose() * eye);
      const auto scene = MakeExactScene({object_cam}, camera);
      ReconstructedView view;
      view.brep = BuildBRep(scene.input).brep;
      view.camera = camera;
      view.deepest_z = 300.0;
      view.pose.rotation = rotation;
      view.pose.translation = eye;
      views.push_back(view);
    }
  }
  return views;
}

TEST(Fuse, BoxFromEightViewsIsExactlyTheBox) {
  const Polyhedron box = Moved(MakeBox({50, 50, 40}), {25, 25, 20});
  const std::vector<ReconstructedView> views = FromEightCorners(box, {25, 25});
  for (const ReconstructedView& view : views) {
    ASSERT_EQ(view.brep.faces.size(), 3u);
  }
  FuseOptions options;
  options.solid.jump_margin_px = 0.0;
  const FusedSolid fused = FuseReconstructed(views, options);
  EXPECT_EQ(fused.volume, 50.0 * 50.0 * 40.0);
  // One face per plane (the views' faces on one plane merged), the box's
  // eight corners, exactly.
  EXPECT_EQ(fused.faces.size(), 6u);
  std::set<std::array<std::string, 3>> corners, expected;
  for (const auto& exact : fused.exact_vertices) corners.insert(exact);
  for (const Eigen::Vector3d& p : box.vertices) {
    expected.insert({std::to_string(static_cast<int>(p.x())),
                     std::to_string(static_cast<int>(p.y())),
                     std::to_string(static_cast<int>(p.z()))});
  }
  EXPECT_EQ(corners, expected);
  // Every face seen by the four views on its side, none a support plane.
  for (const FusedFace& face : fused.faces) {
    EXPECT_EQ(face.seen_by.size(), 4u);
    EXPECT_TRUE(face.support_of.empty());
  }
  for (const FusedEdge& edge : fused.edges) {
    EXPECT_EQ(edge.faces_left.size(), 1u);
    EXPECT_EQ(edge.faces_right.size(), 1u);
  }
  EXPECT_EQ(fused.edges.size(), 12u);
}

// Three of those views suffice: two from above on opposite corners and
// one from below. Each side face is seen by one of them, and the space
// beside a vertical edge lies outside some view's outline.
TEST(Fuse, BoxFromThreeViewsIsExactlyTheBox) {
  const Polyhedron box = Moved(MakeBox({50, 50, 40}), {25, 25, 20});
  const std::vector<ReconstructedView> all = FromEightCorners(box, {25, 25});
  const std::vector<ReconstructedView> views = {all[0], all[2], all[5]};
  const FusedSolid fused = FuseReconstructed(views);
  EXPECT_EQ(fused.volume, 50.0 * 50.0 * 40.0);
  std::set<std::array<std::string, 3>> corners(fused.exact_vertices.begin(),
                                               fused.exact_vertices.end());
  EXPECT_EQ(corners.size(), 8u);
  for (const Eigen::Vector3d& p : box.vertices) {
    EXPECT_EQ(corners.count({std::to_string(static_cast<int>(p.x())),
                             std::to_string(static_cast<int>(p.y())),
                             std::to_string(static_cast<int>(p.z()))}),
              1u);
  }
  EXPECT_EQ(fused.faces.size(), 6u);
  EXPECT_EQ(fused.edges.size(), 12u);
}

// The exact corners of a fused solid, and the integer vertices of a
// polyhedron written as the exact stage writes them.
std::set<std::array<std::string, 3>> ExactCorners(const FusedSolid& fused) {
  return {fused.exact_vertices.begin(), fused.exact_vertices.end()};
}
std::set<std::array<std::string, 3>> IntegerCorners(const Polyhedron& p) {
  std::set<std::array<std::string, 3>> out;
  for (const Eigen::Vector3d& v : p.vertices) {
    out.insert({std::to_string(static_cast<int>(v.x())),
                std::to_string(static_cast<int>(v.y())),
                std::to_string(static_cast<int>(v.z()))});
  }
  return out;
}

// An L prism (a reflex vertical edge: no single view carves its notch out)
// from the same eight views: exactly the L prism, its 12 corners, 8 faces
// and 18 edges.
TEST(Fuse, LPrismFromEightViewsIsExactlyTheLPrism) {
  const Polyhedron l_prism =
      MakePrism({{0, 0}, {60, 0}, {60, 20}, {20, 20}, {20, 50}, {0, 50}}, 40.0);
  const std::vector<ReconstructedView> views =
      FromEightCorners(l_prism, {30, 25});
  // Each view's solid holds the whole L: where a view's top face ends at
  // its corner, no sliver of it is cut off (a small arrangement cell all of
  // whose pixels are the face's is the face's).
  for (const ReconstructedView& view : views) {
    const Eigen::Matrix3d& r = view.pose.rotation;
    const Polyhedron l_cam = TransformPolyhedron(
        l_prism, r.transpose(), -r.transpose() * view.pose.translation);
    const ViewSolid solid =
        BuildViewSolid(view.brep, view.camera, view.deepest_z);
    EXPECT_EQ(ScoreSolid(solid.mesh, PolyhedraToMesh({l_cam})).contained, 1.0);
  }
  const FusedSolid fused = FuseReconstructed(views);
  EXPECT_EQ(fused.volume, (60.0 * 20.0 + 20.0 * 30.0) * 40.0);
  EXPECT_EQ(ExactCorners(fused), IntegerCorners(l_prism));
  EXPECT_EQ(fused.faces.size(), 8u);
  EXPECT_EQ(fused.edges.size(), 18u);
  for (const FusedFace& face : fused.faces) EXPECT_FALSE(face.seen_by.empty());
}

// A 20 x 20 x 20 box on a 60 x 60 x 20 one: the lower one's top is a face
// with a hole (the upper one's foot).
Polyhedron BoxOnABox() {
  Polyhedron p;
  for (double z : {0.0, 20.0}) {
    p.vertices.insert(p.vertices.end(),
                      {{0, 0, z}, {60, 0, z}, {60, 60, z}, {0, 60, z}});
  }
  for (double z : {20.0, 40.0}) {
    p.vertices.insert(p.vertices.end(),
                      {{20, 20, z}, {40, 20, z}, {40, 40, z}, {20, 40, z}});
  }
  p.faces = {{{0, 3, 2, 1}, {}},     {{0, 1, 5, 4}, {}},
             {{1, 2, 6, 5}, {}},     {{2, 3, 7, 6}, {}},
             {{3, 0, 4, 7}, {}},     {{4, 5, 6, 7}, {{8, 11, 10, 9}}},
             {{8, 9, 13, 12}, {}},   {{9, 10, 14, 13}, {}},
             {{10, 11, 15, 14}, {}}, {{11, 8, 12, 15}, {}},
             {{12, 13, 14, 15}, {}}};
  CheckPolyhedron(p);
  return p;
}

// Its fused B-rep has the face with its hole as one face of two loops.
TEST(Fuse, BoxOnABoxGivesOneFaceWithAHole) {
  const Polyhedron object = BoxOnABox();
  const FusedSolid fused =
      FuseReconstructed(FromEightCorners(object, {30, 30}));
  EXPECT_EQ(fused.volume, 60.0 * 60.0 * 20.0 + 20.0 * 20.0 * 20.0);
  EXPECT_EQ(ExactCorners(fused), IntegerCorners(object));
  ASSERT_EQ(fused.faces.size(), 11u);
  EXPECT_EQ(fused.edges.size(), 24u);
  int with_hole = 0;
  for (const FusedFace& face : fused.faces) {
    EXPECT_FALSE(face.seen_by.empty());
    if (face.holes.empty()) continue;
    ++with_hole;
    ASSERT_EQ(face.holes.size(), 1u);
    EXPECT_EQ(face.vertices.size(), 4u);
    EXPECT_EQ(face.holes[0].size(), 4u);
    for (int v : face.vertices) EXPECT_EQ(fused.vertices[v].z(), 20.0);
    for (int v : face.holes[0]) {
      EXPECT_EQ(fused.vertices[v].z(), 20.0);
      EXPECT_GE(fused.vertices[v].x(), 20.0);
      EXPECT_LE(fused.vertices[v].x(), 40.0);
    }
  }
  EXPECT_EQ(with_hole, 1);
  for (const FusedEdge& edge : fused.edges) {
    EXPECT_EQ(edge.faces_left.size(), 1u);
    EXPECT_EQ(edge.faces_right.size(), 1u);
  }
  // The mesh: the same solid, its face with a hole in simple polygons.
  EXPECT_GT(fused.polygons.size(), fused.faces.size());
  EXPECT_EQ(ScoreSolid(fused.Mesh(), PolyhedraToMesh({object})).iou, 1.0);
  // As STEP (issue 7): the same 11 faces, the hole a loop of its face, one
  // closed valid solid; OpenCASCADE's volume (doubles) of integer corners.
  if (!StepAvailable()) GTEST_SKIP() << "built without OpenCASCADE";
  ::rangebrep::testing::TempDir dir;
  ::rangebrep::testing::WriteText(dir / "fused.step",
                                  FusedSolidToStep(fused, "box_on_a_box"));
  const StepContents step = ReadStepContents(dir / "fused.step");
  EXPECT_EQ(step.faces, 11);
  EXPECT_EQ(step.edges, 24);
  EXPECT_EQ(step.vertices, 16);
  EXPECT_EQ(step.solids, 1);
  EXPECT_EQ(step.closed_shells, 1);
  EXPECT_TRUE(step.valid);
  EXPECT_NEAR(step.volume, fused.volume, 1e-9 * fused.volume);
}

}  // namespace
}  // namespace rangebrep
