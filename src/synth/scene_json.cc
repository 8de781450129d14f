// Reading scene files (format in synth.h): every problem becomes one
// InputError naming the file and the field.
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/synth.h"

namespace rangebrep {
namespace {

using Json = nlohmann::json;

// Field problems, caught and turned into InputError(path, what) once.
struct FieldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void Fail(const std::string& where, const std::string& problem) {
  throw FieldError(where + ": " + problem);
}

std::string Sub(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}
std::string Sub(const std::string& where, size_t index) {
  return where + "[" + std::to_string(index) + "]";
}

// Keys other than these (and "comment") are typos: refuse them.
void AllowKeys(const Json& j, const std::string& where,
               const std::set<std::string>& keys) {
  if (!j.is_object())
    Fail(where.empty() ? "scene" : where, "expected an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() != "comment" && !keys.count(it.key())) {
      Fail(Sub(where, it.key()), "unknown key");
    }
  }
}

const Json& Need(const Json& j, const std::string& where,
                 const std::string& key) {
  auto it = j.find(key);
  if (it == j.end()) Fail(Sub(where, key), "missing");
  return *it;
}

double Number(const Json& j, const std::string& where) {
  if (!j.is_number()) Fail(where, "expected a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) Fail(where, "not a finite number");
  return x;
}

double NumberOr(const Json& j, const std::string& where, const std::string& key,
                double fallback) {
  auto it = j.find(key);
  return it == j.end() ? fallback : Number(*it, Sub(where, key));
}

int64_t Integer(const Json& j, const std::string& where) {
  if (!j.is_number_integer()) Fail(where, "expected an integer");
  if (j.is_number_unsigned() && j.get<uint64_t>() > (uint64_t{1} << 62)) {
    Fail(where, "integer too large");
  }
  return j.get<int64_t>();
}

std::string String(const Json& j, const std::string& where) {
  if (!j.is_string()) Fail(where, "expected a string");
  return j.get<std::string>();
}

const Json& Array(const Json& j, const std::string& where, size_t min_size) {
  if (!j.is_array()) Fail(where, "expected an array");
  if (j.size() < min_size) {
    Fail(where, "expected at least " + std::to_string(min_size) + " entries");
  }
  return j;
}

template <int N>
Eigen::Matrix<double, N, 1> Vector(const Json& j, const std::string& where) {
  if (!j.is_array() || j.size() != N) {
    Fail(where, "expected an array of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = Number(j[i], Sub(where, i));
  return v;
}

Eigen::Matrix3d Matrix3(const Json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) Fail(where, "expected 3 rows of 3");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) m.row(r) = Vector<3>(j[r], Sub(where, r));
  return m;
}

void RequireRotation(const Eigen::Matrix3d& r, const std::string& where) {
  if ((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      r.determinant() < 0) {
    Fail(where, "not a rotation matrix (orthonormal, determinant +1)");
  }
}

std::vector<Eigen::Vector2d> Polygon(const Json& j, const std::string& where) {
  Array(j, where, 3);
  std::vector<Eigen::Vector2d> loop;
  for (size_t i = 0; i < j.size(); ++i)
    loop.push_back(Vector<2>(j[i], Sub(where, i)));
  return loop;
}

double Probability(const Json& j, const std::string& where,
                   const std::string& key) {
  const double p = NumberOr(j, where, key, 0.0);
  if (p < 0.0 || p > 1.0) Fail(Sub(where, key), "must be in [0, 1]");
  return p;
}

Camera ReadCamera(const Json& j, const std::string& where, Scene& scene) {
  AllowKeys(j, where,
            {"model", "width", "height", "cx", "cy", "pixel_size", "fx", "fy",
             "depth_scale", "depth_offset", "look_at", "pose"});
  Camera c;
  const std::string model =
      String(Need(j, where, "model"), Sub(where, "model"));
  if (model == "pinhole") {
    c.model = CameraModel::kPinhole;
  } else if (model != "orthographic") {
    Fail(Sub(where, "model"), "expected \"orthographic\" or \"pinhole\"");
  }
  const int64_t width = Integer(Need(j, where, "width"), Sub(where, "width"));
  const int64_t height =
      Integer(Need(j, where, "height"), Sub(where, "height"));
  // Sides first, so the product cannot overflow; a PNG side is limited too.
  constexpr int64_t kMaxSide = 32767;
  if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide ||
      width * height > kDefaultMaxPixels) {
    Fail(where, "width and height must be positive, at most " +
                    std::to_string(kMaxSide) + " and " +
                    std::to_string(kDefaultMaxPixels) + " pixels in all");
  }
  c.width = static_cast<int>(width);
  c.height = static_cast<int>(height);
  c.cx = NumberOr(j, where, "cx", (c.width - 1) / 2.0);
  c.cy = NumberOr(j, where, "cy", (c.height - 1) / 2.0);
  if (c.IsPinhole()) {
    c.fx = Number(Need(j, where, "fx"), Sub(where, "fx"));
    c.fy = Number(Need(j, where, "fy"), Sub(where, "fy"));
    if (j.contains("pixel_size"))
      Fail(Sub(where, "pixel_size"), "orthographic only");
  } else {
    c.pixel_size =
        Number(Need(j, where, "pixel_size"), Sub(where, "pixel_size"));
    if (j.contains("fx") || j.contains("fy"))
      Fail(Sub(where, "fx"), "pinhole only");
  }
  c.depth_scale =
      Number(Need(j, where, "depth_scale"), Sub(where, "depth_scale"));
  c.depth_offset = NumberOr(j, where, "depth_offset", 0.0);
  try {
    c.Check();
  } catch (const std::invalid_argument& e) {
    Fail(where, e.what());
  }

  if (j.contains("look_at") && j.contains("pose")) {
    Fail(where, "give either look_at or pose, not both");
  }
  if (j.contains("look_at")) {
    const std::string w = Sub(where, "look_at");
    const Json& l = j["look_at"];
    AllowKeys(l, w, {"eye", "target", "up"});
    const Eigen::Vector3d eye = Vector<3>(Need(l, w, "eye"), Sub(w, "eye"));
    const Eigen::Vector3d target =
        Vector<3>(Need(l, w, "target"), Sub(w, "target"));
    const Eigen::Vector3d up = Vector<3>(Need(l, w, "up"), Sub(w, "up"));
    const Eigen::Vector3d view = target - eye;
    if (!(view.norm() > 0)) Fail(w, "eye and target coincide");
    const Eigen::Vector3d z = view.normalized();
    const Eigen::Vector3d x_raw = z.cross(up);
    if (!(x_raw.norm() > 1e-9 * up.norm())) {
      Fail(Sub(w, "up"), "is zero or parallel to the view direction");
    }
    const Eigen::Vector3d x = x_raw.normalized();  // right
    const Eigen::Vector3d y = z.cross(x);          // down
    scene.camera_rotation.col(0) = x;
    scene.camera_rotation.col(1) = y;
    scene.camera_rotation.col(2) = z;
    scene.camera_position = eye;
  } else if (j.contains("pose")) {
    const std::string w = Sub(where, "pose");
    const Json& p = j["pose"];
    AllowKeys(p, w, {"R", "t"});
    scene.camera_rotation = Matrix3(Need(p, w, "R"), Sub(w, "R"));
    RequireRotation(scene.camera_rotation, Sub(w, "R"));
    scene.camera_position = Vector<3>(Need(p, w, "t"), Sub(w, "t"));
  }
  return c;
}

// The rotation and translation of an object's pose.
void ReadPose(const Json& j, const std::string& where, Eigen::Matrix3d& rot,
              Eigen::Vector3d& trans) {
  rot.setIdentity();
  trans.setZero();
  AllowKeys(j, where, {"R", "rotate", "translate"});
  if (j.contains("R")) {
    rot = Matrix3(j["R"], Sub(where, "R"));
    RequireRotation(rot, Sub(where, "R"));
  }
  if (j.contains("rotate")) {
    const std::string w = Sub(where, "rotate");
    const Json& list = Array(j["rotate"], w, 0);
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string wi = Sub(w, i);
      if (!list[i].is_object() || list[i].size() != 1) {
        Fail(wi, "expected one {\"x\"|\"y\"|\"z\": degrees}");
      }
      const std::string axis = list[i].begin().key();
      const double deg = Number(list[i].begin().value(), Sub(wi, axis));
      Eigen::Vector3d a;
      if (axis == "x") {
        a = Eigen::Vector3d::UnitX();
      } else if (axis == "y") {
        a = Eigen::Vector3d::UnitY();
      } else if (axis == "z") {
        a = Eigen::Vector3d::UnitZ();
      } else {
        Fail(wi, "axis must be \"x\", \"y\" or \"z\"");
      }
      rot = Eigen::AngleAxisd(deg * M_PI / 180.0, a).toRotationMatrix() * rot;
    }
  }
  if (j.contains("translate")) {
    trans = Vector<3>(j["translate"], Sub(where, "translate"));
  }
}

Polyhedron ReadShape(const Json& j, const std::string& where,
                     const std::string& type, const std::string& scene_path) {
  const std::set<std::string> common = {"name", "type", "pose"};
  auto allow = [&](std::set<std::string> extra) {
    extra.insert(common.begin(), common.end());
    AllowKeys(j, where, extra);
  };
  if (type == "box") {
    allow({"size"});
    return MakeBox(Vector<3>(Need(j, where, "size"), Sub(where, "size")));
  }
  if (type == "prism" || type == "extrusion") {
    allow(type == "prism"
              ? std::set<std::string>{"polygon", "height"}
              : std::set<std::string>{"polygon", "holes", "height"});
    const auto polygon =
        Polygon(Need(j, where, "polygon"), Sub(where, "polygon"));
    const double height =
        Number(Need(j, where, "height"), Sub(where, "height"));
    std::vector<std::vector<Eigen::Vector2d>> holes;
    if (type == "extrusion") {
      const std::string w = Sub(where, "holes");
      const Json& list = Array(Need(j, where, "holes"), w, 0);
      for (size_t i = 0; i < list.size(); ++i) {
        holes.push_back(Polygon(list[i], Sub(w, i)));
      }
    }
    return MakeExtrusion(polygon, holes, height);
  }
  if (type == "hull") {
    allow({"points"});
    const std::string w = Sub(where, "points");
    const Json& list = Array(Need(j, where, "points"), w, 4);
    std::vector<Eigen::Vector3d> points;
    for (size_t i = 0; i < list.size(); ++i) {
      points.push_back(Vector<3>(list[i], Sub(w, i)));
    }
    return MakeConvexHull(points);
  }
  if (type == "off") {
    allow({"file"});
    const std::string file = String(Need(j, where, "file"), Sub(where, "file"));
    std::filesystem::path path(file);
    if (path.is_relative()) {
      path = std::filesystem::path(scene_path).parent_path() / path;
    }
    try {
      return PolyhedronFromMesh(ReadMesh(path.string()));
    } catch (const InputError& e) {
      Fail(Sub(where, "file"), e.what());
    }
  }
  Fail(Sub(where, "type"),
       "expected \"box\", \"prism\", \"extrusion\", \"hull\" or \"off\"");
}

Polyhedron ReadObject(const Json& j, const std::string& where,
                      const std::string& scene_path) {
  if (!j.is_object()) Fail(where, "expected an object");
  Polyhedron p;
  p.name = String(Need(j, where, "name"), Sub(where, "name"));
  if (p.name.empty()) Fail(Sub(where, "name"), "is empty");
  const std::string w = where + " '" + p.name + "'";
  const std::string type = String(Need(j, where, "type"), Sub(w, "type"));
  Eigen::Matrix3d rot;
  Eigen::Vector3d trans;
  ReadPose(j.contains("pose") ? j["pose"] : Json::object(), Sub(w, "pose"), rot,
           trans);
  try {
    const std::string name = p.name;
    p = ReadShape(j, w, type, scene_path);
    p.name = name;
    CheckPolyhedron(p);
  } catch (const FieldError&) {
    throw;
  } catch (const std::exception& e) {
    // Shape builders throw invalid_argument; CGAL may throw logic_error.
    Fail(w, e.what());
  }
  return TransformPolyhedron(p, rot, trans);
}

SceneNoise ReadNoise(const Json& j, const std::string& where) {
  AllowKeys(j, where, {"sigma", "sigma_z2", "dropout", "mixed"});
  SceneNoise n;
  n.sigma = NumberOr(j, where, "sigma", 0.0);
  n.sigma_z2 = NumberOr(j, where, "sigma_z2", 0.0);
  if (n.sigma < 0) Fail(Sub(where, "sigma"), "must not be negative");
  if (n.sigma_z2 < 0) Fail(Sub(where, "sigma_z2"), "must not be negative");
  n.dropout = Probability(j, where, "dropout");
  n.mixed = Probability(j, where, "mixed");
  return n;
}

SceneMask ReadMask(const Json& j, const std::string& where, const Scene& s) {
  SceneMask m;
  if (!j.is_object()) Fail(where, "expected an object");
  const std::string type = String(Need(j, where, "type"), Sub(where, "type"));
  if (type == "rect") {
    AllowKeys(j, where, {"type", "rect"});
    const std::string w = Sub(where, "rect");
    const Json& r = Need(j, where, "rect");
    if (!r.is_array() || r.size() != 4) Fail(w, "expected [u0, v0, u1, v1]");
    m.kind = SceneMask::Kind::kRect;
    m.u0 = static_cast<int>(std::max<int64_t>(Integer(r[0], Sub(w, 0)), -1));
    m.v0 = static_cast<int>(std::max<int64_t>(Integer(r[1], Sub(w, 1)), -1));
    m.u1 = static_cast<int>(
        std::min<int64_t>(Integer(r[2], Sub(w, 2)), s.camera.width));
    m.v1 = static_cast<int>(
        std::min<int64_t>(Integer(r[3], Sub(w, 3)), s.camera.height));
    if (m.u0 > m.u1 || m.v0 > m.v1 || m.u1 < 0 || m.v1 < 0 ||
        m.u0 >= s.camera.width || m.v0 >= s.camera.height) {
      Fail(w, "empty or outside the image (inclusive pixel bounds)");
    }
  } else if (type == "objects") {
    AllowKeys(j, where, {"type", "dilate", "names"});
    m.kind = SceneMask::Kind::kObjects;
    if (j.contains("dilate")) {
      const int64_t d = Integer(j["dilate"], Sub(where, "dilate"));
      if (d < 0 || d > 10000) Fail(Sub(where, "dilate"), "must be 0 to 10000");
      m.dilate = static_cast<int>(d);
    }
    if (j.contains("names")) {
      const std::string w = Sub(where, "names");
      const Json& list = Array(j["names"], w, 1);
      for (size_t i = 0; i < list.size(); ++i) {
        const std::string name = String(list[i], Sub(w, i));
        bool found = false;
        for (const Polyhedron& p : s.objects) found |= p.name == name;
        if (!found) Fail(Sub(w, i), "no object is called '" + name + "'");
        m.names.push_back(name);
      }
    }
  } else {
    Fail(Sub(where, "type"), "expected \"rect\" or \"objects\"");
  }
  return m;
}

}  // namespace

