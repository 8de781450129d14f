// The views of a multi-view scene (scenes/FORMAT.md, "Several views of one
// object"): each a depth file and its camera-to-world pose.
#include <Eigen/LU>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"

namespace rangebrep {

std::vector<PosedView> ReadPosesJson(const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ReadFileBytes(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("views") || !j["views"].is_array() ||
      j["views"].empty()) {
    throw InputError(path, "has no \"views\" array of at least one view");
  }
  const std::filesystem::path folder =
      std::filesystem::path(path).parent_path();
  std::vector<PosedView> views;
  for (size_t k = 0; k < j["views"].size(); ++k) {
    const auto& view = j["views"][k];
    const std::string where = "views[" + std::to_string(k) + "]";
    if (!view.is_object() || !view.contains("depth") ||
        !view["depth"].is_string() ||
        view["depth"].get<std::string>().empty()) {
      throw InputError(path, where + ".depth is not a file name");
    }
    PosedView out;
    const std::filesystem::path depth = view["depth"].get<std::string>();
    out.depth_path =
        depth.is_absolute() ? depth.string() : (folder / depth).string();
    auto number = [&](const nlohmann::json& x, const std::string& field) {
      if (!x.is_number() || !std::isfinite(x.get<double>())) {
        throw InputError(path, where + "." + field + " is not a finite number");
      }
      return x.get<double>();
    };
    if (!view.contains("R") || !view["R"].is_array() || view["R"].size() != 3) {
      throw InputError(path, where + ".R is not 3 rows");
    }
    for (int r = 0; r < 3; ++r) {
      const auto& row = view["R"][r];
      if (!row.is_array() || row.size() != 3) {
        throw InputError(path, where + ".R is not 3 rows of 3");
      }
      for (int c = 0; c < 3; ++c) out.rotation(r, c) = number(row[c], "R");
    }
    if (!view.contains("t") || !view["t"].is_array() || view["t"].size() != 3) {
      throw InputError(path, where + ".t is not [x, y, z]");
    }
    for (int c = 0; c < 3; ++c) out.translation[c] = number(view["t"][c], "t");
    // A rotation, to within the file's rounding: anything else is not a
    // camera pose (a mirror, a scale, a typo).
    const double error =
        (out.rotation * out.rotation.transpose() - Eigen::Matrix3d::Identity())
            .cwiseAbs()
            .maxCoeff();
    if (!(error < 1e-6) || !(out.rotation.determinant() > 0)) {
      throw InputError(path, where + ".R is not a rotation");
    }
    views.push_back(out);
  }
  return views;
}

}  // namespace rangebrep
