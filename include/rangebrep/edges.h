// Pixel-level edge maps and surface normals (thesis 3.2.1, 3.2.3, 3.2.4).
#ifndef RANGEBREP_EDGES_H_
#define RANGEBREP_EDGES_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "rangebrep/point_grid.h"

namespace rangebrep {

// ---- Jump edges (thesis 3.2.1) -------------------------------------------

struct JumpEdgeOptions {
  // A pixel is a jump edge where the Sobel depth gradient (depth change per
  // pixel) exceeds footprint_factor pixel footprints and noise_factor times
  // the image's depth noise, and exceeds the noise threshold plus
  // slope_ratio times the gradient kAside pixels away on either side across
  // it (the smaller of the two): a steep surface has a large gradient
  // everywhere, a depth discontinuity only along a line.
  double footprint_factor = 8.0;
  double noise_factor = 6.0;
  double slope_ratio = 5.0;
  // > 0: a fixed gradient threshold in depth units per pixel instead.
  double threshold_override = 0.0;
  void Check() const;
};

struct JumpEdgeMap {
  int width = 0;
  int height = 0;
  // Sobel depth gradient, depth units per pixel, and its direction (thesis
  // 3.2.1; the direction guides the Hough voting).
  std::vector<float> magnitude;
  // atan2(g_v, g_u), radians, pointing deeper. Computed only where the
  // gradient passes the footprint and noise floors (or threshold_override),
  // which every jump pixel does; 0 elsewhere.
  std::vector<float> direction;
  std::vector<uint8_t> is_jump;  // 1 = jump edge pixel
  double noise_sigma = 0.0;      // estimated depth noise, depth units
};

JumpEdgeMap DetectJumpEdges(const PointGrid& grid,
                            const JumpEdgeOptions& options = {});

// A surface that ends at missing data (background, shadow) ends at a jump
// whose far side is unseen.
struct DataBorderOptions {
  // Missing pixels count as a gap when their 4-connected run has at least
  // this many (dropped pixels and speckle are fewer).
  int min_gap_pixels = 24;
  void Check() const;  // throws std::invalid_argument
};

// 1 = a valid pixel with a 4-neighbour in a gap.
std::vector<uint8_t> FindDataBorder(const PointGrid& grid,
                                    const DataBorderOptions& options = {});

// jumps with the data border's pixels (FindDataBorder) added as jump pixels
// (direction across the border, towards the gap): what the Hough transform
// reads.
JumpEdgeMap WithDataBorder(const JumpEdgeMap& jumps, const PointGrid& grid,
                           const std::vector<uint8_t>& border);

// ---- Surface normals (thesis 3.2.3) --------------------------------------

enum class NormalMethod {
  // Least squares over a window, from integral images (cost independent of
  // the window size), in the image domain where a plane is linear: Z for an
  // orthographic camera, 1/Z for a pinhole. Errors are along the rays, as a
  // range sensor's are.
  kLeastSquares,
  // Central differences of the back-projected points (thesis eq. 3.3).
  kGradient,
};

struct NormalOptions {
  NormalMethod method = NormalMethod::kLeastSquares;
  int window = 15;      // odd, >= 3
  int min_support = 0;  // 0 = half the window's pixels
  void Check() const;
};

struct NormalMap {
  int width = 0;
  int height = 0;
  // Unit normals in the camera frame, turned towards the sensor.
  std::vector<Eigen::Vector3f> normal_cam;
  std::vector<uint8_t> has_normal;  // 0 where no window was usable
};

// Windows take no pixel that is a jump edge or unusable, so no normal is
// computed across a jump.
NormalMap EstimateNormals(const PointGrid& grid, const JumpEdgeMap& jumps,
                          const NormalOptions& options = {});
// The same at several windows (options.window ignored), sharing the work
// that does not depend on the window.
std::vector<NormalMap> EstimateNormals(const PointGrid& grid,
                                       const JumpEdgeMap& jumps,
                                       const NormalOptions& options,
                                       const std::vector<int>& windows);

// ---- Roof edges (thesis 3.2.4) -------------------------------------------

struct RoofEdgeOptions {
  // Compare normals this many pixels apart on either side (0 = half the
  // normal window, so the two windows do not overlap).
  int radius = 0;
  double angle_deg = 14.0;  // roof edge where the largest angle exceeds this
  // Roof pixels within this many pixels of a jump pixel are removed (thesis
  // figure 3.7).
  int jump_clearance = 1;
  void Check() const;
  // How far (in rows and columns) a pixel's roof test reads normals.
  int Reach(int normal_window) const {
    return radius > 0 ? radius
                      : (normal_window / 2 > 1 ? normal_window / 2 : 1);
  }
};

struct RoofEdgeMap {
  int width = 0;
  int height = 0;
  std::vector<float> magnitude_deg;  // largest angle, degrees (to 1e-5)
  std::vector<uint8_t> is_roof_raw;  // before jump suppression
  std::vector<uint8_t> is_roof;      // after
};

RoofEdgeMap DetectRoofEdges(const NormalMap& normals, const JumpEdgeMap& jumps,
                            int normal_window,
                            const RoofEdgeOptions& options = {});
// The same only at the pixels where where (of the image's size) is 1, all
// else 0: normals are read only within options.Reach(normal_window) of them.
RoofEdgeMap DetectRoofEdges(const NormalMap& normals, const JumpEdgeMap& jumps,
                            int normal_window, const RoofEdgeOptions& options,
                            const std::vector<uint8_t>& where);

}  // namespace rangebrep

#endif  // RANGEBREP_EDGES_H_
