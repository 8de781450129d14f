// The fuzz targets; see fuzz_targets.h.
#include "fuzz_targets.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "rangebrep/brep.h"
#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/reconstruction.h"
#include "rangebrep/synth.h"

namespace rangebrep::fuzz {
namespace {

// Small limits, so that a header may claim what it likes without the
// fuzzer running out of memory: the refusal is what is tested.
constexpr int64_t kMaxPixels = int64_t{1} << 22;

// A folder of this process's own for the files readers take, removed when
// the process ends normally.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir()
      : path(std::filesystem::temp_directory_path() /
             ("rangebrep-fuzz-" + std::to_string(getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// The bytes as a file of this name in the scratch folder.
std::string AsFile(const uint8_t* data, size_t size, const std::string& name) {
  static const ScratchDir dir;
  const std::string path = (dir.path / name).string();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

std::string AsText(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs f; the errors a bad input is meant to give are caught, anything
// else ends the program (a finding).
template <typename F>
int Expecting(F f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const Failure&) {
  } catch (const std::invalid_argument&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}

}  // namespace

int DepthImage(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const char* const kNames[] = {"f.depth.png", "f.depth.pgm",
                                       "f.depth.tif"};
  const std::string path = AsFile(data + 1, size - 1, kNames[data[0] % 3]);
  return Expecting([&] { ReadGreyImage(path, kMaxPixels); });
}

int AbwRange(const uint8_t* data, size_t size) {
  const std::string path = AsFile(data, size, "abw.test.0.range");
  DepthInputOptions options;
  options.max_pixels = kMaxPixels;
  return Expecting([&] {
    const DepthInput input = ReadDepthInput(path, options);
    MakePointGrid(input.image, input.camera);
  });
}

int CameraJson(const uint8_t* data, size_t size) {
  return Expecting(
      [&] { CameraFromJsonText(AsText(data, size), "f.camera.json"); });
}

int SceneJson(const uint8_t* data, size_t size) {
  return Expecting(
      [&] { SceneFromJsonText(AsText(data, size), "f.scene.json"); });
}

int PosesJson(const uint8_t* data, size_t size) {
  const std::string path = AsFile(data, size, "f.poses.json");
  return Expecting([&] { ReadPosesJson(path); });
}

int Mesh(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string path =
      AsFile(data + 1, size - 1, data[0] % 2 ? "f.ply" : "f.off");
  return Expecting([&] { ReadMesh(path, kMaxPixels); });
}

int Reconstruction(const uint8_t* data, size_t size) {
  constexpr int kWidth = 24, kHeight = 18;
  Camera camera;
  camera.width = kWidth;
  camera.height = kHeight;
  camera.cx = (kWidth - 1) / 2.0;
  camera.cy = (kHeight - 1) / 2.0;
  camera.pixel_size = 1.0;
  camera.depth_scale = 0.05;
  RangeImage image;
  image.width = kWidth;
  image.height = kHeight;
  for (int i = 0; i < kWidth * kHeight; ++i) {
    const size_t at = 2 * static_cast<size_t>(i);
    const int raw = at + 1 < size ? data[at] | (data[at + 1] << 8) : 0;
    image.raw.push_back(raw);
    image.valid.push_back(raw != 0);
  }
  return Expecting([&] {
    const PointGrid grid = MakePointGrid(image, camera);
    const BRep brep = Reconstruct(grid).exact.brep;
    std::vector<int> face_of_polygon;
    const PolygonMesh mesh = BRepToMesh(brep, &face_of_polygon);
    const std::string problem = CheckBRepMesh(brep, mesh, face_of_polygon);
    if (!problem.empty()) {
      // The command line refuses such a mesh (exit 1); the library should
      // not make one.
      std::fprintf(stderr, "fuzz: invalid B-rep mesh: %s\n", problem.c_str());
      std::abort();
    }
  });
}

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = {
      {"depth_image", DepthImage},       {"abw_range", AbwRange},
      {"camera_json", CameraJson},       {"scene_json", SceneJson},
      {"poses_json", PosesJson},         {"mesh", Mesh},
      {"reconstruction", Reconstruction}};
  return targets;
}

}  // namespace rangebrep::fuzz
