// Loading the ground truth a result is scored against: a synthetic scene
// (scenes/FORMAT.md) or a SegComp ABW image with its .gt-seg.
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/mesh_render.h"
#include "eval/plane_fit.h"
#include "rangebrep/errors.h"
#include "rangebrep/eval.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/point_grid.h"

namespace rangebrep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void RequireFile(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path, "no such file (" + what + ")");
  }
}

// "dir/box.labels.png" -> "dir/box"; a bare prefix stays as it is.
std::string SyntheticPrefix(const std::string& scene) {
  for (const char* suffix : {".labels.png", ".gt.json", ".gt.off",
                             ".camera.json", ".depth.png", ".mask.png"}) {
    if (EndsWith(scene, suffix)) {
      return scene.substr(0, scene.size() - std::string(suffix).size());
    }
  }
  return scene;
}

void CheckSize(const std::string& path, int width, int height,
               const Camera& camera) {
  if (width != camera.width || height != camera.height) {
    throw InputError(path, "is " + std::to_string(width) + "x" +
                               std::to_string(height) + " but the camera is " +
                               std::to_string(camera.width) + "x" +
                               std::to_string(camera.height));
  }
}

// The measured points of a range image, for plane fits.
void SetPoints(const DepthInput& input, EvalScene& scene) {
  CheckSize(input.depth_path, input.image.width, input.image.height,
            scene.camera);
  PointGrid grid = MakePointGrid(input.image, scene.camera);
  scene.points = std::move(grid.point_cam);
  scene.point_valid = std::move(grid.valid);
}

// The robust TLS plane of every true region's range points (ABW has no
// planes).
void FitTrueNormals(EvalScene& scene) {
  std::map<int, std::vector<Eigen::Vector3d>> points;
  for (size_t i = 0; i < scene.truth.size(); ++i) {
    if (scene.truth[i] > 0 && scene.counted[i] && scene.point_valid[i]) {
      points[scene.truth[i]].push_back(scene.points[i]);
    }
  }
  for (const auto& [label, list] : points) {
    if (const auto plane = eval_internal::FitPlaneRobust(list)) {
      scene.true_normals[label] = eval_internal::TowardsSensor(
          plane->normal, plane->centroid, scene.camera);
    }
  }
}

double FiniteNumber(const nlohmann::json& j, const std::string& path,
                    const std::string& field) {
  if (!j.is_number() || !std::isfinite(j.get<double>())) {
    throw InputError(path, field + " is not a finite number");
  }
  return j.get<double>();
}

