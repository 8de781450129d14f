#include "rangebrep/reconstruction.h"

namespace rangebrep {

void ReconstructionOptions::Check() const {
  segmentation.Check();
  exact.Check();
}

ExactStageInput MakeExactStageInput(const PointGrid& grid,
                                    const SegmentationResult& segmentation) {
  const Segmentation& seg = segmentation.segmentation;
  ExactStageInput input;
  input.camera = grid.camera;
  input.width = seg.width;
  input.height = seg.height;
  input.labels = seg.labels;
  for (const Region& region : seg.regions) {
    input.faces.push_back({region.label, region.plane.normal_cam,
                           region.plane.d, region.pixel_count,
                           region.rms_residual});
  }
  input.adjacency = segmentation.adjacency;
  for (const JumpLine& line : segmentation.jump_lines) {
    input.jump_lines.push_back({line.line_uv, line.face_label});
  }
  return input;
}

ReconstructionResult Reconstruct(const PointGrid& grid,
                                 const ReconstructionOptions& options) {
  options.Check();
  ReconstructionResult result;
  result.segmentation = SegmentPointGrid(grid, options.segmentation);
  result.exact =
      BuildBRep(MakeExactStageInput(grid, result.segmentation), options.exact);
  return result;
}

}  // namespace rangebrep
