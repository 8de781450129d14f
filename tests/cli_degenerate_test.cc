// Degenerate geometry and hard inputs through the whole pipeline (issue 6):
// each case ends with exit status 0 and a valid B-rep (possibly empty; the
// command checks its mesh before writing, and exits 1 if that fails), or
// with exit status 1 and a message; never a crash, and never an output
// file beside a failure.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "grid_fixture.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/solid.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::Quote;
using ::rangebrep::testing::ReadText;
using ::rangebrep::testing::RunCli;
using ::rangebrep::testing::TempDir;
using Json = nlohmann::json;

// An orthographic camera, 256 x 256 pixels of 0.6, looking at the origin
// from `eye` (z up).
Json CameraLookingFrom(const std::vector<double>& eye) {
  return {
      {"model", "orthographic"},
      {"width", 256},
      {"height", 256},
      {"pixel_size", 0.6},
      {"depth_scale", 0.05},
      {"look_at", {{"eye", eye}, {"target", {0, 0, 0}}, {"up", {0, 0, 1}}}}};
}

const std::vector<double> kFortyDegrees = {0, -459.63, 385.67};

// The floor: a slab wider than any view, its top at z = 0.
Json Floor() {
  return {{"name", "floor"},
          {"type", "box"},
          {"size", {600, 600, 10}},
          {"pose", {{"translate", {0, 0, -5}}}}};
}

Json Box(const std::vector<double>& size, const std::vector<double>& at) {
  return {{"name", "box"},
          {"type", "box"},
          {"size", size},
          {"pose", {{"translate", at}}}};
}

// A prism of the polygon (x, z) laid on its side, 60 deep along y.
Json Lying(const std::string& name, const Json& polygon) {
  return {{"name", name},
          {"type", "prism"},
          {"polygon", polygon},
          {"height", 60},
          {"pose", {{"rotate", {{{"x", 90}}}}, {"translate", {0, 30, 0}}}}};
}

struct Outcome {
  int status = -1;
  std::string output;
  int faces = -1;  // of the B-rep, when written
};

// Reconstructs PREFIX.depth.png (B-rep and the view's solid); checks that a
// failure wrote nothing and that a success wrote a B-rep.
Outcome Reconstruct(const TempDir& dir, const std::string& prefix) {
  const std::string off = prefix + ".off", json = prefix + ".json",
                    solid = prefix + ".solid.off";
  const auto result = RunCli("reconstruct " + Quote(prefix + ".depth.png") +
                             " -o " + Quote(off) + " --json " + Quote(json) +
                             " --solid " + Quote(solid));
  Outcome out{result.status, result.output};
  std::printf("%s: exit %d\n%s", prefix.c_str(), out.status,
              out.output.c_str());
  EXPECT_TRUE(out.status == 0 || out.status == 1) << out.output;
  if (out.status == 0) {
    EXPECT_TRUE(std::filesystem::exists(off)) << out.output;
    out.faces = static_cast<int>(Json::parse(ReadText(json))["faces"].size());
    // The view's solid: closed and outward (exact volumes).
    const SolidScore score = ScoreSolid(ReadMesh(solid), ReadMesh(solid));
    EXPECT_TRUE(score.closed) << solid;
    EXPECT_GT(score.volume, 0.0) << solid;
  } else {
    EXPECT_NE(out.output.find("rangebrep:"), std::string::npos) << out.output;
    EXPECT_FALSE(std::filesystem::exists(off));
    EXPECT_FALSE(std::filesystem::exists(json));
    EXPECT_FALSE(std::filesystem::exists(solid));
  }
  // Never a temporary file left behind.
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos)
        << entry.path();
  }
  return out;
}

// Renders the scene (objects, camera, noise 0.15) and reconstructs it.
Outcome SceneCase(const std::string& name, const Json& objects,
                  const std::vector<double>& eye = kFortyDegrees) {
  TempDir dir;
  const Json scene = {{"camera", CameraLookingFrom(eye)},
                      {"objects", objects},
                      {"noise", {{"sigma", 0.15}}},
                      {"seed", 7}};
  const std::string scene_path = dir / (name + ".scene.json");
  ::rangebrep::testing::WriteText(scene_path, scene.dump(1));
  const std::string prefix = dir / name;
  const auto synth =
      RunCli("synth " + Quote(scene_path) + " -o " + Quote(prefix));
  EXPECT_EQ(synth.status, 0) << synth.output;
  return Reconstruct(dir, prefix);
}

