// The sweep reports (issue 20): faces found by crease angle and size on
// generated scenes the method was not tuned on.
//
//   sweep_report [crease|random|all] [--quick] [--save DIR]
//
// crease: houses, hipped roofs and chamfered blocks, creases 1 to 30
// degrees, faces about 100 to 20,000 pixels, both cameras; random: 100
// random scenes per camera (scene_families.h). Prints a Markdown table per
// family and camera and a summary line; --save writes the scene file of
// every scene with a face of 200 pixels or more not in its B-rep, an invalid
// mesh or a failure, to replay with `rangebrep synth`.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "rangebrep/scene_families.h"
#include "rangebrep/sweep.h"

namespace rangebrep {
namespace {

struct Case {
  std::string name;
  std::string json;
};

std::vector<Case> CreaseCases(SweepCamera camera, bool quick) {
  std::vector<Case> cases;
  const std::vector<double> angles =
      quick ? std::vector<double>{2, 5, 12}
            : std::vector<double>{1, 2, 3, 5, 8, 12, 20, 30};
  const std::vector<double> sizes =
      quick ? std::vector<double>{300, 1500, 8000}
            : std::vector<double>{100, 300, 800, 1500, 3000, 8000, 20000};
  uint64_t seed = 1;
  for (CreaseShape shape :
       {CreaseShape::kHouse, CreaseShape::kHipRoof, CreaseShape::kChamfer}) {
    for (double angle : angles) {
      for (double size : sizes) {
        CreaseSceneSpec spec;
        spec.shape = shape;
        spec.crease_deg = angle;
        spec.face_pixels = size;
        spec.camera = camera;
        spec.seed = seed++;
        char name[128];
        std::snprintf(name, sizeof name, "%s_%gdeg_%gpx_%s",
                      CreaseShapeName(shape), angle, size,
                      SweepCameraName(camera));
        cases.push_back({name, CreaseSceneJson(spec)});
      }
    }
  }
  return cases;
}

std::vector<Case> RandomCases(SweepCamera camera, bool quick) {
  std::vector<Case> cases;
  const int count = quick ? 20 : 100;
  for (int k = 0; k < count; ++k) {
    RandomSceneSpec spec;
    spec.seed = static_cast<uint64_t>(k);
    spec.camera = camera;
    cases.push_back(
        {"random" + std::to_string(k) + "_" + SweepCameraName(camera),
         RandomSceneJson(spec)});
  }
  return cases;
}

bool Flawed(const SweepSceneResult& r) {
  if (!r.failure.empty() || !r.mesh_valid) return true;
  for (const SweepFace& f : r.faces) {
    if (f.pixels >= 200 && !f.in_brep) return true;
  }
  return false;
}

int Main(int argc, char** argv) {
  std::string family = "all", save;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) {
      quick = true;
    } else if (!std::strcmp(argv[i], "--save") && i + 1 < argc) {
      save = argv[++i];
    } else if (argv[i][0] != '-') {
      family = argv[i];
    } else {
      std::fprintf(stderr,
                   "usage: sweep_report [crease|random|all] [--quick] "
                   "[--save DIR]\n");
      return 2;
    }
  }
  if (!save.empty()) std::filesystem::create_directories(save);
  const std::vector<double> angle_bins = {0, 2, 3, 5, 8, 12, 20, 30, 60};
  const std::vector<int> size_bins = {100, 200, 500, 1500, 5000, 15000};
  for (const char* name : {"crease", "random"}) {
    if (family != "all" && family != name) continue;
    for (SweepCamera camera :
         {SweepCamera::kOrthographic, SweepCamera::kPinhole}) {
      const std::vector<Case> cases = std::string(name) == "crease"
                                          ? CreaseCases(camera, quick)
                                          : RandomCases(camera, quick);
      std::vector<SweepSceneResult> results;
      double ms = 0;
      for (const Case& c : cases) {
        results.push_back(RunSweepScene(c.name, c.json));
        ms += results.back().ms;
        if (!save.empty() && Flawed(results.back())) {
          std::ofstream(save + "/" + c.name + ".scene.json") << c.json;
        }
      }
      std::printf("\n## %s scenes, %s camera\n\n", name,
                  SweepCameraName(camera));
      std::printf(
          "Each cell: true faces correct in the B-rep rendered back / true "
          "faces (correct in the segmentation), Hoover T = 0.8; rows: the "
          "face's shallowest crease with a neighbour.\n\n");
      std::fputs(SweepFaceTable(results, angle_bins, size_bins).c_str(),
                 stdout);
      std::printf("\n%s; %.0f ms reconstructing\n",
                  SweepSummary(results, 200).c_str(), ms);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace
}  // namespace rangebrep

int main(int argc, char** argv) { return rangebrep::Main(argc, argv); }
