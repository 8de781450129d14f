// Whether a face's loops stay simple once their exact image points are
// rounded to doubles (the B-rep's uv, which the mesh writer triangulates):
// a face seen nearly edge-on can have exact loops whose rounded points
// coincide or whose edges cross. No CGAL here: brep_mesh.cc implements it
// with its double-precision triangulation.
#ifndef RANGEBREP_GEOM_ROUNDED_LOOPS_H_
#define RANGEBREP_GEOM_ROUNDED_LOOPS_H_

#include <Eigen/Core>
#include <vector>

namespace rangebrep::geom {

// loops[k][i]: point i of loop k; a point may be shared by two loops (a
// hole touching the outline) but not repeated within one.
bool RoundedLoopsAreSimple(
    const std::vector<std::vector<Eigen::Vector2d>>& loops);

}  // namespace rangebrep::geom

#endif  // RANGEBREP_GEOM_ROUNDED_LOOPS_H_
