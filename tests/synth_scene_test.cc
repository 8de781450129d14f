// Scene files: parsing, refusal of bad scenes, the bundled data/ scenes and
// the written file set.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/synth.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::DataDir;
using ::rangebrep::testing::ReadText;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

const char kCamera[] =
    R"("camera": {"model": "orthographic", "width": 64, "height": 48,
                  "pixel_size": 1.0, "depth_scale": 0.1})";
const char kBox[] =
    R"({"name": "b", "type": "box", "size": [20, 20, 20],
        "pose": {"translate": [0, 0, 100]}})";

std::string SceneText(const std::string& objects,
                      const std::string& extra = "") {
  return std::string("{") + kCamera + ", \"objects\": [" + objects + "]" +
         extra + "}";
}

TEST(SynthScene, ReadsCameraPoseObjectsNoiseAndMask) {
  const Scene s = SceneFromJsonText(
      R"({"camera": {"model": "pinhole", "width": 320, "height": 240,
                     "fx": 300, "fy": 310, "depth_scale": 1,
                     "depth_offset": 50,
                     "look_at": {"eye": [0, -500, 0], "target": [0, 0, 0],
                                 "up": [0, 0, 1]}},
          "objects": [{"name": "b", "type": "box", "size": [10, 20, 30],
                       "pose": {"rotate": [{"z": 90}], "translate": [1, 2, 3]}},
                      {"name": "h", "type": "hull", "points":
                       [[0,0,0],[10,0,0],[0,10,0],[0,0,10]]}],
          "noise": {"sigma": 0.5, "dropout": 0.01},
          "seed": 42,
          "mask": {"type": "objects", "dilate": 3, "names": ["h"]}})",
      "x.scene.json");
  EXPECT_TRUE(s.camera.IsPinhole());
  EXPECT_EQ(s.camera.cx, 159.5);  // default (width - 1) / 2
  EXPECT_EQ(s.camera.fy, 310);
  EXPECT_EQ(s.camera.depth_offset, 50);
  // Looking along +y with z up: camera x = world x, camera y = world -z.
  EXPECT_NEAR((s.camera_rotation.col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 0,
              1e-12);
  EXPECT_NEAR((s.camera_rotation.col(1) - Eigen::Vector3d(0, 0, -1)).norm(), 0,
              1e-12);
  EXPECT_EQ(s.camera_position, Eigen::Vector3d(0, -500, 0));
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].name, "b");
  // Box vertex 0 (-5, -10, -15) turned 90 degrees about z: (10, -5, -15).
  EXPECT_NEAR((s.objects[0].vertices[0] - Eigen::Vector3d(11, -3, -12)).norm(),
              0, 1e-12);
  EXPECT_EQ(s.objects[1].faces.size(), 4u);
  EXPECT_EQ(s.noise.sigma, 0.5);
  EXPECT_EQ(s.noise.dropout, 0.01);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.mask.kind, SceneMask::Kind::kObjects);
  EXPECT_EQ(s.mask.dilate, 3);
  EXPECT_EQ(s.mask.names, std::vector<std::string>{"h"});
}

TEST(SynthScene, ExplicitPoseAndOffFile) {
  TempDir dir;
  WriteText(dir / "tet.off",
            "OFF\n4 4 0\n0 0 0\n10 0 0\n0 10 0\n0 0 10\n"
            "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  const std::string path = dir / "s.scene.json";
  WriteText(path, std::string("{") + kCamera +
                      R"(, "objects": [{"name": "t", "type": "off",
                       "file": "tet.off", "pose": {"translate": [0, 0, 50]}}]})");
  Scene s = ReadSceneJson(path);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].faces.size(), 4u);
  EXPECT_EQ(s.objects[0].vertices[3], Eigen::Vector3d(0, 0, 60));
  const SynthResult r = RenderScene(s);
  EXPECT_FALSE(r.face_labels.empty());
}

