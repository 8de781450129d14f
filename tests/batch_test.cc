// The batch stage (issue 7): inputs listed from files and folders, shards,
// one row per image whatever happens to it, and the summary CSV.
#include "rangebrep/batch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "grid_fixture.h"
#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::ReadText;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

// A 64x64 depth image of a tilted plane, with its orthographic camera.
void WritePlaneImage(const std::string& prefix) {
  const int size = 64;
  std::vector<uint16_t> raw(size * size);
  for (int v = 0; v < size; ++v) {
    for (int u = 0; u < size; ++u) raw[v * size + u] = 4000 + 8 * u + 3 * v;
  }
  WritePng16(prefix + ".depth.png", size, size, raw);
  WriteCameraJson(prefix + ".camera.json",
                  ::rangebrep::testing::OrthoCamera(size, size, 1.0, 0.05));
}

std::vector<std::string> Stems(const std::vector<BatchInput>& inputs) {
  std::vector<std::string> stems;
  for (const BatchInput& input : inputs) stems.push_back(input.output_stem);
  return stems;
}

TEST(Batch, FoldersGiveTheirDepthImagesWithCamerasAndRangeFiles) {
  TempDir dir;
  std::filesystem::create_directories(dir / "scans/deeper");
  WritePlaneImage(dir / "scans/b");
  WritePlaneImage(dir / "scans/deeper/a");
  WriteText(dir / "scans/c.range", "not read yet");
  WriteText(dir / "scans/lonely.depth.png", "no camera beside it");
  WriteText(dir / "scans/notes.txt", "not an input");
  WritePlaneImage(dir / "single");
  const std::vector<BatchInput> inputs =
      ListBatchInputs({dir / "scans", dir / "single.depth.png"});
  EXPECT_EQ(Stems(inputs),
            (std::vector<std::string>{"b", "c", "deeper/a", "single"}));
  EXPECT_EQ(inputs[2].path, dir / "scans/deeper/a.depth.png");
}

TEST(Batch, MissingInputsEmptyFoldersAndCollisionsAreRefused) {
  TempDir dir;
  EXPECT_THROW(ListBatchInputs({dir / "nowhere"}), InputError);
  std::filesystem::create_directories(dir / "empty");
  EXPECT_THROW(ListBatchInputs({dir / "empty"}), InputError);
  std::filesystem::create_directories(dir / "x");
  std::filesystem::create_directories(dir / "y");
  WritePlaneImage(dir / "x/a");
  WritePlaneImage(dir / "y/a");
  // Both would write OUTDIR/a.*.
  EXPECT_THROW(ListBatchInputs({dir / "x/a.depth.png", dir / "y/a.depth.png"}),
               std::invalid_argument);
  // x/a from the folder x is named a too.
  EXPECT_THROW(ListBatchInputs({dir / "x", dir / "y/a.depth.png"}),
               std::invalid_argument);
  EXPECT_THROW(ListBatchInputs({dir / "x", dir / "y"}), std::invalid_argument);
  WritePlaneImage(dir / "y/b");
  EXPECT_EQ(Stems(ListBatchInputs({dir / "x", dir / "y/b.depth.png"})),
            (std::vector<std::string>{"a", "b"}));
}

TEST(Batch, ShardsPartitionTheInputs) {
  std::vector<BatchInput> inputs;
  for (int k = 0; k < 10; ++k) inputs.push_back({"p", std::to_string(k)});
  std::multiset<std::string> seen;
  for (int index = 0; index < 3; ++index) {
    const std::vector<BatchInput> part = ShardOf(inputs, index, 3);
    EXPECT_EQ(part.size(), index == 0 ? 4u : 3u);
    EXPECT_EQ(part.front().output_stem, std::to_string(index));
    for (const BatchInput& input : part) seen.insert(input.output_stem);
  }
  EXPECT_EQ(seen.size(), 10u);
  EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), 10u);
  EXPECT_TRUE(ShardOf(inputs, 11, 12).empty());
  EXPECT_THROW(ShardOf(inputs, 3, 3), std::invalid_argument);
  EXPECT_THROW(ShardOf(inputs, -1, 3), std::invalid_argument);
  EXPECT_THROW(ShardOf(inputs, 0, 0), std::invalid_argument);
}

