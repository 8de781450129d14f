// rangebrep batch (issue 7): a folder of scenes rendered by synth, through
// batch serially, in parallel and in shards; the same files every way, the
// same as `reconstruct` writes, and a failed image reported while the rest
// go on.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::DataDir;
using ::rangebrep::testing::Has;
using ::rangebrep::testing::Quote;
using ::rangebrep::testing::ReadText;
using ::rangebrep::testing::RunCli;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;
namespace fs = std::filesystem;

// in/box_clean, in/pyramid, in/sub/stairs and in/sub/L_prism.
void MakeInputs(const TempDir& dir) {
  fs::create_directories(dir / "in/sub");
  for (const char* name :
       {"box_clean", "pyramid", "sub/stairs", "sub/L_prism"}) {
    const std::string scene = fs::path(name).filename().string();
    const auto synth =
        RunCli("synth " + Quote(DataDir() + "/" + scene + ".scene.json") +
               " -o " + Quote(dir / ("in/" + std::string(name))));
    ASSERT_EQ(synth.status, 0) << synth.output;
  }
}

// Every file under folder (relative name -> bytes), summaries left out.
std::map<std::string, std::string> Outputs(const std::string& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    const std::string name =
        entry.path().lexically_relative(folder).generic_string();
    if (entry.is_regular_file() && name.rfind("summary", 0) != 0) {
      files[name] = ReadText(entry.path().string());
    }
  }
  return files;
}

std::vector<std::vector<std::string>> CsvRows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> fields;
    std::istringstream parts(line);
    std::string field;
    while (std::getline(parts, field, ',')) fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

TEST(CliBatch, FolderOfScenesMirrorsNamesAndMatchesReconstruct) {
  TempDir dir;
  MakeInputs(dir);
  const auto run = RunCli("batch " + Quote(dir / "in") + " -o " +
                          Quote(dir / "out") + " --formats off,ply,json");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_TRUE(Has(run.output, "4 images, 4 ok, 0 failed"));
  // Not a terminal: one plain line per image.
  EXPECT_TRUE(Has(run.output, "[4/4] "));
  const auto files = Outputs(dir / "out");
  EXPECT_EQ(files.size(), 12u);
  for (const char* stem :
       {"box_clean", "pyramid", "sub/stairs", "sub/L_prism"}) {
    for (const char* extension : {".off", ".ply", ".json"}) {
      EXPECT_EQ(files.count(stem + std::string(extension)), 1u)
          << stem << extension;
    }
  }
  // The same bytes as reconstruct writes.
  ASSERT_EQ(RunCli("reconstruct " + Quote(dir / "in/sub/stairs.depth.png") +
                   " -o " + Quote(dir / "stairs.off") + " --json " +
                   Quote(dir / "stairs.json"))
                .status,
            0);
  EXPECT_EQ(files.at("sub/stairs.off"), ReadText(dir / "stairs.off"));
  EXPECT_EQ(files.at("sub/stairs.json"), ReadText(dir / "stairs.json"));
  // The summary: a header and a row per image, in sorted order, with the
  // B-rep's counts.
  const auto rows = CsvRows(ReadText(dir / "out/summary.csv"));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0],
            (std::vector<std::string>{"file", "status", "faces", "edges",
                                      "vertices", "milliseconds", "message"}));
  const std::vector<std::string> order = {"box_clean", "pyramid", "sub/L_prism",
                                          "sub/stairs"};
  for (size_t k = 0; k < order.size(); ++k) {
    const auto& row = rows[k + 1];
    ASSERT_GE(row.size(), 6u);
    EXPECT_EQ(row[0], dir / ("in/" + order[k] + ".depth.png"));
    EXPECT_EQ(row[1], "ok");
    const auto brep = nlohmann::json::parse(files.at(order[k] + ".json"));
    EXPECT_EQ(std::stoi(row[2]), static_cast<int>(brep["faces"].size()));
    EXPECT_EQ(std::stoi(row[3]), static_cast<int>(brep["edges"].size()));
    EXPECT_EQ(std::stoi(row[4]), static_cast<int>(brep["vertices"].size()));
  }
}

TEST(CliBatch, ParallelAndShardedRunsWriteTheSameFiles) {
  TempDir dir;
  MakeInputs(dir);
  const std::string in = Quote(dir / "in");
  ASSERT_EQ(RunCli("batch " + in + " -o " + Quote(dir / "serial") +
                   " --formats ply,json -j 1")
                .status,
            0);
  ASSERT_EQ(RunCli("batch " + in + " -o " + Quote(dir / "parallel") +
                   " --formats ply,json -j 3")
                .status,
            0);
  for (int k = 0; k < 3; ++k) {
    const auto shard =
        RunCli("batch " + in + " -o " + Quote(dir / "shards") +
               " --formats ply,json -j 2 --shard " + std::to_string(k) + "/3");
    ASSERT_EQ(shard.status, 0) << shard.output;
    EXPECT_TRUE(fs::exists(
        dir / ("shards/summary." + std::to_string(k) + "-of-3.csv")));
  }
  const auto serial = Outputs(dir / "serial");
  EXPECT_EQ(serial.size(), 8u);
  EXPECT_TRUE(serial == Outputs(dir / "parallel"));
  EXPECT_TRUE(serial == Outputs(dir / "shards"));
  // 4 inputs in 3 shards: 2, 1 and 1 rows.
  EXPECT_EQ(CsvRows(ReadText(dir / "shards/summary.0-of-3.csv")).size(), 3u);
  EXPECT_EQ(CsvRows(ReadText(dir / "shards/summary.2-of-3.csv")).size(), 2u);
}

TEST(CliBatch, AFailedImageIsReportedAndTheRestGoOn) {
  TempDir dir;
  MakeInputs(dir);
  WriteText(dir / "in/sub/broken.depth.png", "not a PNG");
  fs::copy_file(dir / "in/pyramid.camera.json",
                dir / "in/sub/broken.camera.json");
  const auto run = RunCli("batch " + Quote(dir / "in") + " -o " +
                          Quote(dir / "out") + " -j 2");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(Has(run.output, "1 of 5 images failed"));
  EXPECT_TRUE(Has(run.output, "bad input: " + dir / "in/sub/broken.depth.png"));
  const auto files = Outputs(dir / "out");
  EXPECT_EQ(files.size(), 8u);  // the four good images' OFF and JSON
  EXPECT_EQ(files.count("sub/broken.off"), 0u);
  const std::string summary = ReadText(dir / "out/summary.csv");
  EXPECT_TRUE(Has(summary, dir / "in/sub/broken.depth.png,bad input,0,0,0,"));
}

TEST(CliBatch, BadArgumentsExitTwoAndMakeNothing) {
  TempDir dir;
  MakeInputs(dir);
  const std::string in = Quote(dir / "in"), out = Quote(dir / "out");
  for (const std::string& args :
       {"batch " + Quote(dir / "nowhere") + " -o " + out,
        "batch " + in + " -o " + out + " --shard 3/3",
        "batch " + in + " -o " + out + " --shard half",
        "batch " + in + " -o " + out + " --formats off,obj",
        "batch " + in + " -o " + out + " -j 0",
        "batch " + Quote(dir / "in/pyramid.depth.png") + " " +
            Quote(dir / "in/pyramid.depth.png") + " -o " + out}) {
    const auto run = RunCli(args);
    EXPECT_EQ(run.status, 2) << args << "\n" << run.output;
    EXPECT_FALSE(run.output.empty()) << args;  // a message
    EXPECT_FALSE(fs::exists(dir / "out")) << args;
  }
}

}  // namespace
}  // namespace rangebrep