struct BadScene {
  std::string text;
  std::string problem;  // part of the message
};

TEST(SynthScene, BadScenesAreRefusedNamingTheFile) {
  const std::vector<BadScene> cases = {
      {"{\"camera\": ", "not valid JSON"},
      {"[1, 2]", "expected an object"},
      {"{\"objects\": []}", "camera: missing"},
      {std::string("{") + kCamera + "}", "objects: missing"},
      {SceneText(""), "at least 1"},
      {R"({"camera": {"model": "fisheye", "width": 4, "height": 4,
           "depth_scale": 1}, "objects": [)" +
           std::string(kBox) + "]}",
       "camera.model"},
      {R"({"camera": {"model": "orthographic", "width": "64", "height": 4,
           "pixel_size": 1, "depth_scale": 1}, "objects": [)" +
           std::string(kBox) + "]}",
       "camera.width: expected an integer"},
      {R"({"camera": {"model": "orthographic", "width": 64, "height": 4,
           "pixel_size": -1, "depth_scale": 1}, "objects": [)" +
           std::string(kBox) + "]}",
       "pixel_size"},
      // 2^36 + 1 by 2^28: the product would overflow 64 bits.
      {R"({"camera": {"model": "orthographic", "width": 68719476737,
           "height": 268435456, "pixel_size": 1, "depth_scale": 1},
           "objects": [)" +
           std::string(kBox) + "]}",
       "at most 32767"},
      {R"({"camera": {"model": "orthographic", "width": 64, "height": 4,
           "pixel_size": 1e999, "depth_scale": 1}, "objects": [)" +
           std::string(kBox) + "]}",
       "overflow"},
      {SceneText(R"({"name": "b", "type": "box", "size": [20, 20]})"),
       "size: expected an array of 3 numbers"},
      {SceneText(R"({"name": "b", "type": "box", "size": [20, 0, 20]})"),
       "positive"},
      {SceneText(R"({"type": "box", "size": [1, 1, 1]})"), "name: missing"},
      {SceneText(R"({"name": "b", "type": "sphere"})"), "type"},
      {SceneText(R"({"name": "b", "type": "box", "sise": [1, 1, 1]})"),
       "unknown key"},
      {SceneText(R"({"name": "p", "type": "prism", "height": 5,
                    "polygon": [[0, 0], [1, 1], [2, 2]]})"),
       "zero area"},
      {SceneText(R"({"name": "p", "type": "prism", "height": 5,
                    "polygon": [[0, 0], [4, 4], [4, 0], [0, 2]]})"),
       "intersects itself"},
      {SceneText(R"({"name": "e", "type": "extrusion", "height": 5,
                    "polygon": [[0, 0], [9, 0], [9, 9], [0, 9]],
                    "holes": [[[1, 1], [20, 1], [20, 2]]]})"),
       "not inside"},
      {SceneText(R"({"name": "h", "type": "hull",
                    "points": [[0,0,0],[1,0,0],[0,1,0],[1,1,0]]})"),
       "coplanar"},
      {SceneText(R"({"name": "o", "type": "off", "file": "missing.off"})"),
       "missing.off"},
      {SceneText(R"({"name": "b", "type": "box", "size": [1, 1, 1],
                    "pose": {"rotate": [{"w": 30}]}})"),
       "axis"},
      {SceneText(R"({"name": "b", "type": "box", "size": [1, 1, 1],
                    "pose": {"R": [[1, 0, 0], [0, 2, 0], [0, 0, 1]]}})"),
       "rotation"},
      {SceneText(kBox, R"(, "noise": {"dropout": 1.5})"), "noise.dropout"},
      {SceneText(kBox, R"(, "noise": {"sigma": -1})"), "noise.sigma"},
      {SceneText(kBox, R"(, "seed": -3)"), "seed"},
      {SceneText(kBox, R"(, "seed": 1.5)"), "seed"},
      {SceneText(kBox, R"(, "mask": {"type": "objects", "names": ["x"]})"),
       "no object is called 'x'"},
      {SceneText(kBox, R"(, "mask": {"type": "rect", "rect": [10, 10, 5, 5]})"),
       "mask.rect"},
      {SceneText(R"({"name": "b", "type": "box", "size": [20, 20, 20],
                    "pose": {"translate": [0, 0, -100]}})"),
       "behind the camera"},
      {R"({"camera": {"model": "pinhole", "width": 64, "height": 48,
           "fx": 50, "fy": 50, "depth_scale": 1,
           "look_at": {"eye": [0, 0, 0], "target": [0, 0, 1],
                       "up": [0, 0, 1]}}, "objects": [)" +
           std::string(kBox) + "]}",
       "parallel"},
      {R"({"camera": {"model": "pinhole", "width": 64, "height": 48,
           "fx": 50, "fy": 50, "depth_scale": 1,
           "look_at": {"eye": [0, 0, 0], "target": [0, 0, -1],
                       "up": [0, 1, 0]}}, "objects": [)" +
           std::string(kBox) + "]}",
       "behind the camera"},
  };
  TempDir dir;
  for (size_t k = 0; k < cases.size(); ++k) {
    const std::string path = dir / ("bad" + std::to_string(k) + ".scene.json");
    WriteText(path, cases[k].text);
    try {
      ReadSceneJson(path);
      ADD_FAILURE() << "case " << k << " accepted: " << cases[k].text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path) << k;
      EXPECT_NE(std::string(e.what()).find(cases[k].problem), std::string::npos)
          << "case " << k << ": " << e.what();
    }
  }
  EXPECT_THROW(ReadSceneJson(dir / "absent.scene.json"), InputError);
}