TEST(Batch, OptionsAreChecked) {
  TempDir dir;
  BatchOptions options;
  options.output_folder = dir.path().string();
  EXPECT_NO_THROW(options.Check());
  options.formats = {"off", "obj"};
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options.formats = {"off", "off"};
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options.formats = {};
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options.formats = {"ply"};
  options.jobs = 0;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options.jobs = 2;
  options.output_folder = "";
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options.output_folder = dir / "missing";
  EXPECT_THROW(RunBatch({}, options), InputError);
}

// A good image, a broken one and one with no usable pixel: three rows in
// the inputs' order, outputs only for the good one, progress called once
// for each.
TEST(Batch, EveryInputGetsItsRowAndOnlyGoodOnesGetOutputs) {
  TempDir dir;
  std::filesystem::create_directories(dir / "in");
  std::filesystem::create_directories(dir / "out");
  WritePlaneImage(dir / "in/good");
  WritePlaneImage(dir / "in/broken");
  WriteText(dir / "in/broken.depth.png", "PNG? no");
  WritePng16(dir / "in/empty.depth.png", 64, 64,
             std::vector<uint16_t>(64 * 64, 0));
  WriteCameraJson(dir / "in/empty.camera.json",
                  ::rangebrep::testing::OrthoCamera(64, 64, 1.0, 0.05));
  BatchOptions options;
  options.output_folder = dir / "out";
  options.formats = {"off", "ply", "json"};
  options.jobs = 2;
  std::vector<size_t> done;
  const std::vector<BatchRow> rows =
      RunBatch(ListBatchInputs({dir / "in"}), options,
               [&](const BatchRow&, size_t n) { done.push_back(n); });
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(done, (std::vector<size_t>{1, 2, 3}));
  EXPECT_EQ(rows[0].file, dir / "in/broken.depth.png");
  EXPECT_EQ(rows[0].status, "bad input");
  EXPECT_TRUE(::rangebrep::testing::Has(rows[0].message, "broken.depth.png"));
  EXPECT_EQ(rows[1].status, "failed");
  EXPECT_TRUE(::rangebrep::testing::Has(rows[1].message, "no usable pixel"));
  EXPECT_EQ(rows[2].status, "ok") << rows[2].message;
  EXPECT_EQ(rows[2].faces, 1);
  EXPECT_EQ(rows[2].edges, rows[2].vertices);  // one loop
  for (const char* extension : {".off", ".ply", ".json"}) {
    EXPECT_TRUE(
        std::filesystem::exists(dir / ("out/good" + std::string(extension))));
    EXPECT_FALSE(
        std::filesystem::exists(dir / ("out/broken" + std::string(extension))));
    EXPECT_FALSE(
        std::filesystem::exists(dir / ("out/empty" + std::string(extension))));
  }
}

TEST(Batch, SummaryCsvQuotesWhatNeedsIt) {
  BatchRow ok{"a.depth.png", "ok", 3, 9, 7, 12.34, ""};
  BatchRow bad{"b,c.depth.png",
               "bad input",
               0,
               0,
               0,
               1.0,
               "b,c.depth.png: said \"no\"\nand more"};
  EXPECT_EQ(BatchSummaryCsv({ok, bad}),
            "file,status,faces,edges,vertices,milliseconds,message\n"
            "a.depth.png,ok,3,9,7,12.3,\n"
            "\"b,c.depth.png\",bad input,0,0,0,1.0,\"b,c.depth.png: said "
            "\"\"no\"\"\nand more\"\n");
}

}  // namespace
}  // namespace rangebrep
