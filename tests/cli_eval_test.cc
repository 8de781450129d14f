// `rangebrep eval`: one JSON object on stdout, exit 2 on bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rangebrep/io.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::RunCli;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

// A 4x4 orthographic scene: one square face (label 1) on the 2x2 centre
// pixels, at depth 50, and the same square as the result mesh.
class CliEvalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    prefix_ = dir_ / "sq";
    WriteText(prefix_ + ".camera.json",
              R"({"model": "orthographic", "width": 4, "height": 4,
                  "cx": 1.5, "cy": 1.5, "pixel_size": 1.0,
                  "depth_scale": 1.0})");
    std::vector<uint16_t> labels(16, 0);
    for (int i : {5, 6, 9, 10}) labels[i] = 1;
    WritePng16(prefix_ + ".labels.png", 4, 4, labels);
    for (auto& l : labels) l *= 50;
    WritePng16(prefix_ + ".depth.png", 4, 4, labels);
    WriteText(prefix_ + ".gt.json", R"({
      "labels": [{"label": 1, "object": 0, "face": 0,
                  "plane": [0, 0, -1, 50], "pixels": 4}],
      "visible_corners": [{"xyz": [-1, -1, 50], "uv": [0.5, 0.5],
                           "labels": [1]}]})");
    mesh_ = "OFF\n4 1 0\n-1 -1 50\n-1 1 50\n1 1 50\n1 -1 50\n4 0 1 2 3\n";
    WriteText(prefix_ + ".gt.off", mesh_);
    result_ = dir_ / "result.off";
    WriteText(result_, mesh_);
  }

  TempDir dir_;
  std::string prefix_, mesh_, result_;
};

TEST_F(CliEvalTest, PrintsOneJsonObjectWithEveryKey) {
  const auto run = RunCli("eval '" + result_ + "' '" + prefix_ + "'");
  ASSERT_EQ(run.status, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output);
  ASSERT_TRUE(j.is_object());
  for (const char* key : {"gt_regions", "correct", "over", "under", "missed",
                          "noise", "angle_mean_deg", "angle_max_deg"}) {
    EXPECT_TRUE(j["hoover"].contains(key)) << key;
  }
  for (const char* key :
       {"coverage", "depth_err_median_px", "depth_err_p95_px", "gt_corners",
        "corner_recall", "corner_err_mean_px", "nonmanifold_edges",
        "misoriented_edges", "degenerate_faces", "max_nonplanarity"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["hoover"]["gt_regions"], 1);
  EXPECT_EQ(j["hoover"]["correct"], 1);
  EXPECT_EQ(j["coverage"], 1.0);
  EXPECT_EQ(j["corner_recall"], 1.0);
  EXPECT_EQ(j["result_kind"], "mesh");
}

TEST_F(CliEvalTest, LabelImageHasNullMeshMetrics) {
  const auto run =
      RunCli("eval '" + prefix_ + ".labels.png' '" + prefix_ + "'");
  ASSERT_EQ(run.status, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output);
  EXPECT_EQ(j["result_kind"], "labels");
  EXPECT_EQ(j["hoover"]["correct"], 1);
  EXPECT_TRUE(j["depth_err_median_px"].is_null());
  EXPECT_TRUE(j["nonmanifold_edges"].is_null());
}

TEST_F(CliEvalTest, ToleranceOption) {
  const auto run =
      RunCli("eval --tolerance 0.95 '" + result_ + "' '" + prefix_ + "'");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_EQ(nlohmann::json::parse(run.output)["hoover"]["tolerance"], 0.95);
  const auto bad =
      RunCli("eval --tolerance 0.3 '" + result_ + "' '" + prefix_ + "'");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("tolerance"), std::string::npos) << bad.output;
}

TEST_F(CliEvalTest, MissingFileExitsTwoNamingIt) {
  const std::string missing = dir_ / "missing.off";
  const auto run = RunCli("eval '" + missing + "' '" + prefix_ + "'");
  EXPECT_EQ(run.status, 2) << run.output;
  EXPECT_NE(run.output.find(missing), std::string::npos) << run.output;

  const auto no_scene = RunCli("eval '" + result_ + "' '" + dir_ / "none'");
  EXPECT_EQ(no_scene.status, 2) << no_scene.output;
  EXPECT_NE(no_scene.output.find("none.labels.png"), std::string::npos)
      << no_scene.output;
}

TEST_F(CliEvalTest, MissingArgumentIsAUsageError) {
  const auto run = RunCli("eval '" + result_ + "'");
  EXPECT_EQ(run.status, 2) << run.output;
}

}  // namespace
}  // namespace rangebrep
