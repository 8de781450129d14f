// Internal to src/solid/: planar polygons, holes bridged in, as triangles.
#ifndef RANGEBREP_SOLID_POLYGON_TRIANGLES_H_
#define RANGEBREP_SOLID_POLYGON_TRIANGLES_H_

#include <Eigen/Core>
#include <array>
#include <vector>

namespace rangebrep::solid {

// The triangles (indices into points, oriented as the loop) of a planar
// loop that may be weakly simple: holes joined to the outer loop by cuts
// run once each way (as PolyhedraToMesh and LoadTrueObjects write them).
// The cuts are left out and the rest triangulated in the loop's plane
// (constrained Delaunay, the parts inside an odd number of loops kept).
// Throws std::invalid_argument if the loop's edges cross.
std::vector<std::array<int, 3>> TrianglesOfLoop(
    const std::vector<Eigen::Vector3d>& points, const std::vector<int>& loop);

}  // namespace rangebrep::solid

#endif  // RANGEBREP_SOLID_POLYGON_TRIANGLES_H_
