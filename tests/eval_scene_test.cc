// End-to-end eval on a tiny hand-made scene: one 6x6 square facing a 10x10
// orthographic camera (pixel size 1) at depth 100.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/plane_fit.h"
#include "rangebrep/camera.h"
#include "rangebrep/errors.h"
#include "rangebrep/eval.h"
#include "rangebrep/io.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

constexpr int kSize = 10;
constexpr double kDepth = 100.0;

// X = u - 4.5, so the square |X|, |Y| <= 3 covers the pixel centres
// u, v = 2..7: 36 pixels, label 1.
std::vector<uint16_t> SquareLabels() {
  std::vector<uint16_t> labels(kSize * kSize, 0);
  for (int v = 2; v <= 7; ++v) {
    for (int u = 2; u <= 7; ++u) labels[v * kSize + u] = 1;
  }
  return labels;
}

// The square's corners, CCW seen from the camera (normal (0, 0, -1)),
// shifted by (dx, dy, dz).
std::string SquareOff(double dx = 0, double dy = 0, double dz = 0,
                      bool reversed = false) {
  const double xy[4][2] = {{-3, -3}, {-3, 3}, {3, 3}, {3, -3}};
  std::string text = "OFF\n4 1 0\n";
  for (const auto& p : xy) {
    text += std::to_string(p[0] + dx) + " " + std::to_string(p[1] + dy) + " " +
            std::to_string(kDepth + dz) + "\n";
  }
  text += reversed ? "4 3 2 1 0\n" : "4 0 1 2 3\n";
  return text;
}

class SquareScene : public ::testing::Test {
 protected:
  void SetUp() override {
    prefix_ = dir_ / "square";
    WriteText(prefix_ + ".camera.json",
              R"({"model": "orthographic", "width": 10, "height": 10,
                  "cx": 4.5, "cy": 4.5, "pixel_size": 1.0,
                  "depth_scale": 1.0})");
    WritePng16(prefix_ + ".labels.png", kSize, kSize, SquareLabels());
    std::vector<uint16_t> depth(kSize * kSize, 0);
    const auto labels = SquareLabels();
    for (size_t i = 0; i < depth.size(); ++i) {
      if (labels[i]) depth[i] = static_cast<uint16_t>(kDepth);
    }
    WritePng16(prefix_ + ".depth.png", kSize, kSize, depth);
    WriteText(prefix_ + ".gt.json", R"({
      "camera": {"model": "orthographic", "width": 10, "height": 10,
                 "cx": 4.5, "cy": 4.5, "pixel_size": 1.0, "depth_scale": 1.0},
      "noise": {},
      "objects": [{"name": "square",
                   "vertices": [[-3, -3, 100], [-3, 3, 100], [3, 3, 100],
                                [3, -3, 100]],
                   "faces": [[0, 1, 2, 3]]}],
      "labels": [{"label": 1, "object": 0, "face": 0,
                  "plane": [0, 0, -1, 100], "pixels": 36}],
      "visible_corners": [
        {"xyz": [-3, -3, 100], "uv": [1.5, 1.5], "labels": [1]},
        {"xyz": [-3, 3, 100], "uv": [1.5, 7.5], "labels": [1]},
        {"xyz": [3, 3, 100], "uv": [7.5, 7.5], "labels": [1]},
        {"xyz": [3, -3, 100], "uv": [7.5, 1.5], "labels": [1]}]})");
    WriteText(prefix_ + ".gt.off", SquareOff());
  }

  EvalReport EvalOff(const std::string& off_text) {
    const std::string path = dir_ / "result.off";
    WriteText(path, off_text);
    return Evaluate(path, prefix_);
  }

  TempDir dir_;
  std::string prefix_;
};

TEST_F(SquareScene, TheTrueMeshScoresPerfectly) {
  const EvalReport r = EvalOff(SquareOff());
  EXPECT_EQ(r.result_kind, ResultKind::kMesh);
  EXPECT_EQ(r.scene_kind, SceneKind::kSynthetic);
  EXPECT_EQ(r.hoover.truth_regions, 1);
  EXPECT_EQ(r.hoover.correct, 1);
  EXPECT_EQ(r.hoover.missed, 0);
  EXPECT_EQ(r.hoover.noise, 0);
  ASSERT_EQ(r.hoover.correct_pairs.size(), 1u);
  EXPECT_EQ(r.hoover.correct_pairs[0].machine, 1);  // face 0
  EXPECT_EQ(r.hoover.correct_pairs[0].overlap, 36);
  ASSERT_TRUE(r.angle_max_deg.has_value());
  EXPECT_NEAR(*r.angle_max_deg, 0.0, 1e-9);
  EXPECT_EQ(r.true_pixels, 36);
  EXPECT_DOUBLE_EQ(r.coverage.value(), 1.0);
  EXPECT_EQ(r.depth_pixels, 36);
  EXPECT_NEAR(r.depth_err_median_px.value(), 0.0, 1e-9);
  EXPECT_NEAR(r.depth_err_p95_px.value(), 0.0, 1e-9);
  EXPECT_EQ(r.gt_corners, 4);
  EXPECT_DOUBLE_EQ(r.corner_recall.value(), 1.0);
  EXPECT_NEAR(r.corner_err_mean_px.value(), 0.0, 1e-9);
  ASSERT_TRUE(r.mesh.has_value());
  EXPECT_EQ(r.mesh->boundary_edges, 4);
  EXPECT_EQ(r.mesh->misoriented_edges, 0);
}

