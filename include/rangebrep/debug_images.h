// Pictures of every intermediate map of the segmentation, the thesis's
// figures 4.1 to 4.22 for any input.
#ifndef RANGEBREP_DEBUG_IMAGES_H_
#define RANGEBREP_DEBUG_IMAGES_H_

#include <string>

#include "rangebrep/point_grid.h"
#include "rangebrep/reconstruction.h"
#include "rangebrep/segmentation.h"

namespace rangebrep {

// Writes into dir (created if missing): depth.png, speckle.png, noise.png
// and noise.txt (the image's noise model, NoiseModel::Describe, and each
// pixel's depth noise), jump_edges.png, roof_edges_raw.png, roof_edges.png,
// normals.png, hough_lines.png, regions_seeded.png, regions_shrunk.png,
// regions.png.
void WriteSegmentationDebug(const std::string& dir, const PointGrid& grid,
                            const SegmentationResult& result);

// The segmentation's pictures and the exact stage's: brep_edges.png (the
// B-rep's edges over the regions: convex red, concave blue, jump yellow,
// border grey) and vertices.png (every face's candidate vertices by the
// thesis's classes, 3.2.8: valid I green, valid II cyan, on an edge yellow,
// inside blue, outside red).
void WriteReconstructionDebug(const std::string& dir, const PointGrid& grid,
                              const ReconstructionResult& result);

}  // namespace rangebrep

#endif  // RANGEBREP_DEBUG_IMAGES_H_
