// The boundary representation of the visible faces of a range image
// (thesis 3.2.9): vertices, faces with loops, typed edges. Plain values, no
// CGAL: the exact stage (src/geom/) builds it and hands out its exact
// coordinates as rational strings.
#ifndef RANGEBREP_BREP_H_
#define RANGEBREP_BREP_H_

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "rangebrep/camera.h"
#include "rangebrep/mesh.h"

namespace rangebrep {

struct BRepVertex {
  // Camera frame, each coordinate the exact value rounded once to nearest.
  Eigen::Vector3d point_cam = Eigen::Vector3d::Zero();
  // The exact coordinates as rationals, "p/q" or "p" in lowest terms.
  std::array<std::string, 3> exact_cam;
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // its image point, rounded
};

enum class EdgeKind {
  kConvexRoof,   // two faces meet, the solid angle between them < 180 deg
  kConcaveRoof,  // two faces meet, > 180 deg
  kJump,         // the face ends where it is hidden or turns away
  kBorder,       // the image frame
};
const char* EdgeKindName(EdgeKind kind);  // "convex", "concave", ...

struct BRepEdge {
  int v0 = 0;
  int v1 = 0;
  EdgeKind kind = EdgeKind::kJump;
  // Seen from the sensor, face_left runs along its loop from v0 to v1 and
  // face_right from v1 to v0; -1 where no face does (jump, border).
  int face_left = -1;
  int face_right = -1;
};

struct BRepLoop {
  // CCW seen from the sensor for an outer loop (the face's outward normal
  // points at the camera), CW for a hole; edges[k] joins vertices[k] and
  // vertices[k + 1] (cyclically).
  std::vector<int> vertices;
  std::vector<int> edges;
};

struct BRepFace {
  // n . X + d = 0 with n the unit outward normal (towards the sensor), camera
  // frame; the exact plane the vertices lie on, rounded.
  Eigen::Vector3d normal_cam = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  int region_label = 0;  // the segmentation region it comes from
  int pixel_count = 0;   // pixels of that region
  // RMS distance of the region's points from the fitted plane (0 for an
  // exact input): the face's noise.
  double rms_residual = 0.0;
  BRepLoop outer;
  std::vector<BRepLoop> holes;
};

struct BRep {
  std::vector<BRepVertex> vertices;
  std::vector<BRepFace> faces;
  std::vector<BRepEdge> edges;
};

// One polygon per face without holes; a face with holes is cut into simple
// convex polygons along edges between its own vertices, so every OFF reader
// gets it right. With triangulate, every face is cut into triangles (exact
// constrained triangulation, holes respected) for readers that take only
// triangles or fan-triangulate polygons (wrong for a non-convex face).
// Outward (towards the sensor) orientation. face_of_polygon, if given,
// receives the B-rep face of each polygon.
PolygonMesh BRepToMesh(const BRep& brep,
                       std::vector<int>* face_of_polygon = nullptr,
                       bool triangulate = false);

// The mesh checked as a CGAL Surface_mesh: every polygon added (no
// non-manifold or misoriented edge), valid, each polygon's vertices on its
// face's plane (relative 1e-9). "" if it passes, else what is wrong.
std::string CheckBRepMesh(const BRep& brep, const PolygonMesh& mesh,
                          const std::vector<int>& face_of_polygon);

// ASCII PLY of mesh (BRepToMesh of brep) with per-polygon properties (its
// face's plane nx ny nz d, the face's index, region, pixels) and an edge
// element (vertex1, vertex2, kind: 0 convex, 1 concave, 2 jump, 3 border;
// face_left, face_right). Coordinates with 17 significant digits.
std::string BRepToPly(const BRep& brep, const PolygonMesh& mesh,
                      const std::vector<int>& face_of_polygon);

// The B-rep as the text of the thesis's Table 1.1: "N surfaces", then per
// face "on surface k, there are altogether n vertices." and its outer loop
// "in counter-clockwise order" as (x y z) triples (camera frame, 3
// decimals), then each hole's loop, clockwise.
std::string BRepToThesisTable(const BRep& brep);

// Which B-rep face each pixel sees (face index + 1, 0 = none): the faces
// rendered with the camera, front faces only, holes respected.
std::vector<int> RenderBRepLabels(const BRep& brep, const Camera& camera);

// The JSON B-rep: vertices (xyz, exact, uv), faces (plane, region, pixels,
// outer and hole loops as vertex and edge indices), edges (vertices, kind,
// faces on each side).
std::string BRepToJson(const BRep& brep, int indent = 1);

}  // namespace rangebrep

#endif  // RANGEBREP_BREP_H_
