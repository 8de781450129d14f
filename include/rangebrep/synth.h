// The synthetic renderer: a scene description (polyhedra, camera, noise)
// into the file set of scenes/FORMAT.md, with exact ground truth.
//
// Scene file (JSON), `rangebrep synth SCENE.json -o PREFIX`:
//
//   {
//     "camera": {                       // FORMAT.md camera fields
//       "model": "pinhole", "width": 320, "height": 240,
//       "cx": 159.5, "cy": 119.5,       // optional: default (size - 1) / 2
//       "fx": 262.5, "fy": 262.5,       // pinhole; orthographic: pixel_size
//       "depth_scale": 1.0, "depth_offset": 0.0,   // offset optional
//       // Optional pose, camera-to-world; world = camera frame without one.
//       "look_at": {"eye": [0, -700, 700], "target": [0, 0, 0],
//                   "up": [0, 0, 1]}
//       // or "pose": {"R": [[...], [...], [...]] (rows), "t": [x, y, z]}
//       //   with X_world = R X_cam + t (R must be a rotation).
//     },
//     "objects": [                      // all in the world frame
//       {"name": "box", "type": "box", "size": [80, 60, 50],
//        "pose": {"rotate": [{"z": -125}, {"x": 10}],
//                 "translate": [0, 0, 25]}},
//       {"name": "hex", "type": "prism", "polygon": [[x, y], ...],
//        "height": 40},                 // polygon CCW, extruded z = 0..height
//       {"name": "frame", "type": "extrusion", "polygon": [[x, y], ...],
//        "holes": [[[x, y], ...], ...], "height": 20},
//       {"name": "gem", "type": "hull", "points": [[x, y, z], ...]},
//       {"name": "part", "type": "off", "file": "part.off"}  // beside scene
//     ],
//     "noise": {"sigma": 0.2, "sigma_z2": 1.43e-6, "dropout": 0.01,
//               "mixed": 0.3},          // all optional, default 0
//     "seed": 1,                        // optional, default 0
//     "mask": {"type": "rect", "rect": [u0, v0, u1, v1]}  // optional
//     //   or {"type": "objects", "dilate": 2, "names": ["box"]}
//   }
//
// Unknown keys are refused (typos), except "comment" at any level. Masks:
// "rect" is inclusive pixel bounds; "objects" is the pixels that see the
// named objects (all when no names), dilated by a (2 dilate + 1) square.
// See data/*.scene.json for examples.
//
// Shapes: a box is centred on its origin (vertices +-size/2, the first four
// at z = -sz/2 in the order (-,-), (+,-), (+,+), (-,+)); a prism and an
// extrusion put their bottom cap at z = 0 and their top at z = height; a
// hull's faces are its coplanar hull triangles merged; an OFF file must be a
// closed, consistently oriented polygonal mesh (inward meshes are refused).
// Pose: X_world = translate + Rot(rotate) R X_object, R (3x3 rows) first,
// then each {"axis": degrees} of `rotate` in turn about the world axes.
//
// Noise, per pixel: sigma_total = sqrt(sigma^2 + (sigma_z2 Z^2)^2). A pixel
// beside a depth jump (4-neighbours on different faces whose depths differ
// by more than kMixedJumpFootprints pixel footprints) becomes, with
// probability `mixed`, the blend (1 - w) Z + w Z_neighbour, w uniform in
// [0, 1), with the neighbour across the largest jump. Then Gaussian noise,
// quantisation raw = round((Z - depth_offset) / depth_scale), clamped below
// to 1; raw > 65535 (beyond the sensor's range) or Z - depth_offset < 0
// gives no measurement (raw 0, label 0). Last, dropout: raw 0 with
// probability `dropout`. Dropped pixels keep their label, as the shared
// scene set does: the labels image is the true face seen at each pixel.
// Random numbers come from std::mt19937_64(seed), five draws per pixel in
// row-major order, with our own uniform and Box-Muller transforms, so the
// same scene and seed give the same bytes on every standard library.
//
// Ground truth (NAME.gt.json, keys as in the shared scene set): objects in
// the camera frame, faces numbered consecutively over the objects in scene
// order (label = that number + 1); an object with holed faces also gets
// "holes": [[face, [loop, ...]], ...]. A visible corner is a vertex inside
// the image, in front of the camera, with at least one seen face of its
// object meeting there, whose segment to the sensor crosses no face that is
// not incident to it. NAME.gt.off bridges a face's holes into its one loop
// (see PolyhedraToMesh).
#ifndef RANGEBREP_SYNTH_H_
#define RANGEBREP_SYNTH_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "rangebrep/camera.h"
#include "rangebrep/mesh.h"

namespace rangebrep {

// One planar face: an outer loop of vertex indices, CCW seen from outside,
// and holes, each CW seen from outside (so every edge of a closed
// polyhedron is run once in each direction).
struct PolyFace {
  std::vector<int> outer;
  std::vector<std::vector<int>> holes;
};

// A closed polyhedron with planar faces.
struct Polyhedron {
  std::string name;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<PolyFace> faces;