TEST_F(SquareScene, TheReversedMeshIsNotSeen) {
  // Front faces only: the reversed square faces away and renders nowhere.
  const EvalReport r = EvalOff(SquareOff(0, 0, 0, /*reversed=*/true));
  EXPECT_EQ(r.hoover.correct, 0);
  EXPECT_EQ(r.hoover.missed, 1);
  EXPECT_EQ(r.hoover.machine_regions, 0);
  EXPECT_DOUBLE_EQ(r.coverage.value(), 0.0);
  EXPECT_EQ(r.depth_pixels, 0);
  EXPECT_FALSE(r.depth_err_median_px.has_value());
  EXPECT_FALSE(r.angle_mean_deg.has_value());
}

TEST_F(SquareScene, DepthAndCornerErrorsAreInPixelFootprints) {
  // 0.5 units behind the truth, pixel size 1: every pixel 0.5 footprints
  // off, every corner 0.5 footprints from its vertex.
  const EvalReport r = EvalOff(SquareOff(0, 0, 0.5));
  EXPECT_EQ(r.hoover.correct, 1);
  EXPECT_NEAR(r.depth_err_median_px.value(), 0.5, 1e-9);
  EXPECT_NEAR(r.depth_err_p95_px.value(), 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(r.corner_recall.value(), 1.0);
  EXPECT_NEAR(r.corner_err_mean_px.value(), 0.5, 1e-9);
}

TEST_F(SquareScene, ShiftedMeshMissesTheFaceAndItsCorners) {
  // 4 pixels to the right: the square covers columns 6..11 clipped to 6..9,
  // 2 of its 6 columns on the true face (O = 12 of P_n = 36, P_m = 24):
  // missed and noise. The true corners (3, +-3) are 2 footprints from the
  // shifted (1, +-3): found; (-3, +-3) are 4 from their nearest: not found.
  const EvalReport r = EvalOff(SquareOff(4, 0, 0));
  EXPECT_EQ(r.hoover.correct, 0);
  EXPECT_EQ(r.hoover.missed, 1);
  EXPECT_EQ(r.hoover.noise, 1);
  EXPECT_NEAR(r.coverage.value(), 12.0 / 36.0, 1e-12);
  EXPECT_EQ(r.corners_found, 2);
  EXPECT_DOUBLE_EQ(r.corner_recall.value(), 0.5);
  EXPECT_NEAR(r.corner_err_mean_px.value(), 2.0, 1e-9);
  // Where both exist the depths agree.
  EXPECT_EQ(r.depth_pixels, 12);
  EXPECT_NEAR(r.depth_err_median_px.value(), 0.0, 1e-9);
}

TEST_F(SquareScene, CreasedFaceIsOverSegmented) {
  // The square as two 3x6 halves (columns 2..4 and 5..7) meeting at a
  // slight crease: two faces, over-segmented.
  const EvalReport r = EvalOff(
      "OFF\n6 2 0\n-3 -3 100\n-3 3 100\n0 3 100\n0 -3 100\n3 3 100.3\n"
      "3 -3 100.3\n4 0 1 2 3\n4 3 2 4 5\n");
  EXPECT_EQ(r.hoover.correct, 0);
  EXPECT_EQ(r.hoover.over, 1);
  EXPECT_DOUBLE_EQ(r.coverage.value(), 1.0);
  EXPECT_EQ(r.mesh->edges, 7);
  EXPECT_EQ(r.mesh->misoriented_edges, 0);
}

TEST_F(SquareScene, CoplanarPiecesAreOneFace) {
  // The same halves in one plane: one face written as two polygons (as a
  // face with holes is), scored as one.
  const EvalReport r = EvalOff(
      "OFF\n6 2 0\n-3 -3 100\n-3 3 100\n0 3 100\n0 -3 100\n3 3 100\n"
      "3 -3 100\n4 0 1 2 3\n4 3 2 4 5\n");
  EXPECT_EQ(r.hoover.correct, 1);
  EXPECT_EQ(r.hoover.over, 0);
  EXPECT_EQ(r.hoover.machine_regions, 1);
}

TEST_F(SquareScene, LabelImageResultIsScoredWithFittedPlanes) {
  const std::string path = dir_ / "result.labels.png";
  std::vector<uint16_t> labels = SquareLabels();
  for (auto& l : labels) l = l ? 9 : 0;
  WritePng16(path, kSize, kSize, labels);
  const EvalReport r = Evaluate(path, prefix_);
  EXPECT_EQ(r.result_kind, ResultKind::kLabels);
  EXPECT_EQ(r.hoover.correct, 1);
  EXPECT_EQ(r.hoover.correct_pairs[0].machine, 9);
  // The flat range points fit the true plane exactly.
  EXPECT_NEAR(r.angle_max_deg.value(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.coverage.value(), 1.0);
  EXPECT_FALSE(r.depth_err_median_px.has_value());
  EXPECT_FALSE(r.corner_recall.has_value());
  EXPECT_FALSE(r.mesh.has_value());
  EXPECT_EQ(r.gt_corners, 4);
}

TEST_F(SquareScene, ToleranceOptionIsUsed) {
  // 5 of the 6 columns (X <= 2): O = 30 of P_n = 36 = 0.83: correct at 0.8,
  // missed at 0.9.
  const std::string path = dir_ / "result.off";
  WriteText(path,
            "OFF\n4 1 0\n-3 -3 100\n-3 3 100\n2 3 100\n2 -3 100\n4 0 1 2 3\n");
  EvalOptions options;
  EXPECT_EQ(Evaluate(path, prefix_, options).hoover.correct, 1);
  options.hoover.tolerance = 0.9;
  const EvalReport r = Evaluate(path, prefix_, options);
  EXPECT_EQ(r.hoover.correct, 0);
  EXPECT_EQ(r.hoover.missed, 1);
  EXPECT_DOUBLE_EQ(r.tolerance, 0.9);
}

TEST_F(SquareScene, JsonHasEveryKey) {
  const std::string path = dir_ / "result.off";
  WriteText(path, SquareOff());
  const std::string json = EvalReportToJson(Evaluate(path, prefix_));
  for (const char* key :
       {"\"hoover\"", "\"gt_regions\"", "\"correct\"", "\"over\"", "\"under\"",
        "\"missed\"", "\"noise\"", "\"angle_mean_deg\"", "\"angle_max_deg\"",
        "\"coverage\"", "\"depth_err_median_px\"", "\"depth_err_p95_px\"",
        "\"gt_corners\"", "\"corner_recall\"", "\"corner_err_mean_px\"",
        "\"nonmanifold_edges\"", "\"misoriented_edges\"",
        "\"degenerate_faces\"", "\"max_nonplanarity\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
}

TEST_F(SquareScene, BadInputNamesTheFile) {
  const std::string off = dir_ / "result.off";
  WriteText(off, SquareOff());
  // Missing result, missing scene file.
  try {
    Evaluate(dir_ / "nothing.off", prefix_);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir_ / "nothing.off");
  }
  try {
    Evaluate(off, dir_ / "nothing");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir_ / "nothing.labels.png");
  }
  // A label image of the wrong size.
  const std::string small = dir_ / "small.png";
  WritePng16(small, 5, 5, std::vector<uint16_t>(25, 1));
  try {
    Evaluate(small, prefix_);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), small);
  }
  // A true label gt.json has no plane for.
  std::vector<uint16_t> labels = SquareLabels();
  labels[0] = 3;
  WritePng16(prefix_ + ".labels.png", kSize, kSize, labels);
  try {
    Evaluate(off, prefix_);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), prefix_ + ".gt.json");
  }
  // Broken gt.json.
  WritePng16(prefix_ + ".labels.png", kSize, kSize, SquareLabels());
  WriteText(prefix_ + ".gt.json", "{\"labels\": [");
  EXPECT_THROW(Evaluate(off, prefix_), InputError);
}

