// Internal to src/solid/: a solid's boundary polygons (Nef's facets, those
// with holes triangulated) gathered back into faces with loops: the
// polygons of one plane that share edges are one face, and the edges they
// do not share make its outer loop and its holes.
#ifndef RANGEBREP_SOLID_FACE_LOOPS_H_
#define RANGEBREP_SOLID_FACE_LOOPS_H_

#include <cstddef>
#include <vector>

#include "solid/nef_solid.h"

namespace rangebrep::solid {

struct LoopFace {
  std::vector<std::size_t> outer;               // CCW seen from outside
  std::vector<std::vector<std::size_t>> holes;  // CW seen from outside
  std::vector<std::size_t> polygons;            // of the boundary
};

std::vector<LoopFace> FacesOfBoundary(const Soup& boundary);

}  // namespace rangebrep::solid

#endif  // RANGEBREP_SOLID_FACE_LOOPS_H_