  int CountHoles() const;
};

// Throws std::invalid_argument naming the first problem: an index out of
// range, a loop of fewer than 3 vertices or with a repeated vertex, a
// degenerate or non-planar face, an edge not shared by exactly two loops in
// opposite directions (not closed or not consistently oriented), or a
// negative volume (faces oriented inward). Non-finite coordinates too.
void CheckPolyhedron(const Polyhedron& polyhedron);

// The unit outward normal n and d with n.X + d = 0 of a face (Newell's
// normal of the outer loop).
Eigen::Vector4d FacePlane(const Polyhedron& polyhedron, int face);

// X' = rotation X + translation for every vertex.
Polyhedron TransformPolyhedron(const Polyhedron& polyhedron,
                               const Eigen::Matrix3d& rotation,
                               const Eigen::Vector3d& translation);

// Shapes (see the scene format above). Throw std::invalid_argument on
// degenerate input (non-positive sizes, polygons with fewer than 3 vertices,
// zero area, self-intersecting or with holes outside them, all hull points
// coplanar).
Polyhedron MakeBox(const Eigen::Vector3d& size);
Polyhedron MakePrism(const std::vector<Eigen::Vector2d>& polygon,
                     double height);
Polyhedron MakeExtrusion(const std::vector<Eigen::Vector2d>& polygon,
                         const std::vector<std::vector<Eigen::Vector2d>>& holes,
                         double height);
// Convex hull (CGAL) with coplanar hull triangles merged into polygonal faces
// by exact predicates on the given coordinates; vertices strictly inside a
// face's edge are dropped.
Polyhedron MakeConvexHull(const std::vector<Eigen::Vector3d>& points);
// A polyhedron from a polygonal mesh (faces without holes).
Polyhedron PolyhedronFromMesh(const PolygonMesh& mesh);

// The polyhedra as one polygonal mesh. A face with holes is bridged into a
// single weakly simple loop: each hole joined to the outer loop by a cut run
// in both directions (so its two end vertices appear twice in the loop).
PolygonMesh PolyhedraToMesh(const std::vector<Polyhedron>& polyhedra);

struct SceneNoise {
  double sigma = 0.0;     // Gaussian depth noise, scene units
  double sigma_z2 = 0.0;  // depth-dependent: sigma = sigma_z2 * Z^2
  double dropout = 0.0;   // probability a pixel is lost
  double mixed = 0.0;     // probability a pixel beside a jump is mixed
  bool Any() const {
    return sigma > 0 || sigma_z2 > 0 || dropout > 0 || mixed > 0;
  }
};

struct SceneMask {
  enum class Kind { kNone, kRect, kObjects };
  Kind kind = Kind::kNone;
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;  // kRect: inclusive pixel bounds
  int dilate = 0;                        // kObjects: square, in pixels
  std::vector<std::string> names;        // kObjects: empty = all objects
};

struct Scene {
  std::string path;  // for messages; "" for a scene made in code
  Camera camera;
  // Camera-to-world pose: X_world = camera_rotation X_cam + camera_position.
  Eigen::Matrix3d camera_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d camera_position = Eigen::Vector3d::Zero();
  std::vector<Polyhedron> objects;  // world frame, posed
  SceneNoise noise;
  uint64_t seed = 0;
  SceneMask mask;
};

// Reads and checks a scene file (format above). Throws InputError(path,
// problem) for unreadable files, bad JSON, missing or mistyped fields,
// non-finite numbers, degenerate shapes, an object behind the camera, ...
Scene ReadSceneJson(const std::string& path);
// The same from text; `path` names the file in messages and is the folder
// OFF files are found relative to.
Scene SceneFromJsonText(const std::string& text, const std::string& path);
// Checks a scene made in code the same way: InputError(scene.path, problem)
// for a bad camera, no objects, a bad polyhedron, an object wholly behind
// the camera (Z <= 0 at every vertex), bad noise or mask values.
void CheckScene(const Scene& scene);

// Depth jumps for mixed pixels: neighbours on different faces whose true
// depths differ by more than this many pixel footprints.
constexpr double kMixedJumpFootprints = 8.0;

struct SynthOptions {
  bool add_noise = true;  // false: only quantisation (a clean image)
  int64_t seed = -1;      // >= 0 replaces the scene's seed
  void Check() const;     // throws std::invalid_argument
};

// A face seen in the labels image.
struct FaceLabel {
  int label = 0;  // global face index + 1
  int object = 0;
  int face = 0;
  Eigen::Vector4d plane;  // unit outward n and d, n.X + d = 0, camera frame
  int pixels = 0;
};

struct VisibleCorner {
  int object = 0;
  int vertex = 0;
  Eigen::Vector3d xyz;  // camera frame
  Eigen::Vector2d uv;
  std::vector<int> labels;  // seen faces of its object meeting there, sorted
};

struct SynthResult {
  Camera camera;
  SceneNoise noise;  // what was added (zero when options.add_noise is off)
  std::vector<Polyhedron> objects;  // camera frame
  SceneMask mask;
  int width = 0;
  int height = 0;
  std::vector<uint16_t> depth_raw;     // the depth image, 0 = no measurement
  std::vector<uint16_t> labels;        // 0 = no face, else global face + 1
  std::vector<uint8_t> mask_image;     // 255 = region of interest; empty: none
  std::vector<double> true_depth;      // noiseless Z per pixel, NaN = none
  std::vector<FaceLabel> face_labels;  // by label
  std::vector<VisibleCorner> visible_corners;  // by object, then vertex
  int face_count = 0;                          // over all objects
};

// Renders the scene with rangebrep::RenderFaces (front faces only) and
// computes its ground truth. Throws std::invalid_argument for bad options.
SynthResult RenderScene(const Scene& scene, const SynthOptions& options = {});

// NAME.gt.json text (keys and order of the shared scene set) and the
// polyhedra as the NAME.gt.off mesh.
std::string GroundTruthJsonText(const SynthResult& result);
PolygonMesh GroundTruthMesh(const SynthResult& result);

// PREFIX.depth.png, .camera.json, .labels.png, .gt.json, .gt.off and
// .mask.png (when there is a mask). The text files are made before the
// first file is written and each file is written atomically; if one fails,
// those already written by this call are removed. Creates PREFIX's folder if
// missing.
// Throws InputError when a file cannot be written.
void WriteSynthResult(const std::string& prefix, const SynthResult& result);

}  // namespace rangebrep

#endif  // RANGEBREP_SYNTH_H_