// A depth image of raw values (0: no measurement) with an orthographic
// camera, and its reconstruction.
Outcome RawCase(const std::string& name, int width, int height,
                const std::vector<uint16_t>& raw) {
  TempDir dir;
  const std::string prefix = dir / name;
  WritePng16(prefix + ".depth.png", width, height, raw);
  const ::rangebrep::Camera camera =
      ::rangebrep::testing::OrthoCamera(width, height, 0.6, 0.05);
  WriteCameraJson(prefix + ".camera.json", camera);
  return Reconstruct(dir, prefix);
}

TEST(Degenerate, OnePlaneOnly) {
  const Outcome out = SceneCase("one_plane", Json::array({Floor()}));
  EXPECT_EQ(out.status, 0) << out.output;
  EXPECT_EQ(out.faces, 1);
}

TEST(Degenerate, TwoParallelPlanesSeparatedByAJump) {
  // Straight down: the box's top and the floor, its sides unseen.
  const Outcome out = SceneCase(
      "parallel", {Floor(), Box({60, 50, 40}, {0, 0, 20})}, {0.01, 0, 600});
  EXPECT_EQ(out.status, 0) << out.output;
  EXPECT_EQ(out.faces, 2);
}

TEST(Degenerate, ThreePlanesMeetingAlongOneLine) {
  // Two wedges whose slopes reach the floor along the same line x = 0.
  const Outcome out = SceneCase(
      "three_on_a_line", {Floor(), Lying("a", {{0, 0}, {50, 0}, {50, 15}}),
                          Lying("b", {{0, 0}, {-50, 20}, {-50, 0}})});
  EXPECT_EQ(out.status, 0) << out.output;
  EXPECT_GE(out.faces, 3);
}

TEST(Degenerate, AdjacentPlanesOneDegreeApart) {
  const double ridge = 20 + 50 * std::tan(M_PI / 180.0);
  const Outcome out = SceneCase(
      "one_degree",
      {Floor(),
       Lying("roof", {{-50, 0}, {50, 0}, {50, 20}, {0, ridge}, {-50, 20}})});
  EXPECT_EQ(out.status, 0) << out.output;
  EXPECT_GE(out.faces, 3);
}

TEST(Degenerate, PlanesMeetingFarOutsideTheImage) {
  // A board 0.3 degree off level above the floor: their planes meet some
  // 1900 units away.
  Json board = Box({80, 60, 4}, {0, 0, 10});
  board["pose"]["rotate"] = {{{"y", 0.3}}};
  const Outcome out = SceneCase("far_line", {Floor(), board});
  EXPECT_EQ(out.status, 0) << out.output;
  EXPECT_GE(out.faces, 3);
}

TEST(Degenerate, FaceSeenAlmostEdgeOn) {
  // Seen from 5 degrees above the floor: the box's top at 85 degrees.
  const Outcome out = SceneCase(
      "edge_on", {Floor(), Box({60, 50, 40}, {0, 0, 20})}, {0, -597.7, 52.3});
  EXPECT_EQ(out.status, 0) << out.output;
  EXPECT_GE(out.faces, 2);
}

TEST(Degenerate, FacesOfTwentyPixels) {
  const Outcome out =
      SceneCase("small", {Floor(), Box({3.5, 3.5, 3.5}, {0, 0, 1.75})});
  EXPECT_EQ(out.status, 0) << out.output;
  EXPECT_GE(out.faces, 1);
}

TEST(Degenerate, ObjectCutByTheImageBorder) {
  const Outcome out =
      SceneCase("border", {Floor(), Box({80, 60, 50}, {70, 0, 25})});
  EXPECT_EQ(out.status, 0) << out.output;
  EXPECT_GE(out.faces, 3);
}

