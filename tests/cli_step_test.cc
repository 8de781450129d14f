// STEP from the command line (issue 7): reconstruct's B-rep and solid and
// batch's step format, read back with OpenCASCADE and compared with the
// B-rep's JSON and the solid's mesh.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "rangebrep/io.h"
#include "rangebrep/solid.h"
#include "rangebrep/step.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::DataDir;
using ::rangebrep::testing::Has;
using ::rangebrep::testing::Quote;
using ::rangebrep::testing::ReadText;
using ::rangebrep::testing::RunCli;
using ::rangebrep::testing::TempDir;

class CliStep : public ::testing::TestWithParam<const char*> {};

TEST_P(CliStep, BRepAndSolidReadBackWithTheirCountsAndVolume) {
  TempDir dir;
  const std::string prefix = dir / GetParam();
  ASSERT_EQ(
      RunCli("synth " + Quote(DataDir() + "/" + GetParam() + ".scene.json") +
             " -o " + Quote(prefix))
          .status,
      0);
  const std::string depth = Quote(prefix + ".depth.png");
  if (!StepAvailable()) {
    const auto refused =
        RunCli("reconstruct " + depth + " -o " + Quote(dir / "x.step"));
    EXPECT_EQ(refused.status, 2) << refused.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.step"));
    EXPECT_TRUE(Has(refused.output, "STEP is not available"));
    GTEST_SKIP() << "built without OpenCASCADE: STEP is not available";
  }
  const auto step = RunCli(
      "reconstruct " + depth + " -o " + Quote(dir / "brep.step") + " --json " +
      Quote(dir / "brep.json") + " --solid " + Quote(dir / "solid.step"));
  ASSERT_EQ(step.status, 0) << step.output;
  const auto off =
      RunCli("reconstruct " + depth + " -o " + Quote(dir / "brep.off") +
             " --solid " + Quote(dir / "solid.off"));
  ASSERT_EQ(off.status, 0) << off.output;

  // The B-rep: its faces, edges and vertices, an open shell.
  const auto brep = nlohmann::json::parse(ReadText(dir / "brep.json"));
  const StepContents faces = ReadStepContents(dir / "brep.step");
  EXPECT_EQ(faces.faces, static_cast<int>(brep["faces"].size()));
  EXPECT_EQ(faces.edges, static_cast<int>(brep["edges"].size()));
  EXPECT_EQ(faces.vertices, static_cast<int>(brep["vertices"].size()));
  EXPECT_EQ(faces.solids, 0);
  EXPECT_TRUE(faces.valid);

  // The solid: closed, valid, the mesh's polygons as faces, its volume.
  const PolygonMesh mesh = ReadMesh(dir / "solid.off");
  const StepContents solid = ReadStepContents(dir / "solid.step");
  EXPECT_EQ(solid.faces, static_cast<int>(mesh.faces.size()));
  EXPECT_EQ(solid.vertices, static_cast<int>(mesh.vertices.size()));
  EXPECT_GE(solid.solids, 1);
  EXPECT_EQ(solid.closed_shells, solid.shells);
  EXPECT_TRUE(solid.valid);
  const double volume = ScoreSolid(mesh, mesh).volume;
  EXPECT_NEAR(solid.volume, volume, 1e-9 * volume);
}

INSTANTIATE_TEST_SUITE_P(Scenes, CliStep,
                         ::testing::Values("box_clean", "L_prism", "stairs"));

TEST(CliStepBatch, StepFormatWritesOneFilePerImage) {
  TempDir dir;
  std::filesystem::create_directories(dir / "in");
  for (const char* scene : {"box_clean", "pyramid"}) {
    ASSERT_EQ(RunCli("synth " + Quote(DataDir() + "/" + scene + ".scene.json") +
                     " -o " + Quote(dir / ("in/" + std::string(scene))))
                  .status,
              0);
  }
  const auto run = RunCli("batch " + Quote(dir / "in") + " -o " +
                          Quote(dir / "out") + " --formats json,step");
  if (!StepAvailable()) {
    EXPECT_EQ(run.status, 2) << run.output;
    EXPECT_TRUE(Has(run.output, "STEP is not available"));
    GTEST_SKIP() << "built without OpenCASCADE: STEP is not available";
  }
  ASSERT_EQ(run.status, 0) << run.output;
  for (const char* scene : {"box_clean", "pyramid"}) {
    const auto brep = nlohmann::json::parse(
        ReadText(dir / ("out/" + std::string(scene) + ".json")));
    const StepContents step =
        ReadStepContents(dir / ("out/" + std::string(scene) + ".step"));
    EXPECT_EQ(step.faces, static_cast<int>(brep["faces"].size())) << scene;
    EXPECT_TRUE(step.valid) << scene;
    EXPECT_TRUE(Has(ReadText(dir / ("out/" + std::string(scene) + ".step")),
                    "FILE_NAME('" + std::string(scene) + "'"));
  }
}

}  // namespace
}  // namespace rangebrep
