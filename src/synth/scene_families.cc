// Generated scenes for sweeps (scene_families.h): each family builds the
// text of a scene file, so a case that fails can be saved and replayed.
#include "rangebrep/scene_families.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace rangebrep {
namespace {

using Json = nlohmann::json;

constexpr double kDeg = M_PI / 180.0;
constexpr double kElevationDeg = 55.0;  // crease scenes' view
constexpr double kPinholeDistance = 640.0;
constexpr double kPinholeFocal = 525.0;

// Uniform in [0, 1) from 53 bits: the same numbers on every standard
// library (std::uniform_real_distribution is not specified bit for bit).
class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  int Integer(int lo, int hi) {  // in [lo, hi]
    return lo + static_cast<int>(Uniform() * (hi - lo + 1));
  }

 private:
  std::mt19937_64 engine_;
};

Json Point(double x, double y, double z) { return Json::array({x, y, z}); }
Json Point2(double x, double y) { return Json::array({x, y}); }

// The unit vector from the target towards the eye.
Eigen::Vector3d TowardsEye(double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * kDeg, el = elevation_deg * kDeg;
  return {std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az),
          std::sin(el)};
}

// Camera-frame image axes (right, down) of a view along -towards_eye with
// the world's z up (as synth's look_at builds them).
std::pair<Eigen::Vector3d, Eigen::Vector3d> ImageAxes(
    const Eigen::Vector3d& towards_eye) {
  const Eigen::Vector3d z = -towards_eye;
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  return {x, z.cross(x)};
}

// A view of points (world frame, about target) from towards_eye: the
// camera, its pose and noise as SweepCamera says. pixel_size: the
// orthographic camera's (the image grows to hold the points); the pinhole
// camera is fixed. floor_half: half the floor slab's side, returned.
Json ViewCameraJson(SweepCamera camera,
                    const std::vector<Eigen::Vector3d>& points,
                    const Eigen::Vector3d& target,
                    const Eigen::Vector3d& towards_eye, double pixel_size) {
  Json c;
  if (camera == SweepCamera::kOrthographic) {
    const auto [right, down] = ImageAxes(towards_eye);
    double extent_u = 0.0, extent_v = 0.0, depth = 0.0;
    for (const Eigen::Vector3d& p : points) {
      extent_u = std::max(extent_u, std::abs((p - target).dot(right)));
      extent_v = std::max(extent_v, std::abs((p - target).dot(down)));
      depth = std::max(depth, (p - target).norm());
    }
    const int width = std::max(
        256, 2 * static_cast<int>(std::ceil(1.2 * extent_u / pixel_size)));
    const int height = std::max(
        256, 2 * static_cast<int>(std::ceil(1.2 * extent_v / pixel_size)));
    // The eye beyond everything the view sees; depths start near the
    // nearest floor point seen, so the quantised range fits 16 bits.
    const double view = std::max(width, height) * pixel_size;
    const double distance = 2.0 * (view + depth);
    c = {{"model", "orthographic"},
         {"width", width},
         {"height", height},
         {"pixel_size", pixel_size},
         {"depth_scale", pixel_size / 12.0},
         {"depth_offset", distance - view - depth}};
    const Eigen::Vector3d eye = target + distance * towards_eye;
    c["look_at"] = {{"eye", Point(eye.x(), eye.y(), eye.z())},
                    {"target", Point(target.x(), target.y(), target.z())},
                    {"up", Point(0, 0, 1)}};
  } else {
    const Eigen::Vector3d eye = target + kPinholeDistance * towards_eye;
    c = {{"model", "pinhole"},  {"width", 640},        {"height", 480},
         {"fx", kPinholeFocal}, {"fy", kPinholeFocal}, {"depth_scale", 1.0}};
    c["look_at"] = {{"eye", Point(eye.x(), eye.y(), eye.z())},
                    {"target", Point(target.x(), target.y(), target.z())},
                    {"up", Point(0, 0, 1)}};
  }
  return c;
}

