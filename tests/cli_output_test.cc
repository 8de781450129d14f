// Output files (issue 6): the same input gives the same bytes run after
// run, and a run killed while it writes leaves each output file either as
// it was or complete, never partial.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::DataDir;
using ::rangebrep::testing::Quote;
using ::rangebrep::testing::ReadText;
using ::rangebrep::testing::RunCli;
using ::rangebrep::testing::SharedDir;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

// The bytes of every file in the folder, by name.
std::map<std::string, std::string> Files(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      out[std::filesystem::relative(entry.path(), dir).string()] =
          ReadText(entry.path().string());
    }
  }
  return out;
}

TEST(Determinism, ReconstructGivesTheSameBytesEveryRun) {
  TempDir dir;
  const std::string prefix = dir / "demo";
  ASSERT_EQ(RunCli("synth " + Quote(DataDir() + "/demo.scene.json") + " -o " +
                   Quote(prefix))
                .status,
            0);
  std::vector<std::map<std::string, std::string>> runs;
  for (int run = 0; run < 2; ++run) {
    const std::string out = dir / ("run" + std::to_string(run));
    std::filesystem::create_directory(out);
    const auto result =
        RunCli("reconstruct " + Quote(prefix + ".depth.png") + " -o " +
               Quote(out + "/b.off") + " --json " + Quote(out + "/b.json") +
               " --labels " + Quote(out + "/b.png") + " --solid " +
               Quote(out + "/s.ply") + " --nef " + Quote(out + "/s.nef3") +
               " --debug " + Quote(out + "/debug"));
    ASSERT_EQ(result.status, 0) << result.output;
    runs.push_back(Files(out));
  }
  EXPECT_GE(runs[0].size(), 6u);
  EXPECT_TRUE(runs[0] == runs[1]);
  for (const auto& [name, bytes] : runs[0]) {
    EXPECT_EQ(bytes, runs[1][name]) << name;
  }
}

TEST(Determinism, FuseGivesTheSameBytesEveryRun) {
  const std::string shared = SharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is absent: fusing skipped";
  TempDir dir;
  std::vector<std::map<std::string, std::string>> runs;
  for (int run = 0; run < 2; ++run) {
    const std::string out = dir / ("run" + std::to_string(run));
    std::filesystem::create_directory(out);
    const auto result =
        RunCli("fuse " + Quote(shared + "/multiview/mv_L.poses.json") + " -o " +
               Quote(out + "/l.off") + " --json " + Quote(out + "/l.json") +
               " --nef " + Quote(out + "/l.nef3"));
    ASSERT_EQ(result.status, 0) << result.output;
    runs.push_back(Files(out));
  }
  ASSERT_EQ(runs[0].size(), 3u);
  // The JSON's timings differ from run to run; everything else may not.
  for (auto& run : runs) {
    nlohmann::json json = nlohmann::json::parse(run["l.json"]);
    for (auto& view : json["views"]) view.erase("milliseconds");
    run["l.json"] = json.dump();
  }
  EXPECT_TRUE(runs[0] == runs[1]);
}

// synth of a large image (2400 x 1800: an 8.6 MB depth image), killed at
// several points of its run: each of its outputs is still the file that
// was there before, or the complete new one.
TEST(AtomicOutput, KilledWhileWritingLeavesOldOrCompleteFiles) {
  TempDir dir;
  nlohmann::json scene =
      nlohmann::json::parse(ReadText(DataDir() + "/demo.scene.json"));
  scene["camera"]["width"] = 2400;
  scene["camera"]["height"] = 1800;
  scene["camera"]["cx"] = 1199.5;
  scene["camera"]["cy"] = 899.5;
  scene["camera"]["fx"] = scene["camera"]["fy"] = 1968.75;
  const std::string scene_path = dir / "big.scene.json";
  WriteText(scene_path, scene.dump());
  const std::vector<std::string> suffixes = {
      ".depth.png", ".labels.png", ".camera.json", ".gt.json", ".gt.off"};
  // The complete outputs, and how long a run takes.
  const std::string reference = dir / "ref";
  const auto start = std::chrono::steady_clock::now();
  const auto full =
      RunCli("synth " + Quote(scene_path) + " -o " + Quote(reference));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  ASSERT_EQ(full.status, 0) << full.output;
  std::map<std::string, std::string> complete;
  for (const std::string& suffix : suffixes) {
    complete[suffix] = ReadText(reference + suffix);
  }
  int killed = 0;
  for (int k = 1; k <= 6; ++k) {
    const std::string prefix = dir / ("k" + std::to_string(k));
    for (const std::string& suffix : suffixes) {
      WriteText(prefix + suffix, "old");
    }
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      execl(RANGEBREP_CLI, RANGEBREP_CLI, "synth", scene_path.c_str(), "-o",
            prefix.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(
        std::chrono::duration<double>(seconds * k / 7.0));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    killed += WIFSIGNALED(status);
    for (const std::string& suffix : suffixes) {
      const std::string bytes = ReadText(prefix + suffix);
      EXPECT_TRUE(bytes == "old" || bytes == complete[suffix])
          << prefix + suffix << ": " << bytes.size() << " bytes";
    }
  }
  EXPECT_GE(killed, 3);  // most runs were killed before they ended
}

}  // namespace
}  // namespace rangebrep
