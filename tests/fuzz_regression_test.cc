// The fuzz targets (fuzz/fuzz_targets.h) over their seed corpora and over
// every input a fuzzer found a fault with (tests/fuzz/regressions/NAME/,
// kept after the fix): each must be refused or taken, never crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "fuzz_targets.h"
#include "test_util.h"

namespace rangebrep {
namespace {

TEST(FuzzRegression, SeedsAndFoundInputsRunClean) {
  const std::filesystem::path root =
      std::filesystem::path(RANGEBREP_SOURCE_DIR) / "tests" / "fuzz";
  int inputs = 0;
  for (const fuzz::Target& target : fuzz::Targets()) {
    int seeds = 0;
    for (const char* kind : {"corpus", "regressions"}) {
      const std::filesystem::path dir = root / kind / target.name;
      if (!std::filesystem::is_directory(dir)) continue;
      for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string bytes =
            ::rangebrep::testing::ReadText(entry.path().string());
        SCOPED_TRACE(entry.path().string());
        EXPECT_EQ(target.run(reinterpret_cast<const uint8_t*>(bytes.data()),
                             bytes.size()),
                  0);
        ++inputs;
        seeds += std::string(kind) == "corpus";
      }
    }
    EXPECT_GT(seeds, 0) << target.name << " has no seed corpus";
  }
  EXPECT_GE(inputs, 7);
}

}  // namespace
}  // namespace rangebrep
