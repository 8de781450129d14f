// The range image's own noise, estimated from the image (DESIGN.md: every
// split and merge is decided against it): depth noise as a function of
// depth and of the surface's slope, with the quantisation step, and how
// planar the image's surfaces are at larger scales than a few pixels.
//
// Depth noise along the ray, per pixel:
//   sigma_z^2 = max(sigma_depth^2 + (sigma_z2 Z^2)^2, q(Z)^2 / 12)
//               + (sigma_lateral g)^2,   q(Z) = max(quantisation,
//                                                   quantisation_z2 Z^2)
// with g the surface's depth change per pixel. sigma_depth is a scanner's
// constant noise (a laser or ABW's structured light); sigma_z2 the growth of
// a triangulation sensor's (a Kinect's) noise with depth; sigma_lateral, in
// pixels, the error of where a pixel samples the surface, which shows as
// depth noise in proportion to the slope (ABW's slanted faces are 1.7 times
// noisier in depth than its frontal ones); q(Z) the depth step, which
// grows as Z^2 where a triangulation sensor's disparity steps were stored
// in finer depth units (a Kinect's steps are Z^2 / 351 m: 5 mm at 1.3 m,
// 70 mm at 5 m), read from the comb of the image's depth histogram.
// Measured on 5 x 5 tiles: each
// tile's plane fit (Z, or 1/Z for a pinhole camera, linear in the pixel)
// leaves residuals of the noise alone; tiles are binned by depth and slope,
// the median of each bin taken (tiles across edges are a minority), and the
// three terms fitted to the bins by non-negative least squares.
//
// Planarity: the rms of plane fits to 8 x 8 and 16 x 16 windows over the
// noise the model predicts for them (median over windows). 1 for ideal
// planes and white noise; above 1 where noise is correlated or surfaces are
// not quite planar at that scale (ABW about 1.2 at 16 pixels, the NYU Kinect
// frames about 2). A region of extent s pixels is "planar within the noise"
// when its rms is at most Planarity(s) times its NormalSigma.
#ifndef RANGEBREP_NOISE_MODEL_H_
#define RANGEBREP_NOISE_MODEL_H_

#include <Eigen/Core>
#include <string>

#include "rangebrep/point_grid.h"

namespace rangebrep {

struct NoiseSums;

struct NoiseModel {
  double sigma_depth = 0.0;    // depth units
  double sigma_z2 = 0.0;       // per depth unit: sigma = sigma_z2 Z^2
  double sigma_lateral = 0.0;  // pixels
  double quantisation = 0.0;   // the depth step (0: none)
  double quantisation_z2 = 0.0;  // per depth unit: the step's growth, q Z^2
  double planarity8 = 1.0;     // rms over the model's noise, 8 px windows
  double planarity16 = 1.0;    // ... 16 px windows
  int tiles = 0;               // 5 x 5 tiles the model was fitted to

  // Depth noise along the ray at depth z on a surface with no slope.
  double DepthSigma(double z) const;
  // The noise of distances from a plane with unit normal normal_cam, at
  // point_cam: the depth noise projected onto the normal, and the lateral
  // noise times the plane's slope.
  double NormalSigma(const Camera& camera, const Eigen::Vector3d& point_cam,
                     const Eigen::Vector3d& normal_cam) const;
  // The same over many points (a region, whose depth and so its noise may
  // vary): from their sums, with the plane's normal and a point (its
  // centroid) for the angle to the ray.
  double NormalSigma(const Camera& camera, const NoiseSums& sums,
                     const Eigen::Vector3d& point_cam,
                     const Eigen::Vector3d& normal_cam) const;
  // DepthSigma(z)^2.
  double DepthVariance(double z) const;
  // The depth step at depth z: max(quantisation, quantisation_z2 z^2).
  double Step(double z) const;
  // How much above the noise a planar surface's rms may be over extent_px
  // pixels (>= 1): planarity8 up to 8 px, planarity16 at 16 px, then
  // growing as it does from 8 to 16 (at most as the square root of the
  // extent).
  double Planarity(double extent_px) const;
  // The largest mean square of distances from their plane that the noise
  // alone gives count independent points spread over extent_px pixels
  // (normal_sigma: NormalSigma over them), at z standard deviations of the
  // chi-square: (normal_sigma Planarity(extent_px))^2 (1 + kModelTolerance +
  // z sqrt(2 / (count - 3))).
  double PlanarLimit(double normal_sigma, double extent_px, int count,
                     double z) const;
  // How well the model's variance is known, relative: on the synthetic
  // scenes its terms come within a few percent of the noise added (a test
  // of 20,000 points must not hinge on the third digit of an estimate).
  static constexpr double kModelTolerance = 0.03;
  // One line: the terms, the quantisation and the planarity.
  std::string Describe() const;
};

// The depths of many points, summed for NoiseModel::NormalSigma: the mean
// of z^2 and z^4 give the mean footprint and depth variance over them.
struct NoiseSums {
  double z2 = 0.0;
  double z4 = 0.0;
  int count = 0;
  void Add(double z) {
    const double z_squared = z * z;
    z2 += z_squared;
    z4 += z_squared * z_squared;
    ++count;
  }
};

struct NoiseModelOptions {
  double max_slant_deg = 75.0;  // tiles seen more obliquely are left out
  int min_tiles_per_bin = 20;
  void Check() const;  // throws std::invalid_argument
};

// From the valid pixels of grid. An image with too few valid tiles (fewer
// than min_tiles_per_bin) gets the quantisation alone.
NoiseModel EstimateNoiseModel(const PointGrid& grid,
                              const NoiseModelOptions& options = {});

}  // namespace rangebrep

#endif  // RANGEBREP_NOISE_MODEL_H_
