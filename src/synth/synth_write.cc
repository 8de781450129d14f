// The file set of a rendered scene (FORMAT.md): images, camera, ground truth.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <vector>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/synth.h"

namespace rangebrep {
namespace {

using Json = nlohmann::ordered_json;

Json Vec(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Only the kinds of noise that were added, as the shared set lists them.
Json NoiseJson(const SceneNoise& n) {
  Json j = Json::object();
  if (n.sigma > 0) j["sigma"] = n.sigma;
  if (n.sigma_z2 > 0) j["sigma_z2"] = n.sigma_z2;
  if (n.dropout > 0) j["dropout"] = n.dropout;
  if (n.mixed > 0) j["mixed"] = n.mixed;
  return j;
}

Json ObjectJson(const Polyhedron& p) {
  Json j;
  j["name"] = p.name;
  Json vertices = Json::array();
  for (const auto& v : p.vertices) vertices.push_back(Vec(v));
  j["vertices"] = std::move(vertices);
  Json faces = Json::array();
  Json holes = Json::array();
  for (size_t f = 0; f < p.faces.size(); ++f) {
    faces.push_back(p.faces[f].outer);
    if (!p.faces[f].holes.empty()) {
      holes.push_back(Json::array({f, p.faces[f].holes}));
    }
  }
  j["faces"] = std::move(faces);
  if (!holes.empty()) j["holes"] = std::move(holes);
  return j;
}

}  // namespace

std::string GroundTruthJsonText(const SynthResult& r) {
  Json j;
  j["camera"] = Json::parse(CameraToJsonText(r.camera));
  j["noise"] = NoiseJson(r.noise);
  Json objects = Json::array();
  for (const Polyhedron& p : r.objects) objects.push_back(ObjectJson(p));
  j["objects"] = std::move(objects);
  Json labels = Json::array();
  for (const FaceLabel& l : r.face_labels) {
    Json e;
    e["label"] = l.label;
    e["object"] = l.object;
    e["face"] = l.face;
    e["plane"] = Vec(l.plane);
    e["pixels"] = l.pixels;
    labels.push_back(std::move(e));
  }
  j["labels"] = std::move(labels);
  Json corners = Json::array();
  for (const VisibleCorner& c : r.visible_corners) {
    Json e;
    e["xyz"] = Vec(c.xyz);
    e["labels"] = c.labels;
    e["uv"] = Vec(c.uv);
    corners.push_back(std::move(e));
  }
  j["visible_corners"] = std::move(corners);
  return j.dump(1) + "\n";
}

PolygonMesh GroundTruthMesh(const SynthResult& r) {
  return PolyhedraToMesh(r.objects);
}

void WriteSynthResult(const std::string& prefix, const SynthResult& r) {
  // Everything that can fail before writing is done first.
  const std::string gt_json = GroundTruthJsonText(r);
  const std::string gt_off = MeshToOffText(GroundTruthMesh(r));
  const std::string camera_json = CameraToJsonText(r.camera);
  const std::filesystem::path folder =
      std::filesystem::path(prefix).parent_path();
  if (!folder.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    if (ec) throw InputError(folder.string(), "cannot create: " + ec.message());
  }
  std::vector<std::string> written;
  auto write = [&](const std::string& suffix, auto&& writer) {
    const std::string path = prefix + suffix;
    writer(path);
    written.push_back(path);
  };
  try {
    write(".depth.png", [&](const std::string& path) {
      WritePng16(path, r.width, r.height, r.depth_raw);
    });
    write(".labels.png", [&](const std::string& path) {
      WritePng16(path, r.width, r.height, r.labels);
    });
    if (!r.mask_image.empty()) {
      write(".mask.png", [&](const std::string& path) {
        WritePng8(path, r.width, r.height, r.mask_image);
      });
    }
    write(".camera.json",
          [&](const std::string& path) { WriteFileAtomic(path, camera_json); });
    write(".gt.json",
          [&](const std::string& path) { WriteFileAtomic(path, gt_json); });
    write(".gt.off",
          [&](const std::string& path) { WriteFileAtomic(path, gt_off); });
  } catch (...) {
    for (const std::string& path : written) {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
    throw;
  }
  // A mask left by an earlier scene written to this prefix would be read
  // with these images as their region of interest.
  if (r.mask_image.empty()) {
    std::error_code ec;
    std::filesystem::remove(prefix + ".mask.png", ec);
  }
}

}  // namespace rangebrep
