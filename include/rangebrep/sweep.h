// Sweeps over generated scenes (scene_families.h): each scene rendered,
// segmented and reconstructed, every true face scored as found or not (by
// the segmentation's labels and by the B-rep rendered back, Hoover et al.
// at 0.8), with its size and its shallowest crease, and tables of faces
// found by crease angle and size.
#ifndef RANGEBREP_SWEEP_H_
#define RANGEBREP_SWEEP_H_

#include <string>
#include <vector>

#include "rangebrep/reconstruction.h"

namespace rangebrep {

struct SweepFace {
  int label = 0;
  int pixels = 0;           // in the true labels image
  double crease_deg = 0.0;  // FaceCreaseAngles
  bool segmented = false;   // a correct detection in the segmentation
  bool in_brep = false;     // ... in the B-rep rendered back
};

struct SweepSceneResult {
  std::string name;
  std::vector<SweepFace> faces;  // every true face the image shows
  // Hoover noise regions of the segmentation and of the B-rep.
  int segmentation_noise = 0;
  int brep_noise = 0;
  int corners = 0;  // visible corners, and those the B-rep has within 3 px
  int corners_found = 0;
  double corner_error_sum_px = 0.0;  // over those found
  bool mesh_valid = false;           // the B-rep's mesh passes CheckBRepMesh
  // What failed (the reconstruction's Failure), "" when it ran.
  std::string failure;
  double ms = 0.0;  // Reconstruct, wall clock
};

// Renders the scene file's text (synth.h), reconstructs it with options and
// scores it; name labels it in tables and messages.
SweepSceneResult RunSweepScene(const std::string& name,
                               const std::string& scene_json,
                               const ReconstructionOptions& options = {});

// Faces found over many scenes, as a Markdown table: a row per crease-angle
// bin (a face's shallowest crease in [lo, next lo)), a column per size bin,
// each cell "B-rep found / faces (segmentation found)".
std::string SweepFaceTable(const std::vector<SweepSceneResult>& scenes,
                           const std::vector<double>& angle_bins_deg,
                           const std::vector<int>& size_bins_px);

// One line of totals: faces of at least min_pixels found (B-rep and
// segmentation), noise regions per scene, corners within 3 px, mean corner
// error, invalid meshes and failures.
std::string SweepSummary(const std::vector<SweepSceneResult>& scenes,
                         int min_pixels);

}  // namespace rangebrep

#endif  // RANGEBREP_SWEEP_H_
