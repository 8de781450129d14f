// The true objects of a synthetic scene as one closed mesh, for scoring
// solids (scenes/FORMAT.md: gt.json "objects", camera frame).
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "rangebrep/errors.h"
#include "rangebrep/eval.h"
#include "rangebrep/io.h"

namespace rangebrep {

PolygonMesh LoadTrueObjects(const std::string& gt_json,
                            const std::string& exclude_name) {
  nlohmann::json gt;
  try {
    gt = nlohmann::json::parse(ReadFileBytes(gt_json));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(gt_json, std::string("not valid JSON: ") + e.what());
  }
  if (!gt.is_object() || !gt.contains("objects") || !gt["objects"].is_array()) {
    throw InputError(gt_json, "has no \"objects\" array");
  }
  PolygonMesh mesh;
  for (size_t o = 0; o < gt["objects"].size(); ++o) {
    const auto& object = gt["objects"][o];
    const std::string where = "objects[" + std::to_string(o) + "]";
    if (!object.is_object() || !object.contains("vertices") ||
        !object["vertices"].is_array() || !object.contains("faces") ||
        !object["faces"].is_array()) {
      throw InputError(gt_json, where + " has no vertices and faces arrays");
    }
    if (object.contains("name") && object["name"].is_string() &&
        object["name"].get<std::string>() == exclude_name) {
      continue;
    }
    const int base = static_cast<int>(mesh.vertices.size());
    const int count = static_cast<int>(object["vertices"].size());
    for (const auto& v : object["vertices"]) {
      if (!v.is_array() || v.size() != 3 || !v[0].is_number() ||
          !v[1].is_number() || !v[2].is_number()) {
        throw InputError(gt_json, where + ".vertices: not [x, y, z]");
      }
      const Eigen::Vector3d p(v[0].get<double>(), v[1].get<double>(),
                              v[2].get<double>());
      if (!p.allFinite()) {
        throw InputError(gt_json, where + ".vertices: not finite");
      }
      mesh.vertices.push_back(p);
    }
    for (const auto& f : object["faces"]) {
      if (!f.is_array() || f.size() < 3) {
        throw InputError(gt_json, where + ".faces: a loop of fewer than 3");
      }
      std::vector<int> loop;
      for (const auto& k : f) {
        if (!k.is_number_integer() || k.get<int>() < 0 ||
            k.get<int>() >= count) {
          throw InputError(gt_json, where + ".faces: index out of range");
        }
        loop.push_back(base + k.get<int>());
      }
      mesh.faces.push_back(loop);
    }
    // "holes": [[face, [loop, ...]], ...]: each hole joined to its face's
    // loop by a cut run once each way (first corner to first corner), as
    // PolyhedraToMesh writes them.
    if (!object.contains("holes")) continue;
    const int first_face = static_cast<int>(mesh.faces.size()) -
                           static_cast<int>(object["faces"].size());
    for (const auto& entry : object["holes"]) {
      if (!entry.is_array() || entry.size() != 2 ||
          !entry[0].is_number_integer() || !entry[1].is_array() ||
          entry[0].get<int>() < 0 ||
          entry[0].get<size_t>() >= object["faces"].size()) {
        throw InputError(gt_json, where + ".holes: not [face, [loop, ...]]");
      }
      std::vector<int>& face = mesh.faces[first_face + entry[0].get<int>()];
      for (const auto& hole : entry[1]) {
        if (!hole.is_array() || hole.size() < 3) {
          throw InputError(gt_json, where + ".holes: a loop of fewer than 3");
        }
        const int start = face[0];
        std::vector<int> bridged = face;
        bridged.push_back(start);
        for (const auto& k : hole) {
          if (!k.is_number_integer() || k.get<int>() < 0 ||
              k.get<int>() >= count) {
            throw InputError(gt_json, where + ".holes: index out of range");
          }
          bridged.push_back(base + k.get<int>());
        }
        bridged.push_back(base + hole[0].get<int>());
        face = std::move(bridged);
      }
    }
  }
  return mesh;
}

}  // namespace rangebrep
