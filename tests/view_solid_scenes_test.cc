// One view's occupied-or-hidden solid on noisy scenes (issue 5, "What it
// must reach": single-view solids closed, outward, holding at least 0.99 of
// the true objects): the bundled scenes and the views of ../shared/multiview;
// and the solids fused from those views.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "rangebrep/eval.h"
#include "rangebrep/fuse.h"
#include "rangebrep/io.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/reconstruction.h"
#include "rangebrep/solid.h"
#include "rangebrep/synth.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::DataDir;
using ::rangebrep::testing::TempDir;

// Whether every vertex of the true objects projects into the image: a view
// says nothing of what lies outside it.
bool InView(const PolygonMesh& truth, const Camera& camera) {
  for (const Eigen::Vector3d& p : truth.vertices) {
    const Eigen::Vector2d uv = camera.Project(p);
    if (uv.x() < -0.5 || uv.y() < -0.5 || uv.x() > camera.width - 0.5 ||
        uv.y() > camera.height - 0.5) {
      return false;
    }
  }
  return true;
}

// The solid of PREFIX.depth.png scored against PREFIX.gt.json's objects
// but the floor; false if they are not all in view.
bool ScoreView(const std::string& prefix, SolidScore* score) {
  const PolygonMesh truth = LoadTrueObjects(prefix + ".gt.json");
  const DepthInput input = ReadDepthInput(prefix + ".depth.png");
  if (!InView(truth, input.camera)) return false;
  const PointGrid grid = MakePointGrid(input.image, input.camera);
  const ViewSolid solid = BuildViewSolid(Reconstruct(grid).exact.brep, grid);
  *score = ScoreSolid(solid.mesh, truth);
  EXPECT_TRUE(score->closed) << prefix;
  EXPECT_GT(solid.volume, 0.0) << prefix;  // outward
  EXPECT_NEAR(score->volume, solid.volume, 1e-6 * solid.volume) << prefix;
  return true;
}

TEST(ViewSolidScenes, BundledScenesHoldTheirObjects) {
  TempDir dir;
  int scored = 0;
  for (const char* name : {"two_on_floor", "occlusion", "pyramid", "hex_prism",
                           "L_prism", "frame_hole"}) {
    const std::string prefix = dir / name;
    WriteSynthResult(prefix, RenderScene(ReadSceneJson(DataDir() + "/" + name +
                                                       ".scene.json")));
    SolidScore score;
    if (!ScoreView(prefix, &score)) continue;
    ++scored;
    EXPECT_GE(score.contained, 0.99) << name;
  }
  EXPECT_GE(scored, 5);
}

TEST(ViewSolidScenes, MultiviewViewsHoldTheObject) {
  RANGEBREP_REQUIRE_SHARED(multiview, "multiview");
  int scored = 0;
  for (const char* object : {"mv_L", "mv_box"}) {
    for (int view = 0; view < 6; view += 2) {
      const std::string prefix =
          multiview + "/" + object + ".v" + std::to_string(view);
      SolidScore score;
      ASSERT_TRUE(ScoreView(prefix, &score)) << prefix;
      ++scored;
      EXPECT_GE(score.contained, 0.99) << prefix;
    }
  }
  EXPECT_EQ(scored, 6);
}

// The fused solid of each shared multi-view object (issue 5: closed,
// outward, volume IoU with the true object at least 0.95, at least 0.98 of
// it inside).
TEST(FusedScenes, MultiviewObjects) {
  RANGEBREP_REQUIRE_SHARED(multiview, "multiview");
  for (const char* object : {"mv_L", "mv_box"}) {
    const std::string prefix = multiview + "/" + object;
    const FusedSolid fused = Fuse(ReadPosesJson(prefix + ".poses.json"));
    EXPECT_EQ(fused.views.size(), 6u);
    EXPECT_GT(fused.volume, 0.0) << object;
    const SolidScore score =
        ScoreSolid(fused.Mesh(), ReadMesh(prefix + ".object.off"));
    EXPECT_TRUE(score.closed) << object;
    EXPECT_GE(score.iou, 0.95) << object;
    EXPECT_GE(score.contained, 0.98) << object;
  }
}

}  // namespace
}  // namespace rangebrep
