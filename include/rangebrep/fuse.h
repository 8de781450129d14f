// The complete B-rep of an object from several posed views (issue 5; the
// thesis's "ultimate aim", its chapter 5): each view's occupied-or-hidden
// solid, moved into the world frame exactly, intersected over all views.
#ifndef RANGEBREP_FUSE_H_
#define RANGEBREP_FUSE_H_

#include <string>
#include <vector>

#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/reconstruction.h"
#include "rangebrep/solid.h"

namespace rangebrep {

struct FuseOptions {
  ReconstructionOptions reconstruction;  // for Fuse, which reconstructs
  ViewSolidOptions solid;
  // A view disagrees with the others where the faces it shares with them
  // lie off their planes by more than disagreement_sigmas times the faces'
  // noise (the median over its shared faces; a pose or camera that is
  // off). It is reported (FusedView::disagrees) and, unless
  // keep_disagreeing, left out of the intersection: a view that is off
  // would cut the object.
  // With true poses the median is about 0.01 (the planes are fitted to many
  // points); a view turned by 0.1 degree about its centre is at 1.4 in the
  // test scenes, and already takes the fused solid from 0.9996 of the
  // object to 0.988.
  double disagreement_sigmas = 1.0;
  bool keep_disagreeing = false;
  // Faces of one plane, seen from several views, made one face: where the
  // intersection's facets that share an edge have normals within
  // merge_max_angle_deg of their group's, one consensus plane replaces
  // theirs (the cells of an arrangement of the planes that lie in the
  // intersection make the fused solid). A part whose volume that would
  // change by more than 1% is left as the intersection made it.
  bool merge_faces = true;
  double merge_max_angle_deg = 3.0;
  void Check() const;  // throws std::invalid_argument naming the field
};

struct FusedFace {
  std::vector<int> vertices;            // its outer loop, CCW seen from outside
  std::vector<std::vector<int>> holes;  // its inner loops, CW
  // Views whose reconstructed faces lie on this face's plane (exactly), and
  // views whose support plane it lies on (the floor closing the object).
  std::vector<int> seen_by;
  std::vector<int> support_of;
};

struct FusedEdge {
  int v0 = 0;
  int v1 = 0;
  // Faces that run along it from v0 to v1 (left) and from v1 to v0 (right);
  // one each on a closed, manifold solid.
  std::vector<int> faces_left;
  std::vector<int> faces_right;
};

struct FusedView {
  std::string depth_path;
  int faces = 0;    // of its B-rep
  int objects = 0;  // swept
  bool support = false;
  double milliseconds = 0.0;  // reconstruction and solid
  // Its faces paired with other views' faces on one plane, their median
  // distance from those planes in noise units, and the verdict.
  int shared_faces = 0;
  double offset_sigmas = 0.0;
  bool disagrees = false;
  bool used = true;  // in the intersection
};

struct FusedSolid {
  // World frame, each coordinate the exact value rounded once.
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::string, 3>> exact_vertices;  // rationals
  std::vector<FusedFace> faces;
  std::vector<FusedEdge> edges;  // of the faces' loops
  // The faces as simple polygons (those with holes triangulated): Mesh().
  std::vector<std::vector<int>> polygons;
  std::string nef;  // CGAL Nef_polyhedron_3 text, exact (if keep_nef)
  double volume = 0.0;
  // Consensus planes that replaced several facets' planes, and connected
  // parts left unmerged (FuseOptions::merge_faces).
  int merged_planes = 0;
  int unmerged_parts = 0;
  std::vector<FusedView> views;
  double fuse_milliseconds = 0.0;  // the intersections and the B-rep
  PolygonMesh Mesh() const;
};

// Reconstructs every view, builds its solid, and intersects them. Throws
// InputError for a bad depth or camera file (naming it).
FusedSolid Fuse(const std::vector<PosedView>& views,
                const FuseOptions& options = {});

// The same from views already reconstructed: each one's B-rep, camera,
// deepest measured depth and pose (depth_path only names it), and its
// measured points where at hand (the pixels the B-rep leaves unexplained
// are swept too: ViewSolidOptions::sweep_unexplained).
struct ReconstructedView {
  BRep brep;
  Camera camera;
  double deepest_z = 0.0;
  PointGrid measured;  // empty (width 0): none
  PosedView pose;
  double milliseconds = 0.0;  // its reconstruction, for the report
};
FusedSolid FuseReconstructed(const std::vector<ReconstructedView>& views,
                             const FuseOptions& options = {});

// The fused B-rep as JSON: vertices (xyz, exact), faces (loop, holes,
// seen_by, support_of), edges (vertices, faces on each side), views (depth
// file, faces, objects, support found, milliseconds, shared faces, offset in
// noise units, disagrees, used).
std::string FusedSolidToJson(const FusedSolid& solid, int indent = 1);
// The fused B-rep as STEP: its faces with their holes, a closed solid
// (rangebrep/step.h; Failure when this build has no OpenCASCADE).
std::string FusedSolidToStep(const FusedSolid& solid, const std::string& name);

}  // namespace rangebrep

#endif  // RANGEBREP_FUSE_H_
