// Pictures of every intermediate map of the segmentation, the thesis's
// figures 4.1 to 4.22 for any input.
#ifndef RANGEBREP_DEBUG_IMAGES_H_
#define RANGEBREP_DEBUG_IMAGES_H_

#include <string>

#include "rangebrep/point_grid.h"
#include "rangebrep/segmentation.h"

namespace rangebrep {

// Writes into dir (created if missing): depth.png, jump_edges.png,
// roof_edges_raw.png, roof_edges.png, normals.png, hough_lines.png,
// regions_seeded.png, regions_shrunk.png, regions.png.
void WriteSegmentationDebug(const std::string& dir, const PointGrid& grid,
                            const SegmentationResult& result);

}  // namespace rangebrep

#endif  // RANGEBREP_DEBUG_IMAGES_H_