// gt.json: the plane of every labelled face and the visible corners.
void ReadGtJson(const std::string& path, EvalScene& scene) {
  nlohmann::json gt;
  try {
    gt = nlohmann::json::parse(ReadFileBytes(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
  if (!gt.is_object() || !gt.contains("labels") || !gt["labels"].is_array()) {
    throw InputError(path, "has no \"labels\" array");
  }
  for (size_t k = 0; k < gt["labels"].size(); ++k) {
    const auto& entry = gt["labels"][k];
    const std::string where = "labels[" + std::to_string(k) + "]";
    if (!entry.is_object() || !entry.contains("label") ||
        !entry["label"].is_number_integer() || entry["label"].get<int>() < 1) {
      throw InputError(path, where + ".label is not an integer >= 1");
    }
    if (!entry.contains("plane") || !entry["plane"].is_array() ||
        entry["plane"].size() != 4) {
      throw InputError(path, where + ".plane is not [nx, ny, nz, d]");
    }
    Eigen::Vector3d n;
    for (int c = 0; c < 3; ++c) {
      n[c] = FiniteNumber(entry["plane"][c], path, where + ".plane");
    }
    if (!(n.norm() > 0.0)) throw InputError(path, where + ".plane has n = 0");
    scene.true_normals[entry["label"].get<int>()] = n.normalized();
  }
  if (gt.contains("visible_corners")) {
    const auto& corners = gt["visible_corners"];
    if (!corners.is_array()) {
      throw InputError(path, "visible_corners is not an array");
    }
    for (size_t k = 0; k < corners.size(); ++k) {
      const std::string where = "visible_corners[" + std::to_string(k) + "]";
      if (!corners[k].is_object() || !corners[k].contains("xyz") ||
          !corners[k]["xyz"].is_array() || corners[k]["xyz"].size() != 3) {
        throw InputError(path, where + ".xyz is not [x, y, z]");
      }
      Eigen::Vector3d p;
      for (int c = 0; c < 3; ++c) {
        p[c] = FiniteNumber(corners[k]["xyz"][c], path, where + ".xyz");
      }
      scene.corners.push_back(p);
    }
  }
}

EvalScene LoadSynthetic(const std::string& prefix, const EvalOptions& options) {
  EvalScene scene;
  scene.kind = SceneKind::kSynthetic;
  scene.name = prefix;
  const std::string camera_path = prefix + ".camera.json";
  const std::string gt_json = prefix + ".gt.json";
  const std::string gt_off = prefix + ".gt.off";
  scene.truth_path = prefix + ".labels.png";
  RequireFile(scene.truth_path,
              "the scene's true labels; is \"" + prefix + "\" a scene prefix?");
  RequireFile(camera_path, "the scene's camera");
  RequireFile(gt_json, "the scene's ground truth");
  RequireFile(gt_off, "the scene's polyhedra");

  scene.camera = ReadCameraJson(camera_path);
  scene.width = scene.camera.width;
  scene.height = scene.camera.height;
  const LabelImage labels =
      ReadLabelImage(scene.truth_path, options.max_pixels);
  CheckSize(scene.truth_path, labels.width, labels.height, scene.camera);
  scene.truth = labels.labels;
  // The labels are the noise-free truth even where the scanner dropped a
  // pixel, so every pixel is scored.
  scene.counted.assign(scene.truth.size(), 1);

  ReadGtJson(gt_json, scene);
  for (int label : scene.truth) {
    if (label > 0 && !scene.true_normals.count(label)) {
      throw InputError(gt_json, "has no plane for label " +
                                    std::to_string(label) + " of " +
                                    scene.truth_path);
    }
  }

  const PolygonMesh polyhedra = ReadMesh(gt_off, options.max_pixels);
  const RenderResult truth = eval_internal::RenderMesh(polyhedra, scene.camera);
  scene.true_depth = truth.depth;

  const std::string depth_path = prefix + ".depth.png";
  std::error_code ec;
  if (std::filesystem::is_regular_file(depth_path, ec)) {
    DepthInputOptions depth_options;
    depth_options.camera_path = camera_path;
    depth_options.max_pixels = options.max_pixels;
    SetPoints(ReadDepthInput(depth_path, depth_options), scene);
    scene.depth_path = depth_path;
  }
  return scene;
}

EvalScene LoadAbw(const std::string& range_path, const EvalOptions& options) {
  EvalScene scene;
  scene.kind = SceneKind::kAbw;
  scene.name = range_path;
  scene.depth_path = range_path;
  scene.truth_path =
      range_path.substr(0, range_path.size() - std::string(".range").size()) +
      ".gt-seg";
  RequireFile(range_path, "the SegComp range image");
  RequireFile(scene.truth_path, "the ground truth beside the .range file");

  DepthInputOptions depth_options;
  depth_options.max_pixels = options.max_pixels;
  const DepthInput input = ReadDepthInput(range_path, depth_options);
  scene.camera = input.camera;
  scene.width = input.image.width;
  scene.height = input.image.height;
  SetPoints(input, scene);

  const GreyImage gt = ReadSunRaster(scene.truth_path, options.max_pixels);
  if (gt.width != scene.width || gt.height != scene.height) {
    throw InputError(scene.truth_path, "is " + std::to_string(gt.width) + "x" +
                                           std::to_string(gt.height) + " but " +
                                           range_path + " is " +
                                           std::to_string(scene.width) + "x" +
                                           std::to_string(scene.height));
  }
  const size_t n = gt.values.size();
  scene.truth.assign(n, 0);
  scene.counted.assign(n, 0);
  scene.true_depth.assign(n, kNaN);
  for (size_t i = 0; i < n; ++i) {
    // .gt-seg: 0 no data, 1-3 in no region, >= 10 one true region each.
    if (gt.values[i] >= 10) scene.truth[i] = static_cast<int>(gt.values[i]);
    // Pixels the scanner did not measure are not scored: a face may rightly
    // pass behind a shadow (FORMAT.md).
    scene.counted[i] = scene.point_valid[i];
    if (scene.point_valid[i]) scene.true_depth[i] = scene.points[i].z();
  }
  FitTrueNormals(scene);
  return scene;
}

// A real range image with a labelling of its planes and no geometry
// (NAME.depth.png, .camera.json, .labels.png; the NYU frames): scored as
// ABW is, true planes fitted to the labelled points, pixels without a depth
// not counted.
EvalScene LoadLabelled(const std::string& prefix, const EvalOptions& options) {
  EvalScene scene;
  scene.kind = SceneKind::kLabelled;
  scene.name = prefix;
  scene.truth_path = prefix + ".labels.png";
  scene.depth_path = prefix + ".depth.png";
  RequireFile(scene.truth_path, "the true labels");
  RequireFile(scene.depth_path, "the range image");
  DepthInputOptions depth_options;
  depth_options.max_pixels = options.max_pixels;
  const DepthInput input = ReadDepthInput(scene.depth_path, depth_options);
  scene.camera = input.camera;
  scene.width = input.image.width;
  scene.height = input.image.height;
  SetPoints(input, scene);
  const LabelImage labels =
      ReadLabelImage(scene.truth_path, options.max_pixels);
  CheckSize(scene.truth_path, labels.width, labels.height, scene.camera);
  scene.truth = labels.labels;
  const size_t n = scene.truth.size();
  scene.counted.assign(n, 0);
  scene.true_depth.assign(n, kNaN);
  for (size_t i = 0; i < n; ++i) {
    scene.counted[i] = scene.point_valid[i];
    if (scene.point_valid[i]) scene.true_depth[i] = scene.points[i].z();
  }
  FitTrueNormals(scene);
  return scene;
}

}  // namespace

const char* SceneKindName(SceneKind kind) {
  switch (kind) {
    case SceneKind::kAbw:
      return "abw";
    case SceneKind::kLabelled:
      return "labelled";
    case SceneKind::kSynthetic:
      break;
  }
  return "synthetic";
}

const char* ResultKindName(ResultKind kind) {
  return kind == ResultKind::kLabels ? "labels" : "mesh";
}

EvalScene LoadEvalScene(const std::string& scene, const EvalOptions& options) {
  options.Check();
  if (scene.empty()) throw InputError("", "the scene name is empty");
  if (EndsWith(scene, ".range")) return LoadAbw(scene, options);
  const std::string prefix = SyntheticPrefix(scene);
  std::error_code ec;
  if (!std::filesystem::exists(prefix + ".gt.json", ec) &&
      std::filesystem::exists(prefix + ".labels.png", ec) &&
      std::filesystem::exists(prefix + ".depth.png", ec)) {
    return LoadLabelled(prefix, options);
  }
  return LoadSynthetic(prefix, options);
}

}  // namespace rangebrep
