// Isolated wrong depths (structured-light decoding errors, mixed pixels at
// jumps) found before the edge maps, so that they make no jump edges of
// their own and break no region apart.
#ifndef RANGEBREP_DESPECKLE_H_
#define RANGEBREP_DESPECKLE_H_

#include <cstdint>
#include <vector>

#include "rangebrep/point_grid.h"

namespace rangebrep {

struct DespeckleOptions {
  // A pixel is speckle when its depth differs from the median depth of its
  // 3x3 neighbourhood by more than this many pixel footprints: twice a jump
  // edge's threshold, since a speckle is a jump up and straight back down.
  double footprint_factor = 16.0;
  // The median needs at least this many valid pixels of the nine.
  int min_valid = 6;
  bool enabled = true;
  void Check() const;
};

// 1 where a valid pixel is speckle. On a plane the median of a 3x3 window
// is the centre's own depth, however steep the plane, so only depths that
// fit none of their neighbours are taken.
std::vector<uint8_t> FindSpeckle(const PointGrid& grid,
                                 const DespeckleOptions& options = {});

// The grid with the speckle pixels made invalid.
PointGrid WithoutSpeckle(const PointGrid& grid,
                         const std::vector<uint8_t>& speckle);

}  // namespace rangebrep

#endif  // RANGEBREP_DESPECKLE_H_