TEST(SynthScene, EveryBundledSceneRenders) {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(DataDir())) {
    const std::string path = entry.path().string();
    if (path.size() < 11 || path.substr(path.size() - 11) != ".scene.json") {
      continue;
    }
    ++scenes;
    SCOPED_TRACE(path);
    const Scene scene = ReadSceneJson(path);
    const SynthResult r = RenderScene(scene);
    EXPECT_GE(r.face_labels.size(), 2u);
    EXPECT_GE(r.visible_corners.size(), 3u);
    for (const FaceLabel& l : r.face_labels) EXPECT_GT(l.pixels, 0);
    EXPECT_FALSE(GroundTruthJsonText(r).empty());
  }
  EXPECT_GE(scenes, 12);
}

TEST(SynthScene, WritesTheFileSetThatReadsBack) {
  TempDir dir;
  const Scene scene = ReadSceneJson(DataDir() + "/frame_hole.scene.json");
  const SynthResult r = RenderScene(scene);
  const std::string prefix = dir / "sub/frame";
  WriteSynthResult(prefix, r);
  const Camera camera = ReadCameraJson(prefix + ".camera.json");
  EXPECT_EQ(camera.width, r.width);
  EXPECT_EQ(camera.pixel_size, r.camera.pixel_size);
  const GreyImage depth = ReadGreyImage(prefix + ".depth.png");
  EXPECT_EQ(depth.bits, 16);
  ASSERT_EQ(depth.values.size(), r.depth_raw.size());
  for (size_t i = 0; i < r.depth_raw.size(); ++i) {
    ASSERT_EQ(depth.values[i], r.depth_raw[i]);
  }
  const LabelImage labels = ReadLabelImage(prefix + ".labels.png");
  ASSERT_EQ(labels.labels.size(), r.labels.size());
  for (size_t i = 0; i < r.labels.size(); ++i) {
    ASSERT_EQ(labels.labels[i], r.labels[i]);
  }
  EXPECT_FALSE(std::filesystem::exists(prefix + ".mask.png"));
  const PolygonMesh mesh = ReadMesh(prefix + ".gt.off");
  EXPECT_EQ(mesh.faces.size(), static_cast<size_t>(r.face_count));

  // gt.json: the keys and conventions of the shared scene set.
  const auto gt = nlohmann::ordered_json::parse(ReadText(prefix + ".gt.json"));
  std::vector<std::string> keys;
  for (auto it = gt.begin(); it != gt.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"camera", "noise", "objects",
                                            "labels", "visible_corners"}));
  EXPECT_EQ(gt["noise"], nlohmann::ordered_json::parse(R"({"sigma": 0.15})"));
  EXPECT_EQ(gt["objects"][0]["name"], "frame");
  EXPECT_EQ(gt["objects"][0]["holes"].size(), 2u);  // both caps
  EXPECT_EQ(gt["objects"][0]["holes"][0][0], 0);
  EXPECT_FALSE(gt["objects"][1].contains("holes"));
  const auto& label = gt["labels"][0];
  std::vector<std::string> label_keys;
  for (auto it = label.begin(); it != label.end(); ++it) {
    label_keys.push_back(it.key());
  }
  EXPECT_EQ(label_keys, (std::vector<std::string>{"label", "object", "face",
                                                  "plane", "pixels"}));
  const auto& corner = gt["visible_corners"][0];
  std::vector<std::string> corner_keys;
  for (auto it = corner.begin(); it != corner.end(); ++it) {
    corner_keys.push_back(it.key());
  }
  EXPECT_EQ(corner_keys, (std::vector<std::string>{"xyz", "labels", "uv"}));
}