TEST_F(SquareScene, ScenePrefixMayNameOneOfItsFiles) {
  const std::string off = dir_ / "result.off";
  WriteText(off, SquareOff());
  EXPECT_EQ(Evaluate(off, prefix_ + ".gt.json").hoover.correct, 1);
}

// A hand-made SegComp pair, 512x512: region 10 on rows and columns 200..299
// measured at raw(r, c), no data elsewhere. Returns the .range path.
std::string WriteSquareScan(const TempDir& dir,
                            const std::function<int(int, int)>& raw) {
  const int n = 512;
  std::vector<uint8_t> range(n * n, 0), gt(n * n, 0);
  for (int r = 200; r < 300; ++r) {
    for (int c = 200; c < 300; ++c) {
      range[r * n + c] = static_cast<uint8_t>(raw(r, c));
      gt[r * n + c] = 10;
    }
  }
  const std::string range_path = dir / "scan.range";
  WriteSunRaster(range_path, n, n, range);
  WriteSunRaster(dir / "scan.gt-seg", n, n, gt);
  return range_path;
}

TEST(AbwSceneTest, ShadowsUnderAMeshFaceAreNotCounted) {
  // A hand-made SegComp pair, 512x512: region 10 on rows and columns
  // 200..299 measured at raw 100, no data elsewhere. The result is one face
  // over columns 200..349, so a third of it lies over the shadow at columns
  // 300..349. Counted, that would give P_m = 15000 > 10000 / 0.8 and no
  // correct detection; left out (FORMAT.md) the face is correct.
  TempDir dir;
  const int n = 512;
  const std::string range_path =
      WriteSquareScan(dir, [](int, int) { return 100; });

  const EvalScene scene = LoadEvalScene(range_path);
  EXPECT_EQ(scene.kind, SceneKind::kAbw);
  const Camera camera = AbwCamera("scan.range", n, n);
  const double z = camera.DepthFromRaw(100);
  PolygonMesh mesh;
  for (const auto& uv : {Eigen::Vector2d(199.5, 199.5),
                         {199.5, 299.5},
                         {349.5, 299.5},
                         {349.5, 199.5}}) {
    mesh.vertices.push_back(camera.Backproject(uv, z));
  }
  mesh.faces = {{0, 1, 2, 3}};
  const EvalReport r = EvaluateMesh(mesh, scene);
  EXPECT_EQ(r.hoover.truth_regions, 1);
  EXPECT_EQ(r.hoover.correct, 1);
  EXPECT_EQ(r.hoover.machine_sizes.at(1), 10000);
  EXPECT_DOUBLE_EQ(r.coverage.value(), 1.0);
  EXPECT_LT(r.angle_max_deg.value(), 1e-6);
  EXPECT_EQ(r.depth_pixels, 10000);
  EXPECT_LT(r.depth_err_p95_px.value(), 1e-6);
  EXPECT_EQ(r.gt_corners, 0);
  EXPECT_FALSE(r.corner_recall.has_value());

  // The same comparison with every pixel counted fails, as claimed above.
  std::vector<int> machine(n * n, 0);
  for (int r = 200; r < 300; ++r) {
    for (int c = 200; c < 350; ++c) machine[r * n + c] = 1;
  }
  EXPECT_EQ(CompareRegions(scene.truth, machine, {}).correct, 0);
  EXPECT_EQ(CompareRegions(scene.truth, machine, scene.counted).correct, 1);
}

