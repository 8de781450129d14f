// The installed C++ package (issue 7): `cmake --install` of this build into
// a fresh prefix, then tests/package/, a project outside the tree, found
// with find_package(rangebrep), built and run against it.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::Has;
using ::rangebrep::testing::TempDir;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// Runs a shell command; its exit status and output.
::rangebrep::testing::CommandResult Shell(const std::string& command) {
  ::rangebrep::testing::CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) {
    result.output.append(buffer, n);
  }
  const int status = pclose(pipe);
  if (WIFEXITED(status)) result.status = WEXITSTATUS(status);
  return result;
}

TEST(Package, AnOutsideProjectBuildsAgainstTheInstalledPackage) {
  TempDir dir;
  const std::string cmake = Quote(RANGEBREP_CMAKE_COMMAND);
  const std::string prefix = dir / "prefix";
  const auto install =
      Shell(cmake + " --install " + Quote(RANGEBREP_BINARY_DIR) + " --prefix " +
            Quote(prefix));
  ASSERT_EQ(install.status, 0) << install.output;
  for (const char* file :
       {"include/rangebrep/reconstruction.h", "include/rangebrep/batch.h",
        "lib/cmake/rangebrep/rangebrepConfig.cmake", "bin/rangebrep",
        "share/man/man1/rangebrep.1"}) {
    EXPECT_TRUE(std::filesystem::exists(prefix + "/" + file)) << file;
  }
  // The public headers include no CGAL (and nothing from src/).
  const auto cgal = Shell("grep -l '#include [<\"]\\(CGAL\\|geom/\\|cli/\\)' " +
                          Quote(prefix + "/include/rangebrep") + "/*.h");
  EXPECT_NE(cgal.status, 0) << cgal.output;

  const std::string build = dir / "consumer";
  const auto configure =
      Shell(cmake + " -S " + Quote(RANGEBREP_SOURCE_DIR "/tests/package") +
            " -B " + Quote(build) + " -DCMAKE_BUILD_TYPE=Release" +
            " -DCMAKE_PREFIX_PATH=" + Quote(prefix) +
            " -DCMAKE_EXE_LINKER_FLAGS=" + Quote(RANGEBREP_CONSUMER_FLAGS) +
            " -DCMAKE_CXX_FLAGS=" + Quote(RANGEBREP_CONSUMER_FLAGS));
  ASSERT_EQ(configure.status, 0) << configure.output;
  const auto compile = Shell(cmake + " --build " + Quote(build));
  ASSERT_EQ(compile.status, 0) << compile.output;
  const auto run = Shell(Quote(build + "/consumer"));
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_TRUE(Has(run.output, "faces 2 edges 7 vertices 6"));
}

}  // namespace
}  // namespace rangebrep