TEST(Degenerate, PureNoise) {
  std::mt19937 random(3);
  std::uniform_int_distribution<int> any(1, 65535);
  std::vector<uint16_t> raw(64 * 64);
  for (uint16_t& r : raw) r = static_cast<uint16_t>(any(random));
  const Outcome out = RawCase("noise", 64, 64, raw);
  EXPECT_EQ(out.status, 1);
  EXPECT_NE(out.output.find("no planar face found"), std::string::npos);
}

// Nothing measured: nothing to reconstruct (exit 1, naming the file).
TEST(Degenerate, AllPixelsInvalid) {
  const Outcome out =
      RawCase("invalid", 64, 64, std::vector<uint16_t>(64 * 64, 0));
  EXPECT_EQ(out.status, 1);
  EXPECT_NE(out.output.find("invalid.depth.png: no usable pixel"),
            std::string::npos)
      << out.output;
}

TEST(Degenerate, OnePixel) {
  const Outcome out = RawCase("one_pixel", 1, 1, {1000});
  EXPECT_EQ(out.status, 1);
  EXPECT_NE(out.output.find("no planar face found"), std::string::npos);
}

// An image larger than --max-pixels is refused from its header: exit 2,
// naming the file, nothing written.
TEST(Limits, ImageOverMaxPixelsIsRefused) {
  TempDir dir;
  const std::string prefix = dir / "big";
  ASSERT_EQ(
      RunCli("synth " +
             Quote(::rangebrep::testing::DataDir() + "/box_clean.scene.json") +
             " -o " + Quote(prefix))
          .status,
      0);
  const auto refused =
      RunCli("reconstruct " + Quote(prefix + ".depth.png") + " -o " +
             Quote(dir / "b.off") + " --max-pixels 65535");
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("big.depth.png"), std::string::npos)
      << refused.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "b.off"));
  const auto taken =
      RunCli("reconstruct " + Quote(prefix + ".depth.png") + " -o " +
             Quote(dir / "b.off") + " --max-pixels 65536");
  EXPECT_EQ(taken.status, 0) << taken.output;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// Memory grows with the pixels and no faster: a 1600x1200 image of the demo
// scene is reconstructed in at most 200 bytes a pixel and 64 MB (measured
// 142 bytes a pixel from 1.7 to 36 megapixels; README, "Large images").
TEST(Limits, PeakMemoryPerPixelIsBounded) {
  if (kAddressSanitizer) {
    GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine make "
                    "the peak meaningless; measured in the normal build";
  }
  TempDir dir;
  Json scene = Json::parse(
      ReadText(::rangebrep::testing::DataDir() + "/demo.scene.json"));
  Json& camera = scene["camera"];
  const int width = 1600, height = 1200;
  const double s = width / camera["width"].get<double>();
  camera["width"] = width;
  camera["height"] = height;
  camera["cx"] = (width - 1) / 2.0;
  camera["cy"] = (height - 1) / 2.0;
  camera["fx"] = camera["fx"].get<double>() * s;
  camera["fy"] = camera["fy"].get<double>() * s;
  const std::string scene_path = dir / "large.scene.json";
  ::rangebrep::testing::WriteText(scene_path, scene.dump(1));
  const std::string prefix = dir / "large";
  ASSERT_EQ(
      RunCli("synth " + Quote(scene_path) + " -o " + Quote(prefix)).status, 0);
  const std::string depth = prefix + ".depth.png", off = dir / "large.off";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(RANGEBREP_CLI, RANGEBREP_CLI, "reconstruct", depth.c_str(), "-o",
          off.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  ASSERT_EQ(wait4(pid, &status, 0, &usage), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  const double peak_bytes = usage.ru_maxrss * 1024.0;
  const double pixels = static_cast<double>(width) * height;
  std::printf("peak %.0f MB, %.0f bytes a pixel\n", peak_bytes / (1 << 20),
              peak_bytes / pixels);
  EXPECT_LE(peak_bytes, 200 * pixels + 64.0 * (1 << 20));
}

}  // namespace
}  // namespace rangebrep
