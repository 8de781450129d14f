#include "rangebrep/reconstruction.h"

#include <utility>

#include "rangebrep/brep.h"
#include "rangebrep/errors.h"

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

PointGrid UsablePointGrid(const RangeImage& image, const Camera& camera,
                          const std::string& source) {
  PointGrid grid;
  try {
    grid = MakePointGrid(image, camera);
  } catch (const InputError& e) {
    throw InputError(source, e.problem());
  }
  // A well-formed image that measured nothing (a sensor facing the sky):
  // the job cannot be done, but the input is not bad (exit 1, not 2).
  if (grid.CountValid() == 0) {
    throw Failure(source +
                  ": no usable pixel (every depth is missing, masked out or "
                  "not in front of the camera)");
  }
  return grid;
}

PointGrid ReadUsablePointGrid(const std::string& input,
                              const DepthInputOptions& read,
                              std::string* depth_path) {
  const DepthInput depth = ReadDepthInput(input, read);
  *depth_path = depth.depth_path;
  return UsablePointGrid(depth.image, depth.camera, depth.depth_path);
}

CheckedReconstruction ReconstructChecked(PointGrid grid,
                                         const std::string& source,
                                         const ReconstructionOptions& options,
                                         bool triangulate) {
  CheckedReconstruction out;
  out.source = source;
  out.grid = std::move(grid);
  out.result = Reconstruct(out.grid, options);
  const BRep& brep = out.result.exact.brep;
  for (const auto& face : out.result.exact.faces) {
    if (face.dropped_components > 0) {
      out.warnings.push_back(
          source + ": warning: region " + std::to_string(face.label) + ": " +
          std::to_string(face.dropped_components) +
          " part(s) left out (seen nearly edge-on: a corner not in front of "
          "the camera, or loops not simple once rounded)");
    }
  }
  if (brep.faces.empty()) throw Failure(source + ": no planar face found");
  out.mesh = BRepToMesh(brep, &out.face_of_polygon, triangulate);
  const std::string problem =
      CheckBRepMesh(brep, out.mesh, out.face_of_polygon);
  if (!problem.empty()) {
    throw Failure(source + ": the B-rep's mesh fails its check: " + problem);
  }
  return out;
}

CheckedReconstruction ReconstructFile(const std::string& input,
                                      const DepthInputOptions& read,
                                      const ReconstructionOptions& options,
                                      bool triangulate) {
  std::string depth_path;
  PointGrid grid = ReadUsablePointGrid(input, read, &depth_path);
  return ReconstructChecked(std::move(grid), depth_path, options, triangulate);
}

}  // namespace rangebrep