TEST(AbwSceneTest, TruePlanesIgnoreWrongDepths) {
  // A flat region (raw 100: constant Z, normal along the axis) with a
  // corner of wrong depths (raw 112, 15 mm off) that tilt a plain TLS plane
  // by degrees; the robust plane is the region's.
  TempDir dir;
  const int n = 512;
  const std::string range_path = WriteSquareScan(
      dir, [](int r, int c) { return r < 210 && c < 220 ? 112 : 100; });
  std::vector<int> labels(n * n, 0);
  for (int r = 200; r < 300; ++r) {
    for (int c = 200; c < 300; ++c) labels[r * n + c] = 1;
  }
  const EvalScene scene = LoadEvalScene(range_path);
  ASSERT_EQ(scene.true_normals.count(10), 1u);
  const Eigen::Vector3d axis(0, 0, -1);  // towards the sensor
  EXPECT_LT((scene.true_normals.at(10) - axis).norm(), 1e-9);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n * n; ++i) {
    if (labels[i] == 1) points.push_back(scene.points[i]);
  }
  EXPECT_GT(eval_internal::AngleDeg(
                eval_internal::FitPlaneTls(points)->normal.cwiseAbs(),
                axis.cwiseAbs()),
            1.0);

  // The label image's own region, refitted the same way: no angle.
  const EvalReport refit = EvaluateLabels(labels, scene);
  ASSERT_EQ(refit.hoover.correct, 1);
  EXPECT_LT(refit.angle_max_deg.value(), 1e-6);
  // A segmentation's own planes, scored as given: 10 degrees off.
  const double a = 10.0 * M_PI / 180.0;
  const std::vector<Eigen::Vector3d> normals = {
      Eigen::Vector3d(std::sin(a), 0, -std::cos(a))};
  const EvalReport own = EvaluateLabels(labels, normals, scene);
  ASSERT_EQ(own.hoover.correct, 1);
  EXPECT_NEAR(own.angle_max_deg.value(), 10.0, 1e-9);
  // A correct region with no normal given is refused.
  EXPECT_THROW(EvaluateLabels(labels, {}, scene), std::invalid_argument);
}

}  // namespace
}  // namespace rangebrep