Scene SceneFromJsonText(const std::string& text, const std::string& path) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {  // also number overflow
    throw InputError(path, std::string("not valid JSON: ") + e.what());
  }
  Scene scene;
  scene.path = path;
  try {
    AllowKeys(j, "", {"camera", "objects", "noise", "seed", "mask"});
    scene.camera = ReadCamera(Need(j, "", "camera"), "camera", scene);
    const Json& objects = Array(Need(j, "", "objects"), "objects", 1);
    for (size_t i = 0; i < objects.size(); ++i) {
      scene.objects.push_back(ReadObject(objects[i], Sub("objects", i), path));
    }
    if (j.contains("noise")) scene.noise = ReadNoise(j["noise"], "noise");
    if (j.contains("seed")) {
      const int64_t seed = Integer(j["seed"], "seed");
      if (seed < 0) Fail("seed", "must not be negative");
      scene.seed = static_cast<uint64_t>(seed);
    }
    if (j.contains("mask")) scene.mask = ReadMask(j["mask"], "mask", scene);
  } catch (const FieldError& e) {
    throw InputError(path, e.what());
  } catch (const Json::exception& e) {
    throw InputError(path, e.what());
  }
  CheckScene(scene);
  return scene;
}

Scene ReadSceneJson(const std::string& path) {
  return SceneFromJsonText(ReadFileBytes(path), path);
}

}  // namespace rangebrep
