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
    ExactStageInput::Line out{line.line_uv, line.face_label, line.start_uv,
                              line.end_uv};
    // A line fitted to the last valid pixels before missing data runs
    // through their centres; the surface ends half a pixel further, between
    // them and the first missing pixel (on the line's far side, a*u + b*v +
    // c > 0, with a^2 + b^2 = 1).
    int at_border = 0;
    for (int pixel : line.pixels) at_border += segmentation.data_border[pixel];
    if (2 * at_border > static_cast<int>(line.pixels.size())) {
      out.line_uv.z() -= 0.5;
      const Eigen::Vector2d shift = 0.5 * line.line_uv.head<2>();
      out.start_uv += shift;
      out.end_uv += shift;
    }
    input.jump_lines.push_back(out);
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
