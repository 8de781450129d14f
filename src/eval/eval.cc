// Scoring a result against a scene (scenes/FORMAT.md, "How a reconstruction
// is scored"): regions by Hoover et al. (1996), then normals, coverage,
// depth, corners and, for a mesh, its structure.
#include "rangebrep/eval.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "eval/mesh_render.h"
#include "eval/plane_fit.h"
#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/render.h"

namespace rangebrep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The value at fraction p of the sorted values, interpolating linearly
// between neighbours (values is reordered).
double Percentile(std::vector<double>& values, double p) {
  const double pos = p * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  std::nth_element(values.begin(), values.begin() + lo, values.end());
  const double a = values[lo];
  if (lo + 1 >= values.size()) return a;
  const double b = *std::min_element(values.begin() + lo + 1, values.end());
  return a + (pos - static_cast<double>(lo)) * (b - a);
}

// A scene made by hand must hold what LoadEvalScene would give it.
void CheckScene(const EvalScene& scene) {
  const size_t n = static_cast<size_t>(scene.width) * scene.height;
  const bool points_ok =
      (scene.points.empty() && scene.point_valid.empty()) ||
      (scene.points.size() == n && scene.point_valid.size() == n);
  if (scene.truth.size() != n || scene.counted.size() != n ||
      scene.true_depth.size() != n || !points_ok) {
    throw std::invalid_argument(
        "EvalScene: truth, counted, true_depth and points must have "
        "width * height values");
  }
}

// Region scores shared by meshes and label images.
EvalReport ScoreRegions(const std::vector<int>& machine, const EvalScene& scene,
                        const EvalOptions& options) {
  CheckScene(scene);
  EvalReport report;
  report.scene_name = scene.name;
  report.scene_kind = scene.kind;
  report.tolerance = options.hoover.tolerance;
  report.hoover =
      CompareRegions(scene.truth, machine, scene.counted, options.hoover);
  for (size_t i = 0; i < machine.size(); ++i) {
    if (scene.truth[i] <= 0 || !scene.counted[i]) continue;
    ++report.true_pixels;
    if (machine[i] > 0) ++report.covered_pixels;
  }
  if (report.true_pixels > 0) {
    report.coverage = static_cast<double>(report.covered_pixels) /
                      static_cast<double>(report.true_pixels);
  }
  report.gt_corners = static_cast<int>(scene.corners.size());
  return report;
}

// Angles of the correct pairs, given each machine region's unit normal.
void ScoreAngles(const std::map<int, Eigen::Vector3d>& machine_normals,
                 const EvalScene& scene, EvalReport& report) {
  double sum = 0.0, worst = 0.0;
  int n = 0;
  for (const RegionPair& pair : report.hoover.correct_pairs) {
    const auto m = machine_normals.find(pair.machine);
    const auto t = scene.true_normals.find(pair.truth);
    double angle = kNaN;
    if (m != machine_normals.end() && t != scene.true_normals.end()) {
      angle = eval_internal::AngleDeg(m->second, t->second);
      sum += angle;
      worst = std::max(worst, angle);
      ++n;
    }
    report.pair_angles_deg.push_back(angle);
  }
  if (n > 0) {
    report.angle_mean_deg = sum / n;
    report.angle_max_deg = worst;
  }
}

void CheckResultSize(const std::string& what, size_t size,
                     const EvalScene& scene) {
  if (size != scene.truth.size()) {
    throw InputError(what, "has " + std::to_string(size) +
                               " pixels but the scene has " +
                               std::to_string(scene.truth.size()));
  }
}

enum class FileKind { kPng, kSunRaster, kOtherImage, kMesh };

// By content: the image magics, else a mesh (ReadMesh names what is wrong).
FileKind SniffResult(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path, "no such file (the result to score)");
  }
  std::ifstream in(path, std::ios::binary);
  unsigned char head[8] = {0};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  if (!in && in.gcount() == 0) throw InputError(path, "is empty or unreadable");
  if (std::memcmp(head, "\x89PNG", 4) == 0) return FileKind::kPng;
  if (std::memcmp(head, "\x59\xa6\x6a\x95", 4) == 0) {
    return FileKind::kSunRaster;
  }
  if (std::memcmp(head, "II*\0", 4) == 0 ||
      std::memcmp(head, "MM\0*", 4) == 0 ||
      (head[0] == 'P' && (head[1] == '2' || head[1] == '5'))) {
    return FileKind::kOtherImage;
  }
  return FileKind::kMesh;
}

