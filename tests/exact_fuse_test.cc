// Several views fused into one solid (issue 5) from exact B-reps: a box on
// seen from eight pinhole cameras around it gives exactly the box.
#include <gtest/gtest.h>

#include <set>

#include "exact_fixture.h"
#include "grid_fixture.h"
#include "rangebrep/exact_stage.h"
#include "rangebrep/fuse.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::MakeExactScene;
using ::rangebrep::testing::PinholeCamera;

Polyhedron Moved(Polyhedron p, const Eigen::Vector3d& t) {
  for (auto& v : p.vertices) v += t;
  return p;
}

// World frame: z up; a 50 x 50 x 40 box. Eight pinhole cameras, 260 above
// its top or below its bottom, over points 60 off its centre along both
// axes, look straight down or up: each sees three faces, every face is
// seen by four. Poses are exact (signed permutations), so every view's
// planes are the same exact planes in the world frame. (No floor: its
// outline, hidden by the box, is fitted to pixels and not exact.)
std::vector<ReconstructedView> BoxFromEightCorners(const Polyhedron& box) {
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
      const Eigen::Vector3d eye(25 + offset.x(), 25 + offset.y(),
                                below ? -260 : 300);
      // X_cam = R^T (X_world - eye), exact for integer coordinates.
      const Polyhedron box_cam = TransformPolyhedron(
          box, rotation.transpose(), -rotation.transpose() * eye);
      const auto scene = MakeExactScene({box_cam}, camera);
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
  const std::vector<ReconstructedView> views = BoxFromEightCorners(box);
  for (const ReconstructedView& view : views) {
    ASSERT_EQ(view.brep.faces.size(), 3u);
  }
  ViewSolidOptions options;
  options.jump_margin_px = 0.0;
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

}  // namespace
}  // namespace rangebrep