// The floor: a slab whose top is z = 0, wide enough to fill any view here.
Json Floor(double half) {
  return {{"name", "floor"},
          {"type", "box"},
          {"size", Json::array({2 * half, 2 * half, 10.0})},
          {"pose", {{"translate", Point(0, 0, -5)}}}};
}

double FloorHalf(const Json& camera) {
  if (camera["model"] == "pinhole") return 1600.0;
  const double view =
      std::max(camera["width"].get<int>(), camera["height"].get<int>()) *
      camera["pixel_size"].get<double>();
  return 2.0 * view;
}

Json HullObject(const std::string& name,
                const std::vector<Eigen::Vector3d>& points) {
  Json list = Json::array();
  for (const Eigen::Vector3d& p : points)
    list.push_back(Point(p.x(), p.y(), p.z()));
  return {{"name", name}, {"type", "hull"}, {"points", list}};
}

// A crease shape at unit scale (its base about 60 across): hull points,
// and the outward normals and areas of the creased faces.
struct CreaseShapeGeometry {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> crease_normals;
  std::vector<double> crease_areas;
  double azimuth_deg = 0.0;
};

CreaseShapeGeometry MakeCreaseShape(CreaseShape shape, double crease_deg) {
  CreaseShapeGeometry g;
  const double t = crease_deg * kDeg;
  if (shape == CreaseShape::kHouse) {
    // Ridge along x; each roof face turns t / 2 from level.
    const double ly = 60.0, lx = 90.0, h = 27.0;
    const double rise = 0.5 * ly * std::tan(0.5 * t);
    for (double x : {-0.5 * lx, 0.5 * lx}) {
      for (double y : {-0.5 * ly, 0.5 * ly}) {
        g.points.push_back({x, y, 0.0});
        g.points.push_back({x, y, h});
      }
      g.points.push_back({x, 0.0, h + rise});
    }
    for (double side : {-1.0, 1.0}) {
      g.crease_normals.push_back(
          {0.0, side * std::sin(0.5 * t), std::cos(0.5 * t)});
      g.crease_areas.push_back(lx * 0.5 * ly / std::cos(0.5 * t));
    }
    g.azimuth_deg = 30.0;
  } else if (shape == CreaseShape::kHipRoof) {
    // Neighbouring roof faces of slope a meet at t: cos t = cos^2 a.
    const double l = 60.0, h = 24.0;
    const double a = std::acos(std::sqrt(std::cos(t)));
    for (double x : {-0.5 * l, 0.5 * l}) {
      for (double y : {-0.5 * l, 0.5 * l}) {
        g.points.push_back({x, y, 0.0});
        g.points.push_back({x, y, h});
      }
    }
    g.points.push_back({0.0, 0.0, h + 0.5 * l * std::tan(a)});
    const Eigen::Vector3d sides[4] = {
        {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
    for (const Eigen::Vector3d& out : sides) {
      g.crease_normals.push_back(std::sin(a) * out +
                                 std::cos(a) * Eigen::Vector3d::UnitZ());
      g.crease_areas.push_back(l * l / (4.0 * std::cos(a)));
    }
    g.azimuth_deg = 20.0;
  } else {
    // The top's front half (y > 0) falls at t towards +y.
    const double ly = 60.0, lx = 90.0, h = 36.0;
    const double drop = 0.5 * ly * std::tan(t);
    for (double x : {-0.5 * lx, 0.5 * lx}) {
      g.points.push_back({x, -0.5 * ly, 0.0});
      g.points.push_back({x, 0.5 * ly, 0.0});
      g.points.push_back({x, -0.5 * ly, h});
      g.points.push_back({x, 0.0, h});
      g.points.push_back({x, 0.5 * ly, h - drop});
    }
    g.crease_normals.push_back(Eigen::Vector3d::UnitZ());
    g.crease_areas.push_back(lx * 0.5 * ly);
    g.crease_normals.push_back({0.0, std::sin(t), std::cos(t)});
    g.crease_areas.push_back(lx * 0.5 * ly / std::cos(t));
    g.azimuth_deg = 210.0;
  }
  return g;
}

Json Noise(SweepCamera camera, double pixel_size, int model) {
  if (camera == SweepCamera::kOrthographic) {
    return model == 0 ? Json{{"sigma", 0.25 * pixel_size}}
                      : Json{{"sigma", 0.67 * pixel_size}, {"dropout", 0.005}};
  }
  return model == 0
             ? Json{{"sigma_z2", 1.43e-6}, {"dropout", 0.005}, {"mixed", 0.2}}
             : Json{{"sigma_z2", 1.43e-6}};
}

// ---- Random objects (base about 70 across, on z = 0, centred on 0) ----

Json Pose(double turn_deg, double x, double y) {
  return {{"rotate", Json::array({Json{{"z", turn_deg}}})},
          {"translate", Point(x, y, 0)}};
}

Json Polygon(const std::vector<Eigen::Vector2d>& loop) {
  Json list = Json::array();
  for (const Eigen::Vector2d& p : loop) list.push_back(Point2(p.x(), p.y()));
  return list;
}

// An L, T or U outline (CCW), about w by d.
std::vector<Eigen::Vector2d> LetterOutline(int letter, double w, double d,
                                           double bar) {
  using V = Eigen::Vector2d;
  const double x0 = -0.5 * w, x1 = 0.5 * w, y0 = -0.5 * d, y1 = 0.5 * d;
  if (letter == 0) {  // L
    return {V(x0, y0),       V(x1, y0), V(x1, y0 + bar), V(x0 + bar, y0 + bar),
            V(x0 + bar, y1), V(x0, y1)};
  }
  if (letter == 1) {  // T
    const double a = -0.5 * bar, b = 0.5 * bar;
    return {V(a, y0),  V(b, y0),  V(b, y1 - bar),  V(x1, y1 - bar),
            V(x1, y1), V(x0, y1), V(x0, y1 - bar), V(a, y1 - bar)};
  }
  return {V(x0, y0),
          V(x1, y0),
          V(x1, y1),
          V(x1 - bar, y1),  // U
          V(x1 - bar, y0 + bar),
          V(x0 + bar, y0 + bar),
          V(x0 + bar, y1),
          V(x0, y1)};
}

// Objects of one random kind, placed at (x, y) turned by turn_deg.
void AddRandomObject(Random& random, int index, double x, double y,
                     Json& objects) {
  const std::string name = "object" + std::to_string(index);
  const double turn = random.Uniform(0.0, 360.0);
  const int kind = random.Integer(0, 6);
  if (kind == 0 || kind == 1) {  // a box, or a box on a box
    const double sx = random.Uniform(30, 70), sy = random.Uniform(30, 70),
                 sz = random.Uniform(15, 55);
    Json box = {{"name", name},
                {"type", "box"},
                {"size", Json::array({sx, sy, sz})},
                {"pose", Pose(turn, x, y)}};
    box["pose"]["translate"] = Point(x, y, 0.5 * sz);
    objects.push_back(box);
    if (kind == 1) {
      const double tx = random.Uniform(0.3, 0.8) * sx,
                   ty = random.Uniform(0.3, 0.8) * sy,
                   tz = random.Uniform(10, 35);
      Json top = {{"name", name + "_top"},
                  {"type", "box"},
                  {"size", Json::array({tx, ty, tz})},
                  {"pose", Pose(turn, x, y)}};
      top["pose"]["translate"] = Point(x, y, sz + 0.5 * tz);
      objects.push_back(top);
    }
  } else if (kind == 2) {  // a convex prism
    const int n = random.Integer(5, 8);
    const double rx = random.Uniform(18, 35), ry = random.Uniform(18, 35);
    std::vector<double> angles;
    for (int k = 0; k < n; ++k) {
      angles.push_back((k + random.Uniform(0.1, 0.9)) * 2.0 * M_PI / n);
    }
    std::vector<Eigen::Vector2d> loop;
    for (double a : angles)
      loop.emplace_back(rx * std::cos(a), ry * std::sin(a));
    objects.push_back({{"name", name},
                       {"type", "prism"},
                       {"polygon", Polygon(loop)},
                       {"height", random.Uniform(15, 50)},
                       {"pose", Pose(turn, x, y)}});
  } else if (kind == 3) {  // an L, T or U prism
    const double w = random.Uniform(45, 70), d = random.Uniform(45, 70);
    objects.push_back(
        {{"name", name},
         {"type", "prism"},
         {"polygon", Polygon(LetterOutline(random.Integer(0, 2), w, d,
                                           random.Uniform(0.25, 0.4) * w))},
         {"height", random.Uniform(15, 45)},
         {"pose", Pose(turn, x, y)}});
  } else if (kind == 4) {  // stairs: a profile in (y, z) extruded along x
    const int steps = random.Integer(2, 4);
    const double depth = random.Uniform(12, 20), rise = random.Uniform(8, 15);
    const double length = random.Uniform(40, 70);
    std::vector<Eigen::Vector2d> profile = {{0.0, 0.0}, {steps * depth, 0.0}};
    for (int s = steps; s >= 1; --s) {
      profile.emplace_back(s * depth, s * rise);
      profile.emplace_back((s - 1) * depth, s * rise);
    }
    for (Eigen::Vector2d& p : profile) p.x() -= 0.5 * steps * depth;
    Json pose = Pose(turn, x, y);
    // Prism (a, b, c) -> world (c - length / 2, a, b).
    pose["R"] = Json::array({Point(0, 0, 1), Point(1, 0, 0), Point(0, 1, 0)});
    pose["translate"] = Point(x, y, 0);
    Json stairs = {{"name", name},
                   {"type", "prism"},
                   {"polygon", Polygon(profile)},
                   {"height", length},
                   {"pose", pose}};
    // Centre the extrusion on x: shift its profile's start.
    stairs["pose"]["rotate"] = Json::array({Json{{"z", turn}}});
    const Eigen::Vector3d shift =
        Eigen::AngleAxisd(turn * kDeg, Eigen::Vector3d::UnitZ()) *
        Eigen::Vector3d(-0.5 * length, 0, 0);
    stairs["pose"]["translate"] = Point(x + shift.x(), y + shift.y(), 0);
    objects.push_back(stairs);
  } else if (kind == 5) {  // a frame: a rectangle with a rectangular hole
    const double w = random.Uniform(45, 70), d = random.Uniform(45, 70);
    const double bar = random.Uniform(0.2, 0.3) * std::min(w, d);
    using V = Eigen::Vector2d;
    const std::vector<V> outer = {V(-0.5 * w, -0.5 * d), V(0.5 * w, -0.5 * d),
                                  V(0.5 * w, 0.5 * d), V(-0.5 * w, 0.5 * d)};
    const double hx = 0.5 * w - bar, hy = 0.5 * d - bar;
    const std::vector<V> hole = {V(-hx, -hy), V(-hx, hy), V(hx, hy),
                                 V(hx, -hy)};
    objects.push_back({{"name", name},
                       {"type", "extrusion"},
                       {"polygon", Polygon(outer)},
                       {"holes", Json::array({Polygon(hole)})},
                       {"height", random.Uniform(12, 30)},
                       {"pose", Pose(turn, x, y)}});
  } else {  // the hull of random points, resting on the floor
    const int n = random.Integer(8, 24);
    const double rx = random.Uniform(20, 35), ry = random.Uniform(20, 35),
                 h = random.Uniform(20, 55);
    std::vector<Eigen::Vector3d> points;
    for (int k = 0; k < n; ++k) {
      points.push_back({random.Uniform(-rx, rx), random.Uniform(-ry, ry),
                        random.Uniform(0, h)});
    }
    double z_min = points[0].z();
    for (const Eigen::Vector3d& p : points) z_min = std::min(z_min, p.z());
    // A base on the floor: the lowest point's level for all of the first
    // three, so the hull stands on a face.
    for (int k = 0; k < 3; ++k) points[k].z() = z_min;
    for (Eigen::Vector3d& p : points) p.z() -= z_min;
    Json hull = HullObject(name, points);
    hull["pose"] = Pose(turn, x, y);
    objects.push_back(hull);
  }
}

}  // namespace

const char* SweepCameraName(SweepCamera camera) {
  return camera == SweepCamera::kOrthographic ? "orthographic" : "pinhole";
}

const char* CreaseShapeName(CreaseShape shape) {
  switch (shape) {
    case CreaseShape::kHouse:
      return "house";
    case CreaseShape::kHipRoof:
      return "hip";
    case CreaseShape::kChamfer:
      return "chamfer";
  }
  return "?";
}

void CreaseSceneSpec::Check() const {
  if (!(crease_deg > 0.0 && crease_deg <= 45.0)) {
    throw std::invalid_argument("crease scene: crease_deg must be in (0, 45]");
  }
  if (!(face_pixels >= 20.0 && face_pixels <= 40000.0)) {
    throw std::invalid_argument(
        "crease scene: face_pixels must be 20 to 40000");
  }
}

void RandomSceneSpec::Check() const {}

std::string CreaseSceneJson(const CreaseSceneSpec& spec) {
  spec.Check();
  CreaseShapeGeometry g = MakeCreaseShape(spec.shape, spec.crease_deg);
  Random random(spec.seed);
  const double azimuth = g.azimuth_deg + random.Uniform(-5.0, 5.0);
  const Eigen::Vector3d towards_eye = TowardsEye(azimuth, kElevationDeg);
  // The creased faces' mean pixels at unit scale and pixel size.
  double seen = 0.0;
  for (size_t k = 0; k < g.crease_normals.size(); ++k) {
    seen +=
        g.crease_areas[k] * std::max(0.0, g.crease_normals[k].dot(towards_eye));
  }
  seen /= static_cast<double>(g.crease_normals.size());
  double pixel_size = 1.0;
  if (spec.camera == SweepCamera::kOrthographic) {
    pixel_size = std::sqrt(seen / spec.face_pixels);
  } else {
    // The pinhole stays; the object scales (its footprint at the eye's
    // distance).
    const double scale =
        kPinholeDistance / kPinholeFocal * std::sqrt(spec.face_pixels / seen);
    for (Eigen::Vector3d& p : g.points) p *= scale;
  }
  double top = 0.0;
  for (const Eigen::Vector3d& p : g.points) top = std::max(top, p.z());
  const Eigen::Vector3d target(0.0, 0.0, 0.5 * top);
  Json scene;
  scene["comment"] =
      std::string("crease sweep: ") + CreaseShapeName(spec.shape) +
      ", crease " + std::to_string(spec.crease_deg) + " deg, about " +
      std::to_string(static_cast<int>(spec.face_pixels)) + " pixels a face";
  scene["camera"] =
      ViewCameraJson(spec.camera, g.points, target, towards_eye, pixel_size);
  scene["objects"] =
      Json::array({HullObject(CreaseShapeName(spec.shape), g.points),
                   Floor(FloorHalf(scene["camera"]))});
  scene["noise"] = Noise(spec.camera, pixel_size, 0);
  scene["seed"] = spec.seed;
  return scene.dump(1);
}

std::string RandomSceneJson(const RandomSceneSpec& spec) {
  spec.Check();
  Random random(spec.seed * 0x9E3779B97F4A7C15ull + 1);
  // Up to four objects in the cells of a 2 x 2 grid, 80 units a cell.
  const int count = random.Integer(1, 4);
  std::vector<int> cells = {0, 1, 2, 3};
  for (int k = 3; k > 0; --k) std::swap(cells[k], cells[random.Integer(0, k)]);
  Json objects = Json::array();
  const double cell = 80.0;
  for (int k = 0; k < count; ++k) {
    const double x = (cells[k] % 2 - 0.5) * cell * (count > 1);
    const double y = (cells[k] / 2 - 0.5) * cell * (count > 1);
    AddRandomObject(random, k, x + random.Uniform(-5, 5),
                    y + random.Uniform(-5, 5), objects);
  }
  // The pinhole's scenes are twice the size, to fill its wider view.
  const double scale = spec.camera == SweepCamera::kPinhole ? 2.2 : 1.0;
  std::vector<Eigen::Vector3d> extent;
  for (double x : {-1.0, 1.0}) {
    for (double y : {-1.0, 1.0}) {
      for (double z : {0.0, 60.0}) {
        extent.push_back(scale * Eigen::Vector3d(x * cell, y * cell, z));
      }
    }
  }
  if (scale != 1.0) {
    // Scale every object about the floor's centre: positions and sizes.
    for (Json& o : objects) {
      Json& pose = o["pose"];
      for (Json& c : pose["translate"]) c = c.get<double>() * scale;
      if (o.contains("size")) {
        for (Json& c : o["size"]) c = c.get<double>() * scale;
      }
      if (o.contains("height")) o["height"] = o["height"].get<double>() * scale;
      for (const char* key : {"polygon", "points"}) {
        if (!o.contains(key)) continue;
        for (Json& p : o[key]) {
          for (Json& c : p) c = c.get<double>() * scale;
        }
      }
      if (o.contains("holes")) {
        for (Json& hole : o["holes"]) {
          for (Json& p : hole) {
            for (Json& c : p) c = c.get<double>() * scale;
          }
        }
      }
    }
  }
  const Eigen::Vector3d towards_eye =
      TowardsEye(random.Uniform(0.0, 360.0), random.Uniform(35.0, 70.0));
  const double pixel_size = 1.0;
  Json scene;
  scene["comment"] = "random scene, seed " + std::to_string(spec.seed);
  scene["camera"] =
      ViewCameraJson(spec.camera, extent, Eigen::Vector3d(0, 0, 15.0 * scale),
                     towards_eye, pixel_size);
  objects.push_back(Floor(FloorHalf(scene["camera"])));
  scene["objects"] = objects;
  scene["noise"] = Noise(spec.camera, pixel_size, random.Integer(0, 1));
  scene["seed"] = spec.seed;
  return scene.dump(1);
}

std::map<int, double> FaceCreaseAngles(const SynthResult& result) {
  // Per object: each face's normal, and the faces on either side of each
  // edge (keyed by its two vertices, the smaller first).
  std::vector<std::vector<double>> per_object(result.objects.size());
  for (size_t o = 0; o < result.objects.size(); ++o) {
    const Polyhedron& poly = result.objects[o];
    std::vector<Eigen::Vector3d> normal(poly.faces.size());
    std::map<std::pair<int, int>, std::vector<int>> faces_of_edge;
    for (size_t f = 0; f < poly.faces.size(); ++f) {
      normal[f] = FacePlane(poly, static_cast<int>(f)).head<3>();
      std::vector<const std::vector<int>*> loops = {&poly.faces[f].outer};
      for (const auto& hole : poly.faces[f].holes) loops.push_back(&hole);
      for (const std::vector<int>* loop : loops) {
        for (size_t k = 0; k < loop->size(); ++k) {
          const int a = (*loop)[k], b = (*loop)[(k + 1) % loop->size()];
          faces_of_edge[{std::min(a, b), std::max(a, b)}].push_back(
              static_cast<int>(f));
        }
      }
    }
    std::vector<double>& angle = per_object[o];
    angle.assign(poly.faces.size(), 180.0);
    for (const auto& [edge, faces] : faces_of_edge) {
      for (int a : faces) {
        for (int b : faces) {
          if (a == b) continue;
          const double c = std::clamp(normal[a].dot(normal[b]), -1.0, 1.0);
          angle[a] = std::min(angle[a], std::acos(c) / kDeg);
        }
      }
    }
  }
  std::map<int, double> out;
  for (const FaceLabel& label : result.face_labels) {
    if (label.pixels <= 0) continue;
    out[label.label] = per_object[label.object][label.face];
  }
  return out;
}

}  // namespace rangebrep