// One region per face of the result: polygons that share an edge and lie in
// one plane (a face with holes written as several simple polygons, or
// triangulated) are one face. Returns the group of each polygon, numbered
// in order of first appearance.
std::vector<int> CoplanarGroups(const PolygonMesh& mesh) {
  const int n = static_cast<int>(mesh.faces.size());
  std::vector<Eigen::Vector3d> normal(n);
  std::vector<double> offset(n);
  double scale = 1.0;
  for (const Eigen::Vector3d& p : mesh.vertices) {
    scale = std::max(scale, p.cwiseAbs().maxCoeff());
  }
  for (int f = 0; f < n; ++f) {
    std::vector<Eigen::Vector3d> loop;
    for (int v : mesh.faces[f]) loop.push_back(mesh.vertices[v]);
    const Eigen::Vector3d m = NewellNormal(loop);
    normal[f] = m.norm() > 0 ? Eigen::Vector3d(m.normalized())
                             : Eigen::Vector3d::Zero();
    offset[f] = loop.empty() ? 0.0 : normal[f].dot(loop[0]);
  }
  std::vector<int> parent(n);
  for (int f = 0; f < n; ++f) parent[f] = f;
  auto find = [&](int f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  std::map<std::pair<int, int>, std::vector<int>> users;
  for (int f = 0; f < n; ++f) {
    const auto& loop = mesh.faces[f];
    for (size_t k = 0; k < loop.size(); ++k) {
      users[std::minmax(loop[k], loop[(k + 1) % loop.size()])].push_back(f);
    }
  }
  for (const auto& [edge, faces] : users) {
    if (faces.size() != 2) continue;
    const int a = faces[0], b = faces[1];
    if (normal[a].dot(normal[b]) > 1.0 - 1e-12 &&
        std::abs(offset[a] - offset[b]) <= 1e-9 * scale) {
      parent[find(a)] = find(b);
    }
  }
  std::map<int, int> number;
  std::vector<int> group(n);
  for (int f = 0; f < n; ++f) {
    group[f] =
        number.emplace(find(f), static_cast<int>(number.size())).first->second;
  }
  return group;
}

}  // namespace

void EvalOptions::Check() const {
  hoover.Check();
  mesh.Check();
  if (!(corner_radius_px > 0.0) || !std::isfinite(corner_radius_px)) {
    throw std::invalid_argument("corner_radius_px must be positive, got " +
                                std::to_string(corner_radius_px));
  }
  if (max_pixels <= 0) throw std::invalid_argument("max_pixels must be > 0");
}

EvalReport EvaluateMesh(const PolygonMesh& mesh, const EvalScene& scene,
                        const EvalOptions& options) {
  options.Check();
  for (const auto& face : mesh.faces) {
    for (int v : face) {
      if (v < 0 || v >= static_cast<int>(mesh.vertices.size())) {
        throw std::invalid_argument("EvaluateMesh: vertex index " +
                                    std::to_string(v) + " out of range");
      }
    }
  }
  const RenderResult render = eval_internal::RenderMesh(mesh, scene.camera);
  CheckResultSize("the rendered mesh", render.face.size(), scene);
  const std::vector<int> group = CoplanarGroups(mesh);
  std::vector<int> machine(render.face.size());
  for (size_t i = 0; i < machine.size(); ++i) {
    machine[i] = render.face[i] < 0 ? 0 : group[render.face[i]] + 1;
  }

  EvalReport report = ScoreRegions(machine, scene, options);
  report.result_kind = ResultKind::kMesh;

  // A face's normal is its plane's (Newell); label = group + 1.
  std::map<int, Eigen::Vector3d> normals;
  for (const RegionPair& pair : report.hoover.correct_pairs) {
    const int first = static_cast<int>(
        std::find(group.begin(), group.end(), pair.machine - 1) -
        group.begin());
    std::vector<Eigen::Vector3d> loop;
    for (int v : mesh.faces[first]) loop.push_back(mesh.vertices[v]);
    const Eigen::Vector3d n = NewellNormal(loop);
    if (n.norm() > 0.0) normals[pair.machine] = n.normalized();
  }
  ScoreAngles(normals, scene, report);

  std::vector<double> errors;
  for (size_t i = 0; i < machine.size(); ++i) {
    const double zt = scene.true_depth[i];
    const double zr = render.depth[i];
    if (!scene.counted[i] || machine[i] <= 0 || !std::isfinite(zt) ||
        !std::isfinite(zr)) {
      continue;
    }
    errors.push_back(std::abs(zr - zt) / scene.camera.Footprint(zt));
  }
  report.depth_pixels = static_cast<int64_t>(errors.size());
  if (!errors.empty()) {
    report.depth_err_median_px = Percentile(errors, 0.5);
    report.depth_err_p95_px = Percentile(errors, 0.95);
  }

  // Corners: the nearest vertex a face uses, in pixel footprints.
  std::set<int> used;
  for (const auto& face : mesh.faces) used.insert(face.begin(), face.end());
  double err_sum = 0.0;
  for (const Eigen::Vector3d& corner : scene.corners) {
    double best = std::numeric_limits<double>::infinity();
    for (int v : used) {
      best = std::min(best, (mesh.vertices[v] - corner).norm());
    }
    const double px = best / scene.camera.Footprint(corner.z());
    if (px <= options.corner_radius_px) {
      ++report.corners_found;
      err_sum += px;
    }
  }
  if (report.gt_corners > 0) {
    report.corner_recall =
        static_cast<double>(report.corners_found) / report.gt_corners;
  }
  if (report.corners_found > 0) {
    report.corner_err_mean_px = err_sum / report.corners_found;
  }

  report.mesh = MeasureMeshStructure(mesh, options.mesh);
  return report;
}

