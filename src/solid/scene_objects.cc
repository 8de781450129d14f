// Objects and the support plane of one view's B-rep (no CGAL: these are
// decisions with a tolerance, made once, before the exact sweep).
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "rangebrep/solid.h"

namespace rangebrep {

void ViewSolidOptions::Check() const {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("view solid options: " + what);
  };
  if (!std::isfinite(far_z) || far_z < 0.0) fail("far_z must be 0 or > 0");
  if (!(min_support_share >= 0.0 && min_support_share <= 1.0)) {
    fail("min_support_share must be in [0, 1]");
  }
  if (!(support_tolerance_px >= 0.0) || !std::isfinite(support_tolerance_px)) {
    fail("support_tolerance_px must be >= 0");
  }
  if (!(jump_margin_px >= 0.0 && jump_margin_px <= 10.0)) {
    fail("jump_margin_px must be in [0, 10]");
  }
  if (unexplained_min_pixels < 1) fail("unexplained_min_pixels must be >= 1");
  if (!(unexplained_sigmas >= 0.0) || !std::isfinite(unexplained_sigmas)) {
    fail("unexplained_sigmas must be >= 0");
  }
}

namespace {

double FootprintAt(const Camera& camera, double z) {
  return camera.IsPinhole() ? z / std::min(camera.fx, camera.fy)
                            : camera.pixel_size;
}

// Whether every vertex of the other faces lies on the outer side of face
// f's plane, or within the tolerance below it.
bool AllOnOuterSide(const BRep& brep, const Camera& camera, int f,
                    double tolerance_px) {
  const BRepFace& face = brep.faces[f];
  for (size_t g = 0; g < brep.faces.size(); ++g) {
    if (static_cast<int>(g) == f) continue;
    std::vector<const BRepLoop*> loops = {&brep.faces[g].outer};
    for (const BRepLoop& hole : brep.faces[g].holes) loops.push_back(&hole);
    for (const BRepLoop* loop : loops) {
      for (int v : loop->vertices) {
        const Eigen::Vector3d& p = brep.vertices[v].point_cam;
        const double side = face.normal_cam.dot(p) + face.d;
        if (side < -tolerance_px * FootprintAt(camera, p.z())) return false;
      }
    }
  }
  return true;
}

}  // namespace

SceneObjects FindSceneObjects(const BRep& brep, const Camera& camera,
                              const ViewSolidOptions& options) {
  options.Check();
  const int n = static_cast<int>(brep.faces.size());
  SceneObjects out;
  out.object_of_face.assign(n, -1);
  if (options.find_support && n > 1) {
    long total = 0;
    int largest = 0;
    for (int f = 0; f < n; ++f) {
      total += brep.faces[f].pixel_count;
      if (brep.faces[f].pixel_count > brep.faces[largest].pixel_count) {
        largest = f;
      }
    }
    if (brep.faces[largest].pixel_count >= options.min_support_share * total &&
        AllOnOuterSide(brep, camera, largest, options.support_tolerance_px)) {
      out.support_face = largest;
    }
  }
  // Faces joined by roof edges, the support left out (union-find).
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&parent](int f) {
    while (parent[f] != f) f = parent[f] = parent[parent[f]];
    return f;
  };
  for (const BRepEdge& edge : brep.edges) {
    if (edge.face_left < 0 || edge.face_right < 0) continue;
    if (edge.face_left == out.support_face ||
        edge.face_right == out.support_face) {
      continue;
    }
    parent[root(edge.face_left)] = root(edge.face_right);
  }
  std::vector<int> object_of_root(n, -1);
  for (int f = 0; f < n; ++f) {
    if (f == out.support_face) continue;
    int& object = object_of_root[root(f)];
    if (object < 0) object = out.objects++;
    out.object_of_face[f] = object;
  }
  return out;
}

}  // namespace rangebrep
