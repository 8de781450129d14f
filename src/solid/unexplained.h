// Internal to src/solid/: the measured pixels a view's B-rep does not
// explain, grouped into convex patches the view's solid sweeps too (no
// CGAL: decisions with a tolerance, made before the exact sweep).
#ifndef RANGEBREP_SOLID_UNEXPLAINED_H_
#define RANGEBREP_SOLID_UNEXPLAINED_H_

#include <Eigen/Core>
#include <vector>

#include "rangebrep/brep.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/solid.h"

namespace rangebrep::solid {

// A convex patch of the image, swept from depth front_z on: it holds every
// point measured at its pixels.
struct UnexplainedPatch {
  std::vector<Eigen::Vector2d> hull_uv;  // corners, CCW in (u, v)
  double front_z = 0.0;                  // camera depth
  int pixels = 0;  // of its group, on the group's first patch (0 after)
  // Patches of one layer are apart in the image (their sweeps disjoint),
  // so one closed soup holds them all: one Nef construction, one union.
  int layer = 0;
};

// A measured pixel is unexplained where no face but the support plane
// covers it and it is not on the support plane, or where it lies in front
// of the face covering it by more than options.unexplained_sigmas times
// that face's noise (plus the depth step): a face lost or shrunk by the
// segmentation, or fitted behind its points. Groups of at least
// options.unexplained_min_pixels (8-connected) become patches: the convex
// hull of their pixels' squares, split until each hull is not much larger
// than its pixels, in front of the group's nearest point by the same
// tolerance.
std::vector<UnexplainedPatch> FindUnexplainedPatches(
    const BRep& brep, const PointGrid& measured, int support_face,
    const ViewSolidOptions& options);

}  // namespace rangebrep::solid

#endif  // RANGEBREP_SOLID_UNEXPLAINED_H_
