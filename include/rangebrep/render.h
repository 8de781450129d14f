// Renders planar polygons (with holes) into a per-pixel depth and face image
// with a camera: the ground truth of synthetic scenes and the scoring of
// results both come from here, so they agree pixel for pixel.
#ifndef RANGEBREP_RENDER_H_
#define RANGEBREP_RENDER_H_

#include <Eigen/Core>
#include <vector>

#include "rangebrep/camera.h"

namespace rangebrep {

// A planar face in the camera frame: loops[0] the outer boundary, CCW seen
// from outside (the side its outward normal points to), the rest holes.
struct RenderFace {
  std::vector<std::vector<Eigen::Vector3d>> loops;
};

struct RenderOptions {
  // Skip faces whose outward normal does not point at the camera, so a face
  // with the wrong orientation is not seen (FORMAT.md, scoring).
  bool front_faces_only = true;
  // Faces closer than this depth are not drawn (pinhole: points behind the
  // camera cannot be projected).
  double min_depth = 1e-9;
  void Check() const;
};

struct RenderResult {
  int width = 0;
  int height = 0;
  std::vector<double> depth;  // Z of the nearest face at the pixel, NaN none
  std::vector<int> face;      // index into the faces given, -1 none
};

// Each pixel centre's ray is cast against every face (point in polygon in
// the image, even-odd over all loops, so holes come for free); the nearest
// hit wins, ties to the lower face index.
RenderResult RenderFaces(const std::vector<RenderFace>& faces,
                         const Camera& camera,
                         const RenderOptions& options = {});

// Newell's normal of a loop (not normalised; its length is twice the area
// for a planar loop). Zero for a degenerate loop.
Eigen::Vector3d NewellNormal(const std::vector<Eigen::Vector3d>& loop);

}  // namespace rangebrep

#endif  // RANGEBREP_RENDER_H_
