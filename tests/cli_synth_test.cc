// `rangebrep synth`: the command writes the file set, and refuses a bad
// scene with exit status 2, a message naming the file and no output.
// (Named synth_* rather than cli_*: tests/CMakeLists.txt would link a cli_*
// test against the rangebrep_cli executable.)
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::DataDir;
using ::rangebrep::testing::RunCli;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

TEST(SynthCli, WritesTheFiveFiles) {
  TempDir dir;
  const auto result = RunCli("synth '" + DataDir() +
                             "/box_clean.scene.json' -o '" + (dir / "x") + "'");
  EXPECT_EQ(result.status, 0) << result.output;
  for (const char* suffix :
       {".depth.png", ".camera.json", ".labels.png", ".gt.json", ".gt.off"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / (std::string("x") + suffix)))
        << suffix;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.mask.png"));
}

TEST(SynthCli, BadSceneExitsTwoAndWritesNothing) {
  TempDir dir;
  const std::string scene = dir / "bad.scene.json";
  WriteText(scene, R"({"camera": {"model": "orthographic", "width": 8,
      "height": 8, "pixel_size": 1, "depth_scale": 1},
      "objects": [{"name": "b", "type": "box", "size": [1, -1, 1]}]})");
  const auto result =
      RunCli("synth '" + scene + "' -o '" + (dir / "out/x") + "'");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find(scene), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("box size"), std::string::npos) << result.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(SynthCli, MissingOutputIsAUsageError) {
  const auto result = RunCli("synth '" + DataDir() + "/box_clean.scene.json'");
  EXPECT_EQ(result.status, 2) << result.output;
}

}  // namespace
}  // namespace rangebrep