EvalReport EvaluateLabels(const std::vector<int>& labels,
                          const EvalScene& scene, const EvalOptions& options) {
  options.Check();
  CheckResultSize("the label image", labels.size(), scene);
  EvalReport report = ScoreRegions(labels, scene, options);
  report.result_kind = ResultKind::kLabels;
  if (report.hoover.correct_pairs.empty()) return report;

  if (scene.points.empty()) {
    throw InputError(scene.name + ".depth.png",
                     "no such file (needed to fit the planes of a label "
                     "image's regions)");
  }
  // A label region's normal: the robust TLS plane of its range points, as
  // the true regions'.
  std::map<int, std::vector<Eigen::Vector3d>> points;
  for (const RegionPair& pair : report.hoover.correct_pairs) {
    points[pair.machine];
  }
  for (size_t i = 0; i < labels.size(); ++i) {
    if (!scene.counted[i] || !scene.point_valid[i]) continue;
    const auto it = points.find(labels[i]);
    if (it != points.end()) it->second.push_back(scene.points[i]);
  }
  std::map<int, Eigen::Vector3d> normals;
  for (const auto& [label, list] : points) {
    if (const auto plane = eval_internal::FitPlaneRobust(list)) {
      normals[label] = eval_internal::TowardsSensor(
          plane->normal, plane->centroid, scene.camera);
    }
  }
  ScoreAngles(normals, scene, report);
  return report;
}

EvalReport EvaluateLabels(
    const std::vector<int>& labels,
    const std::vector<Eigen::Vector3d>& region_normals_cam,
    const EvalScene& scene, const EvalOptions& options) {
  options.Check();
  CheckResultSize("the label image", labels.size(), scene);
  EvalReport report = ScoreRegions(labels, scene, options);
  report.result_kind = ResultKind::kLabels;
  std::map<int, Eigen::Vector3d> normals;
  for (const RegionPair& pair : report.hoover.correct_pairs) {
    const int l = pair.machine;
    if (l < 1 || l > static_cast<int>(region_normals_cam.size()) ||
        !region_normals_cam[l - 1].allFinite() ||
        region_normals_cam[l - 1].norm() == 0.0) {
      throw std::invalid_argument("eval: no normal given for region " +
                                  std::to_string(l));
    }
    normals[l] = region_normals_cam[l - 1].normalized();
  }
  ScoreAngles(normals, scene, report);
  return report;
}

EvalReport Evaluate(const std::string& result, const std::string& scene_name,
                    const EvalOptions& options) {
  options.Check();
  const FileKind kind = SniffResult(result);
  const EvalScene scene = LoadEvalScene(scene_name, options);
  EvalReport report;
  if (kind == FileKind::kMesh) {
    report = EvaluateMesh(ReadMesh(result, options.max_pixels), scene, options);
  } else {
    int width = 0, height = 0;
    std::vector<int> labels;
    if (kind == FileKind::kSunRaster) {
      // SegComp segmentations: regions are the values >= 10, as in .gt-seg.
      const GreyImage image = ReadSunRaster(result, options.max_pixels);
      width = image.width;
      height = image.height;
      labels.reserve(image.values.size());
      for (double v : image.values) {
        labels.push_back(v >= 10 ? static_cast<int>(v) : 0);
      }
    } else {
      LabelImage image = ReadLabelImage(result, options.max_pixels);
      width = image.width;
      height = image.height;
      labels = std::move(image.labels);
    }
    if (width != scene.width || height != scene.height) {
      throw InputError(
          result, "is " + std::to_string(width) + "x" + std::to_string(height) +
                      " but the scene is " + std::to_string(scene.width) + "x" +
                      std::to_string(scene.height));
    }
    report = EvaluateLabels(labels, scene, options);
  }
  report.result_path = result;
  return report;
}

}  // namespace rangebrep
