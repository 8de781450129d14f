// Internal to src/solid/: the convex cells an arrangement of planes cuts a
// box into, exactly, and the union of some of them as a closed surface
// (issue 5: faces of one plane merged, face_merge.cc).
#ifndef RANGEBREP_SOLID_PLANE_CELLS_H_
#define RANGEBREP_SOLID_PLANE_CELLS_H_

#include <array>
#include <utility>
#include <vector>

#include "solid/nef_solid.h"

namespace rangebrep::solid {

using Plane3 = Kernel::Plane_3;

// A cell's corner, with every one of the cell's bounding planes through it.
struct CellCorner {
  Point3 point;
  std::vector<int> planes;  // sorted
};

// A convex cell: its corners, and its bounding planes with the side of each
// it lies on.
struct PlaneCell {
  std::vector<CellCorner> corners;
  std::vector<std::pair<int, CGAL::Oriented_side>> bounds;
};

// The six planes of the box [lo, hi] (integer corners), the first planes of
// every arrangement CutBox takes: x = lo.x, x = hi.x, y = lo.y, ...
std::vector<Plane3> BoxPlanes(const std::array<int, 3>& lo,
                              const std::array<int, 3>& hi);

// The cells of the arrangement of planes[6..] in the box of planes[0..5]
// (BoxPlanes): every plane cuts every cell it crosses, so two cells that
// touch along a plane share the whole facet there, corner for corner.
std::vector<PlaneCell> CutBox(const std::vector<Plane3>& planes,
                              const std::array<int, 3>& lo,
                              const std::array<int, 3>& hi);

// A point in the cell's interior (the mean of its corners).
Point3 InsidePoint(const PlaneCell& cell);

// The cells' facets, each once: its corners (indices into points), CCW
// seen from outside its first cell; its plane (an index into the planes);
// the cells on its two sides (the second SIZE_MAX on the box); its area.
// And each cell's volume. Areas and volumes are doubles, for tolerances.
struct CellFacet {
  std::vector<std::size_t> loop;
  int plane = 0;
  std::size_t cells[2];
  double area = 0.0;
};
struct CellComplex {
  std::vector<Point3> points;
  std::vector<CellFacet> facets;
  std::vector<double> volumes;
};
CellComplex FacetsOfCells(const std::vector<PlaneCell>& cells,
                          const std::vector<Plane3>& planes);

// The boundary of the union of the cells chosen: the facets between a cell
// chosen and one not (or the box), CCW seen from outside; polygon_plane
// (if not null) gets the plane of each polygon.
Soup UnionOfCells(const CellComplex& complex, const std::vector<bool>& chosen,
                  std::vector<int>* polygon_plane);

}  // namespace rangebrep::solid

#endif  // RANGEBREP_SOLID_PLANE_CELLS_H_
