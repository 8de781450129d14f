// The eval stage on the shared data set: the ground truth scored against
// itself must come out perfect.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "rangebrep/eval.h"
#include "rangebrep/io.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::TempDir;

std::vector<std::string> ScenePrefixes(const std::string& dir) {
  std::vector<std::string> prefixes;
  const std::string suffix = ".gt.json";
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string path = entry.path().string();
    if (path.size() > suffix.size() &&
        path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0) {
      prefixes.push_back(path.substr(0, path.size() - suffix.size()));
    }
  }
  std::sort(prefixes.begin(), prefixes.end());
  return prefixes;
}

TEST(EvalSharedTest, GroundTruthMeshScoresEveryFaceOfTheScenes) {
  RANGEBREP_REQUIRE_SHARED(dir, "scenes");
  const auto prefixes = ScenePrefixes(dir);
  ASSERT_FALSE(prefixes.empty());
  for (const std::string& prefix : prefixes) {
    SCOPED_TRACE(prefix);
    const EvalScene scene = LoadEvalScene(prefix);
    const PolygonMesh mesh = ReadMesh(prefix + ".gt.off");
    const EvalReport r = EvaluateMesh(mesh, scene);
    // The labels come from rendering these polyhedra with the same camera,
    // so every true face is found with its own plane, at its own depth.
    EXPECT_EQ(r.hoover.correct, r.hoover.truth_regions);
    EXPECT_EQ(r.hoover.noise, 0);
    EXPECT_GT(r.hoover.truth_regions, 0);
    // gt.off has 9 significant digits: planes agree to ~1e-5 degrees.
    EXPECT_LT(r.angle_max_deg.value_or(1.0), 1e-3);
    EXPECT_GT(r.coverage.value_or(0.0), 0.999);
    EXPECT_LT(r.depth_err_p95_px.value_or(1.0), 1e-6);
    EXPECT_DOUBLE_EQ(r.corner_recall.value_or(0.0), 1.0);
    // Closed, consistently oriented polyhedra.
    ASSERT_TRUE(r.mesh.has_value());
    EXPECT_EQ(r.mesh->nonmanifold_edges, 0);
    EXPECT_EQ(r.mesh->misoriented_edges, 0);
    EXPECT_EQ(r.mesh->boundary_edges, 0);
    EXPECT_EQ(r.mesh->degenerate_faces, 0);
    EXPECT_LT(r.mesh->max_nonplanarity, 1e-4);
  }
}

TEST(EvalSharedTest, GroundTruthLabelsScoreThemselves) {
  RANGEBREP_REQUIRE_SHARED(dir, "scenes");
  for (const std::string& prefix : ScenePrefixes(dir)) {
    SCOPED_TRACE(prefix);
    const EvalReport r = Evaluate(prefix + ".labels.png", prefix);
    EXPECT_EQ(r.result_kind, ResultKind::kLabels);
    EXPECT_EQ(r.hoover.correct, r.hoover.truth_regions);
    EXPECT_EQ(r.hoover.missed + r.hoover.noise + r.hoover.over + r.hoover.under,
              0);
    EXPECT_DOUBLE_EQ(r.coverage.value_or(0.0), 1.0);
  }
}

TEST(EvalSharedTest, AbwGroundTruthScoresItself) {
  RANGEBREP_REQUIRE_SHARED(dir, "abw");
  const std::string range = dir + "/abw.test.0.range";
  const GreyImage gt = ReadSunRaster(dir + "/abw.test.0.gt-seg");
  std::vector<uint16_t> labels;
  for (double v : gt.values)
    labels.push_back(static_cast<uint16_t>(v >= 10 ? v : 0));
  TempDir tmp;
  const std::string png = tmp / "abw.test.0.labels.png";
  WritePng16(png, gt.width, gt.height, labels);

  const EvalReport r = Evaluate(png, range);
  EXPECT_EQ(r.scene_kind, SceneKind::kAbw);
  EXPECT_GT(r.hoover.truth_regions, 10);
  EXPECT_EQ(r.hoover.correct, r.hoover.truth_regions);
  ASSERT_TRUE(r.angle_max_deg.has_value());
  EXPECT_EQ(*r.angle_max_deg, 0.0);
  EXPECT_EQ(r.gt_corners, 0);
}

TEST(EvalSharedTest, AbwShadowsAreNotCounted) {
  // A label image that marks every pixel as one region: the shadows (no
  // range data) must not count towards its size.
  RANGEBREP_REQUIRE_SHARED(dir, "abw");
  const std::string range = dir + "/abw.test.0.range";
  const EvalScene scene = LoadEvalScene(range);
  int64_t measured = 0;
  for (uint8_t c : scene.counted) measured += c;
  EXPECT_GT(measured, 0);
  EXPECT_LT(measured, static_cast<int64_t>(scene.counted.size()));
  const HooverResult h = CompareRegions(
      scene.truth, std::vector<int>(scene.truth.size(), 1), scene.counted);
  EXPECT_EQ(h.machine_sizes.at(1), measured);
}

}  // namespace
}  // namespace rangebrep
