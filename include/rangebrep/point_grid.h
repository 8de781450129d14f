// The organised 3D points of a range image in the camera frame: the input of
// every later stage (DESIGN.md, "Architecture").
#ifndef RANGEBREP_POINT_GRID_H_
#define RANGEBREP_POINT_GRID_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "rangebrep/camera.h"
#include "rangebrep/range_image.h"

namespace rangebrep {

struct PointGrid {
  Camera camera;
  int width = 0;
  int height = 0;
  // Row-major, width * height; point_cam[i] is meaningful where valid[i].
  std::vector<Eigen::Vector3d> point_cam;
  // 1 = measured, inside the region of interest, with positive depth.
  std::vector<uint8_t> valid;
  // The depth's quantisation step (RangeImage::raw_step in depth units; 0:
  // none): the noise a depth map has at least.
  double depth_step = 0.0;

  int Index(int u, int v) const { return v * width + u; }
  int CountValid() const;
  // The smallest and the largest depth of a valid point (0 and 0 if none).
  struct DepthRange {
    double nearest = 0.0;
    double deepest = 0.0;
  };
  DepthRange Depths() const;
  // Depths().deepest.
  double DeepestZ() const;
};

// Back-projects every usable pixel. Throws InputError (with an empty file
// name) if the image and camera sizes differ.
PointGrid MakePointGrid(const RangeImage& image, const Camera& camera);

}  // namespace rangebrep

#endif  // RANGEBREP_POINT_GRID_H_
