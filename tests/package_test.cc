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
using ::rangebrep::testing::Quote;
using ::rangebrep::testing::RunShell;
using ::rangebrep::testing::TempDir;

TEST(Package, AnOutsideProjectBuildsAgainstTheInstalledPackage) {
  TempDir dir;
  const std::string cmake = Quote(RANGEBREP_CMAKE_COMMAND);
  const std::string prefix = dir / "prefix";
  const auto install =
      RunShell(cmake + " --install " + Quote(RANGEBREP_BINARY_DIR) +
               " --prefix " + Quote(prefix));
  ASSERT_EQ(install.status, 0) << install.output;
  for (const char* file :
       {"include/rangebrep/reconstruction.h", "include/rangebrep/batch.h",
        "lib/cmake/rangebrep/rangebrepConfig.cmake", "bin/rangebrep",
        "share/man/man1/rangebrep.1"}) {
    EXPECT_TRUE(std::filesystem::exists(prefix + "/" + file)) << file;
  }
  // The public headers include no CGAL (and nothing from src/).
  const auto cgal =
      RunShell("grep -l '#include [<\"]\\(CGAL\\|geom/\\|cli/\\)' " +
               Quote(prefix + "/include/rangebrep") + "/*.h");
  EXPECT_NE(cgal.status, 0) << cgal.output;

  const std::string build = dir / "consumer";
  const auto configure =
      RunShell(cmake + " -S " + Quote(RANGEBREP_SOURCE_DIR "/tests/package") +
               " -B " + Quote(build) + " -DCMAKE_BUILD_TYPE=Release" +
               " -DCMAKE_PREFIX_PATH=" + Quote(prefix) +
               " -DCMAKE_EXE_LINKER_FLAGS=" + Quote(RANGEBREP_CONSUMER_FLAGS) +
               " -DCMAKE_CXX_FLAGS=" + Quote(RANGEBREP_CONSUMER_FLAGS));
  ASSERT_EQ(configure.status, 0) << configure.output;
  const auto compile = RunShell(cmake + " --build " + Quote(build));
  ASSERT_EQ(compile.status, 0) << compile.output;
  const auto run = RunShell(Quote(build + "/consumer"));
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_TRUE(Has(run.output, "faces 2 edges 7 vertices 6"));
}

}  // namespace
}  // namespace rangebrep
