// rangebrep info from the command line: the image, its camera and its
// noise model.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::DataDir;
using ::rangebrep::testing::Quote;
using ::rangebrep::testing::RunCli;
using ::rangebrep::testing::TempDir;

TEST(InfoCli, DescribesTheImageAndItsNoise) {
  TempDir dir;
  const std::string prefix = dir / "box";
  ASSERT_EQ(RunCli("synth " + Quote(DataDir() + "/box_noisy.scene.json") +
                   " -o " + Quote(prefix))
                .status,
            0);
  const auto result = RunCli("info " + Quote(prefix + ".depth.png"));
  ASSERT_EQ(result.status, 0) << result.output;
  for (
      const char* line :
      {R"(box\.depth\.png: 256x256, orthographic camera)",
       R"(usable pixels: \d+ of 65536)",
       // The scene adds Gaussian noise of 0.4 and quantises to 0.05.
       R"(noise: depth 0\.(39|40|41)\d*, growing 0 Z\^2, lateral 0 px, step 0\.05;)",
       R"(noise at depth [0-9.]+: 0\.(39|40|41))"}) {
    EXPECT_TRUE(std::regex_search(result.output, std::regex(line)))
        << line << "\n"
        << result.output;
  }
  const auto missing = RunCli("info " + Quote(dir / "none.depth.png"));
  EXPECT_EQ(missing.status, 2) << missing.output;
}

}  // namespace
}  // namespace rangebrep
