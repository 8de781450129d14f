// Internal to src/solid/: faces of a fused solid that lie on one plane up
// to the views' noise made faces of one plane (issue 5). Each view fits
// its own plane to a face, so the intersection of the views' solids has,
// where the object has one face, a patchwork of facets on planes a fraction
// of a degree apart. Their consensus planes, with the solid's other planes,
// cut space into convex cells (an arrangement of planes); the cells whose
// centre lies in the solid make the merged solid. Where every facet's
// plane is kept, the cells make up the solid exactly.
#ifndef RANGEBREP_SOLID_FACE_MERGE_H_
#define RANGEBREP_SOLID_FACE_MERGE_H_

#include <cstddef>
#include <vector>

#include "solid/nef_solid.h"

namespace rangebrep::solid {

struct FaceMergeOptions {
  // Facets sharing an edge whose normals are within max_angle_deg of their
  // group's (area-weighted) normal are taken for one face. Distinct faces
  // of a polyhedron meet at far larger angles; one face seen from several
  // views is fitted a fraction of a degree apart.
  double max_angle_deg = 3.0;
  // Facets that share no edge are one face's too where their normals are
  // within max_angle_deg and each group's centroid lies within max_offset
  // (world units: a few times the views' noise) of the other's plane.
  double max_offset = 0.0;
  // Planes no view measured (sides of the sweeps: what no view saw, or the
  // edges of swept patches) cut the cells only where their facets are at
  // least this share of their part's area; smaller ones are slivers.
  double min_unseen_area_share = 0.01;
  // A plane whose faces in the merged solid are less than this share of
  // its part's area is left out (the cells along it are slivers).
  double min_face_area_share = 0.0005;
  // A cell of less than this share of its part's volume takes the side (in
  // or out) of the neighbour it shares most area with: cells that thin are
  // slivers along lines where planes meet at small angles.
  double min_cell_volume_share = 1e-5;
  // A connected part is left unmerged where its merged volume differs from
  // its volume by more than max_volume_change of it, or a corner of either
  // lies further than max_distance_share of its size (the diagonal of its
  // box) from the other's surface.
  double max_volume_change = 0.01;
  double max_distance_share = 0.01;
};

// A plane of the merged solid that replaces several of the solid's planes.
struct MergedPlane {
  Kernel::Plane_3 plane;
  std::vector<std::size_t> polygons;  // of the boundary it was fitted to
};

struct FaceMerge {
  NefSolid solid;
  std::vector<MergedPlane> planes;  // planes of several facets' planes
  int parts = 0;                    // connected parts of the solid
  int parts_kept = 0;               // of those, left unmerged
};

// The solid with its faces merged; boundary is solid.Boundary(), on_seen
// whether each of its polygons lies on a plane a view measured (a face of
// its B-rep or its support plane).
FaceMerge MergeFacesOnOnePlane(const NefSolid& solid, const Soup& boundary,
                               const std::vector<bool>& on_seen,
                               const FaceMergeOptions& options = {});

}  // namespace rangebrep::solid

#endif  // RANGEBREP_SOLID_FACE_MERGE_H_
