// The whole method (thesis chapter 3): segmentation, then the exact stage,
// from a PointGrid to the B-rep of its visible faces.
#ifndef RANGEBREP_RECONSTRUCTION_H_
#define RANGEBREP_RECONSTRUCTION_H_

#include <string>
#include <vector>

#include "rangebrep/exact_stage.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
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

// The image back-projected through its camera; Failure naming source (the
// file, or what the image is) when no pixel is usable, InputError when the
// sizes disagree.
PointGrid UsablePointGrid(const RangeImage& image, const Camera& camera,
                          const std::string& source);

// Reads input (a depth image with its camera beside it, or an ABW .range)
// and back-projects it: ReadDepthInput, then UsablePointGrid. depth_path
// receives the depth file's path (input may be a prefix).
PointGrid ReadUsablePointGrid(const std::string& input,
                              const DepthInputOptions& read,
                              std::string* depth_path);

// A range image's checked B-rep: what `reconstruct`, `batch` and the Python
// module do.
struct CheckedReconstruction {
  std::string source;  // the depth file read, or what the image is
  PointGrid grid;
  ReconstructionResult result;
  PolygonMesh mesh;  // BRepToMesh of result.exact.brep
  std::vector<int> face_of_polygon;
  std::vector<std::string> warnings;  // each naming the source
};

// Reconstruct, and the B-rep's mesh checked: Failure naming source when no
// planar face is found or the mesh fails its check (CheckBRepMesh).
CheckedReconstruction ReconstructChecked(
    PointGrid grid, const std::string& source,
    const ReconstructionOptions& options = {}, bool triangulate = false);
// ReadUsablePointGrid, then ReconstructChecked.
CheckedReconstruction ReconstructFile(const std::string& input,
                                      const DepthInputOptions& read,
                                      const ReconstructionOptions& options = {},
                                      bool triangulate = false);

}  // namespace rangebrep

#endif  // RANGEBREP_RECONSTRUCTION_H_
