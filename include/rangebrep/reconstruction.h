// The whole method (thesis chapter 3): segmentation, then the exact stage,
// from a PointGrid to the B-rep of its visible faces.
#ifndef RANGEBREP_RECONSTRUCTION_H_
#define RANGEBREP_RECONSTRUCTION_H_

#include "rangebrep/exact_stage.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/segmentation.h"

namespace rangebrep {

struct ReconstructionOptions {
  SegmentationOptions segmentation;
  ExactStageOptions exact;
  void Check() const;  // throws std::invalid_argument naming the field
};

struct ReconstructionResult {
  SegmentationResult segmentation;
  ExactStageResult exact;
  double TotalMs() const {
    return segmentation.timings.TotalMs() + exact.milliseconds;
  }
};

// The exact stage's input from a segmentation: its labels, each region's
// fitted plane, the adjacency and the jump lines that bound a face.
ExactStageInput MakeExactStageInput(const PointGrid& grid,
                                    const SegmentationResult& segmentation);

ReconstructionResult Reconstruct(const PointGrid& grid,
                                 const ReconstructionOptions& options = {});

}  // namespace rangebrep

#endif  // RANGEBREP_RECONSTRUCTION_H_