TEST(SynthScene, MaskFileWrittenWhenAsked) {
  TempDir dir;
  const SynthResult r =
      RenderScene(ReadSceneJson(DataDir() + "/thesis_box.scene.json"));
  WriteSynthResult(dir / "t", r);
  const GreyImage mask = ReadGreyImage(dir / "t.mask.png");
  EXPECT_EQ(mask.bits, 8);
  ASSERT_EQ(mask.values.size(), r.labels.size());
  // dilate 0: the mask is exactly the object's pixels.
  for (size_t i = 0; i < r.labels.size(); ++i) {
    ASSERT_EQ(mask.values[i], r.labels[i] ? 255 : 0);
  }
  // A scene without a mask written to the same prefix removes the old one,
  // which would otherwise be read as this scene's region of interest.
  WriteSynthResult(
      dir / "t",
      RenderScene(ReadSceneJson(DataDir() + "/box_clean.scene.json")));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.mask.png"));
}

TEST(SynthScene, SameSceneSameBytes) {
  TempDir dir;
  const Scene scene = ReadSceneJson(DataDir() + "/demo.scene.json");
  WriteSynthResult(dir / "a", RenderScene(scene));
  WriteSynthResult(dir / "b", RenderScene(scene));
  SynthOptions other;
  other.seed = static_cast<int64_t>(scene.seed) + 1;
  WriteSynthResult(dir / "c", RenderScene(scene, other));
  for (const char* suffix :
       {".depth.png", ".labels.png", ".gt.json", ".gt.off", ".camera.json"}) {
    EXPECT_EQ(ReadText(dir / (std::string("a") + suffix)),
              ReadText(dir / (std::string("b") + suffix)))
        << suffix;
  }
  EXPECT_NE(ReadText(dir / "a.depth.png"), ReadText(dir / "c.depth.png"));
  EXPECT_EQ(ReadText(dir / "a.labels.png"), ReadText(dir / "c.labels.png"));
}

TEST(SynthScene, WriteFailureLeavesNoFiles) {
  TempDir dir;
  const SynthResult r =
      RenderScene(ReadSceneJson(DataDir() + "/box_clean.scene.json"));
  // A folder where the gt.json file should go makes that write fail.
  std::filesystem::create_directories(dir / "x.gt.json");
  EXPECT_THROW(WriteSynthResult(dir / "x", r), std::exception);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.depth.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "x.labels.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "x.camera.json"));
}

}  // namespace
}  // namespace rangebrep
