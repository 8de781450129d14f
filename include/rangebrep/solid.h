// Closed solids from the B-rep (DESIGN.md "solids"; the thesis's aim of a
// solid model, its abstract): one view's occupied-or-hidden solid, and its
// score against a true object. Built with exact constructions (CGAL Epeck
// and Nef_polyhedron_3, inside src/solid/ only) from the B-rep's exact
// vertices; coordinates are rounded once, at the end.
#ifndef RANGEBREP_SOLID_H_
#define RANGEBREP_SOLID_H_

#include <string>
#include <vector>

#include "rangebrep/brep.h"
#include "rangebrep/camera.h"
#include "rangebrep/mesh.h"
#include "rangebrep/point_grid.h"

namespace rangebrep {

struct ViewSolidOptions {
  // Depth (camera z) of the far bound the faces are swept to; 0: automatic,
  // past the deepest measured point and B-rep vertex by the extent of the
  // objects' vertices, so that an object's hidden back (no deeper behind
  // its front than the scene is wide) lies inside.
  double far_z = 0.0;
  // The support plane (the floor, table or wall the objects stand against)
  // closes them instead of being swept: the face with the most pixels, at
  // least min_support_share of all faces' pixels, whose plane has every
  // other face's vertices on its outer side, within support_tolerance_px
  // pixel footprints at the vertex's depth. false: no support plane.
  bool find_support = true;
  double min_support_share = 0.2;
  double support_tolerance_px = 3.0;
  // A jump edge lies between a face's outermost pixels and the next ones,
  // so the true outline may be up to half a pixel beyond it: with a margin,
  // each face is widened there by this many pixels (along the image axis
  // most across the edge), its strip swept too. 0 by default: on random
  // scenes 0.5 holds barely more of the objects (34 of 35 scenes at 0.99
  // against 33 of 34) at three times the cost (a Nef union per strip).
  double jump_margin_px = 0.0;
  // Measured pixels the B-rep does not explain (no face covers them and
  // they are off the support plane, or they lie in front of their face by
  // more than unexplained_sigmas times its noise) are swept too, in
  // 8-connected groups of at least unexplained_min_pixels, from just in
  // front of their nearest point: the solid then holds what the
  // segmentation lost (a face seen nearly edge-on keeps few pixels). Only
  // where the measured points are given (BuildViewSolid with a PointGrid).
  // On 20 random multi-view scenes the fused solids held at least 0.996 of
  // their objects with groups of 6, 12 or 20 pixels (0.960 without);
  // smaller groups cost more: the six views of ../shared/multiview/mv_box
  // have 13 patches at 6, 4 at 12, none at 20.
  bool sweep_unexplained = true;
  int unexplained_min_pixels = 12;
  double unexplained_sigmas = 3.0;
  // Fill ViewSolid::nef (and FusedSolid::nef): writing the exact solid out
  // costs about a fifth of building it.
  bool keep_nef = false;
  void Check() const;  // throws std::invalid_argument naming the field
};

// The B-rep's faces grouped into objects: the connected parts of the scene
// separated by jump edges (faces joined by roof edges), the support face
// left out.
struct SceneObjects {
  int support_face = -1;            // B-rep face index, -1 for none
  std::vector<int> object_of_face;  // per B-rep face, -1 for the support
  int objects = 0;
};
SceneObjects FindSceneObjects(const BRep& brep, const Camera& camera,
                              const ViewSolidOptions& options = {});

struct ViewSolid {
  // Closed and outward (every polygon CCW seen from outside), camera
  // frame; faces with holes are triangulated.
  PolygonMesh mesh;
  // The exact solid in CGAL's Nef_polyhedron_3 text format (exact
  // rationals), for --nef; empty unless options.keep_nef.
  std::string nef;
  SceneObjects objects;
  double far_z = 0.0;
  double volume = 0.0;  // exact, rounded once; > 0 for an outward solid
  int swept_faces = 0;  // B-rep faces swept (all but the support)
  // Objects whose visible faces do not give one closed swept surface
  // directly (the object hides part of itself, so two of its walls
  // overlap) and were built as the union of one prism per face.
  int objects_by_prisms = 0;
  int jump_strips = 0;  // strips swept beyond jump edges (jump_margin_px)
  // Convex patches of unexplained pixels swept (sweep_unexplained), and
  // the pixels of their groups.
  int unexplained_patches = 0;
  int unexplained_pixels = 0;
};

// The closed solid of space that is either an object or hidden behind it
// from this view: every object's visible faces swept along the camera's
// rays to the far bound (a conservative obstacle: a planner that avoids it
// does not hit the object), clipped by the support plane, all objects'
// solids united. deepest_z: the deepest measured depth (for the automatic
// far bound). Throws std::invalid_argument if options.far_z is not beyond
// every swept vertex.
ViewSolid BuildViewSolid(const BRep& brep, const Camera& camera,
                         double deepest_z,
                         const ViewSolidOptions& options = {});
// The same for the B-rep reconstructed from these measured points (its
// camera, deepest depth, and the pixels the B-rep leaves unexplained).
ViewSolid BuildViewSolid(const BRep& brep, const PointGrid& measured,
                         const ViewSolidOptions& options = {});

// A solid scored against the true object (both closed, outward meshes in
// one frame), exactly (Nef polyhedra of the meshes' triangles).
struct SolidScore {
  bool closed = false;  // every edge of the solid's mesh has two faces
  double volume = 0.0;
  double true_volume = 0.0;
  double common_volume = 0.0;  // of solid and truth
  double iou = 0.0;            // common / (volume + true - common)
  double contained = 0.0;      // common / true: share of the truth inside
};
SolidScore ScoreSolid(const PolygonMesh& solid, const PolygonMesh& truth);

}  // namespace rangebrep

#endif  // RANGEBREP_SOLID_H_
