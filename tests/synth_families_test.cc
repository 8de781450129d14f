// The generated scene families (scene_families.h): valid scene files, the
// crease and face size asked for, the same text for the same seed.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include "rangebrep/scene_families.h"

namespace rangebrep {
namespace {

// The pixels and creases of the object's faces (the floor is the last
// object).
struct ObjectFaces {
  std::vector<int> pixels;
  std::vector<double> crease_deg;
};

ObjectFaces Faces(const SynthResult& result) {
  const std::map<int, double> creases = FaceCreaseAngles(result);
  ObjectFaces out;
  for (const FaceLabel& label : result.face_labels) {
    if (label.pixels <= 0 || label.object != 0) continue;
    out.pixels.push_back(label.pixels);
    out.crease_deg.push_back(creases.at(label.label));
  }
  return out;
}

TEST(SceneFamilies, CreaseScenesHaveTheirCreaseAndFaceSize) {
  for (CreaseShape shape :
       {CreaseShape::kHouse, CreaseShape::kHipRoof, CreaseShape::kChamfer}) {
    for (SweepCamera camera :
         {SweepCamera::kOrthographic, SweepCamera::kPinhole}) {
      CreaseSceneSpec spec;
      spec.shape = shape;
      spec.crease_deg = 4.0;
      spec.face_pixels = 2000;
      spec.camera = camera;
      spec.seed = 7;
      const std::string text = CreaseSceneJson(spec);
      const std::string what =
          std::string(CreaseShapeName(shape)) + " " + SweepCameraName(camera);
      const SynthResult result = RenderScene(SceneFromJsonText(text, what));
      const ObjectFaces faces = Faces(result);
      // The creased faces: the object's faces of the shallowest crease.
      int creased = 0;
      for (size_t f = 0; f < faces.pixels.size(); ++f) {
        if (std::abs(faces.crease_deg[f] - 4.0) > 1e-6) {
          EXPECT_GT(faces.crease_deg[f], 30.0) << what;
          continue;
        }
        ++creased;
        EXPECT_GT(faces.pixels[f], 2000 * 0.6) << what;
        EXPECT_LT(faces.pixels[f], 2000 * 1.5) << what;
      }
      EXPECT_EQ(creased, shape == CreaseShape::kHipRoof ? 4 : 2) << what;
      EXPECT_EQ(CreaseSceneJson(spec), text) << what;
    }
  }
}

TEST(SceneFamilies, CreaseSpecsAreChecked) {
  CreaseSceneSpec spec;
  spec.crease_deg = 0;
  EXPECT_THROW(CreaseSceneJson(spec), std::invalid_argument);
  spec = CreaseSceneSpec();
  spec.face_pixels = 1e6;
  EXPECT_THROW(CreaseSceneJson(spec), std::invalid_argument);
}

// Random scenes: every object kind appears over some seeds, every scene
// renders with its objects in view, and a seed always gives the same text.
TEST(SceneFamilies, RandomScenesRenderAndRepeat) {
  std::set<std::string> kinds;
  for (uint64_t seed = 0; seed < 24; ++seed) {
    for (SweepCamera camera :
         {SweepCamera::kOrthographic, SweepCamera::kPinhole}) {
      RandomSceneSpec spec;
      spec.seed = seed;
      spec.camera = camera;
      const std::string text = RandomSceneJson(spec);
      EXPECT_EQ(RandomSceneJson(spec), text);
      const Scene scene = SceneFromJsonText(text, "random");
      ASSERT_GE(scene.objects.size(), 2u);  // an object and the floor
      EXPECT_EQ(scene.objects.back().name, "floor");
      const SynthResult result = RenderScene(scene);
      int seen = 0;
      for (const FaceLabel& label : result.face_labels) {
        seen += label.pixels > 0 &&
                label.object + 1 < static_cast<int>(scene.objects.size());
      }
      EXPECT_GE(seen, 3) << "seed " << seed;
      for (size_t o = 0; o + 1 < scene.objects.size(); ++o) {
        const Polyhedron& p = scene.objects[o];
        kinds.insert(p.CountHoles() > 0 ? "frame"
                     : p.name.find("_top") != std::string::npos
                         ? "box on box"
                         : std::to_string(p.faces.size()) + " faces");
      }
    }
  }
  EXPECT_TRUE(kinds.count("frame"));
  EXPECT_TRUE(kinds.count("box on box"));
  EXPECT_GE(kinds.size(), 6u);
}

// A box's faces meet at 90 degrees; a regular prism's at its exterior
// angle.
TEST(SceneFamilies, FaceCreaseAnglesOfABox) {
  Scene scene;
  scene.camera.width = scene.camera.height = 64;
  scene.camera.cx = scene.camera.cy = 31.5;
  scene.camera.pixel_size = 1.0;
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({20, 20, 20}),
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 1, 0).normalized())
          .toRotationMatrix(),
      Eigen::Vector3d(0, 0, 100)));
  const SynthResult result = RenderScene(scene);
  const std::map<int, double> creases = FaceCreaseAngles(result);
  EXPECT_GE(creases.size(), 2u);
  for (const auto& [label, angle] : creases) EXPECT_NEAR(angle, 90.0, 1e-9);
}

}  // namespace
}  // namespace rangebrep
