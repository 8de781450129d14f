// Camera JSON (FORMAT.md). Every field is checked here, by name, before
// Camera::Check sees it; keys we do not know are ignored.
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"

namespace rangebrep {
namespace {

using Json = nlohmann::json;

std::string TypeName(const Json& value) {
  return std::string(value.type_name());
}

double Number(const Json& object, const char* field, const std::string& path) {
  const auto it = object.find(field);
  if (it == object.end()) {
    throw InputError(path,
                     std::string("camera field '") + field + "' is missing");
  }
  if (!it->is_number()) {
    throw InputError(path, std::string("camera field '") + field +
                               "' must be a number, not " + TypeName(*it));
  }
  const double value = it->get<double>();
  if (!std::isfinite(value)) {
    throw InputError(path, std::string("camera field '") + field +
                               "' is not a finite number");
  }
  return value;
}

double Positive(const Json& object, const char* field,
                const std::string& path) {
  const double value = Number(object, field, path);
  if (value <= 0.0) {
    throw InputError(path, std::string("camera field '") + field +
                               "' must be positive, got " + Json(value).dump());
  }
  return value;
}

int PositiveInt(const Json& object, const char* field,
                const std::string& path) {
  const double value = Positive(object, field, path);
  if (value != std::floor(value) || value > std::numeric_limits<int>::max()) {
    throw InputError(path, std::string("camera field '") + field +
                               "' must be a whole number of pixels below "
                               "2^31, got " +
                               Json(value).dump());
  }
  return static_cast<int>(value);
}

}  // namespace

Camera CameraFromJsonText(const std::string& text, const std::string& path) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const Json::exception& e) {
    throw InputError(path,
                     std::string("camera file is not valid JSON: ") + e.what());
  }
  if (!json.is_object()) {
    throw InputError(path,
                     "camera JSON must be an object, not " + TypeName(json));
  }
  Camera camera;
  const auto model = json.find("model");
  if (model == json.end()) {
    throw InputError(path, "camera field 'model' is missing");
  }
  if (!model->is_string()) {
    throw InputError(
        path, "camera field 'model' must be a string, not " + TypeName(*model));
  }
  const std::string& name = model->get_ref<const std::string&>();
  if (name == "orthographic") {
    camera.model = CameraModel::kOrthographic;
  } else if (name == "pinhole") {
    camera.model = CameraModel::kPinhole;
  } else {
    throw InputError(path,
                     "camera field 'model' must be \"orthographic\" or "
                     "\"pinhole\", not " +
                         model->dump());
  }
  camera.width = PositiveInt(json, "width", path);
  camera.height = PositiveInt(json, "height", path);
  camera.cx = Number(json, "cx", path);
  camera.cy = Number(json, "cy", path);
  if (camera.IsPinhole()) {
    camera.fx = Positive(json, "fx", path);
    camera.fy = Positive(json, "fy", path);
  } else {
    camera.pixel_size = Positive(json, "pixel_size", path);
  }
  camera.depth_scale = Positive(json, "depth_scale", path);
  if (json.contains("depth_offset")) {
    camera.depth_offset = Number(json, "depth_offset", path);
  }
  try {
    camera.Check();
  } catch (const std::invalid_argument& e) {
    throw InputError(path, e.what());
  }
  return camera;
}

Camera ReadCameraJson(const std::string& path) {
  return CameraFromJsonText(ReadFileBytes(path), path);
}

std::string CameraToJsonText(const Camera& camera) {
  // ordered_json keeps FORMAT.md's field order; nlohmann prints doubles in
  // the shortest form that reads back exactly.
  nlohmann::ordered_json json;
  json["model"] = CameraModelName(camera.model);
  json["width"] = camera.width;
  json["height"] = camera.height;
  json["cx"] = camera.cx;
  json["cy"] = camera.cy;
  if (camera.IsPinhole()) {
    json["fx"] = camera.fx;
    json["fy"] = camera.fy;
  } else {
    json["pixel_size"] = camera.pixel_size;
  }
  json["depth_scale"] = camera.depth_scale;
  json["depth_offset"] = camera.depth_offset;
  return json.dump(1) + "\n";
}

void WriteCameraJson(const std::string& path, const Camera& camera) {
  camera.Check();  // a bad camera would not read back
  WriteFileAtomic(path, CameraToJsonText(camera));
}

}  // namespace rangebrep
