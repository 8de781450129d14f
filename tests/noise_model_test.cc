// The noise model estimated from images of known noise (noise_model.h).
#include "rangebrep/noise_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "grid_fixture.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::Grid;
using ::rangebrep::testing::OrthoCamera;
using ::rangebrep::testing::PinholeCamera;

// A plane z = base + a u + b v seen orthographically, with Gaussian noise
// of sigma and depth quantised to step.
PointGrid OrthoPlane(double sigma, double step, double a = 0.2, double b = 0.1,
                     uint32_t seed = 1) {
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  return Grid(OrthoCamera(200, 150, 1.0, step), [&](int u, int v) {
    const double z = 100.0 + a * u + b * v + noise(random);
    return step > 0 ? std::round(z / step) * step : z;
  });
}

TEST(NoiseModel, ConstantNoiseOfAFlatScanIsFound) {
  for (double sigma : {0.1, 0.4, 1.5}) {
    const NoiseModel model = EstimateNoiseModel(OrthoPlane(sigma, 1e-4));
    EXPECT_NEAR(model.DepthSigma(100.0), sigma, 0.05 * sigma) << sigma;
    EXPECT_NEAR(model.DepthSigma(150.0), sigma, 0.05 * sigma) << sigma;
    EXPECT_NEAR(model.planarity8, 1.0, 0.06) << sigma;
    EXPECT_NEAR(model.planarity16, 1.0, 0.06) << sigma;
    EXPECT_GT(model.tiles, 1000);
  }
}

TEST(NoiseModel, QuantisationIsTheFloor) {
  // Noise far under the step: the residuals are the rounding's.
  const NoiseModel model = EstimateNoiseModel(OrthoPlane(0.01, 1.0));
  EXPECT_DOUBLE_EQ(model.quantisation, 1.0);
  EXPECT_NEAR(model.DepthSigma(100.0), 1.0 / std::sqrt(12.0), 0.05);
}

// Kinect-like: sigma = k Z^2 on a wall receding from 700 to 1500 units.
TEST(NoiseModel, NoiseGrowingWithDepthIsFound) {
  const double k = 1.43e-6;
  std::mt19937 random(3);
  std::normal_distribution<double> unit(0.0, 1.0);
  Camera camera = PinholeCamera(320, 240, 260.0);
  camera.depth_scale = 1e-3;
  // The plane z = 1000 - 0.8 y: depth grows towards the top of the image.
  const PointGrid grid = Grid(camera, [&](int, int v) {
    const double y_ray = (v - camera.cy) / camera.fy;
    const double z = 1050.0 / (1.0 + 0.8 * y_ray);
    return z + k * z * z * unit(random);
  });
  const NoiseModel model = EstimateNoiseModel(grid);
  for (double z : {800.0, 1000.0, 1400.0}) {
    EXPECT_NEAR(model.DepthSigma(z), k * z * z, 0.12 * k * z * z) << z;
  }
}

// A Kinect's depth comes in disparity steps, z_k = 351.3 m / (1092.5 - k):
// stored in millimetres, the histogram is a comb whose teeth part as Z^2 /
// 351.3 m. The model's step grows so, and its noise is the step's own
// where that is more than the sensor's. A noise-free plane, a comb of its
// own pixels' depths, has no growing step.
TEST(NoiseModel, AKinectsGrowingDepthStepIsFound) {
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  Camera camera = PinholeCamera(320, 240, 260.0);
  camera.depth_scale = 1.0;
  const PointGrid grid = Grid(camera, [&](int, int v) {
    const double y_ray = (v - camera.cy) / camera.fy;
    const double z = 2000.0 / (1.0 + 0.9 * y_ray) + noise(random);
    const double k = std::round(1092.5 - 351300.0 / z);
    return std::round(351300.0 / (1092.5 - k));
  });
  const NoiseModel model = EstimateNoiseModel(grid);
  EXPECT_DOUBLE_EQ(model.quantisation, 1.0);
  EXPECT_NEAR(model.quantisation_z2, 1.0 / 351300.0, 0.15 / 351300.0);
  EXPECT_NEAR(model.Step(3000.0), 25.6, 4.0);
  EXPECT_NEAR(model.DepthSigma(3000.0), 25.6 / std::sqrt(12.0), 1.5);
  EXPECT_NE(model.Describe().find("step 1, growing"), std::string::npos)
      << model.Describe();
  EXPECT_EQ(EstimateNoiseModel(OrthoPlane(1e-6, 0.01)).quantisation_z2, 0.0);
}

// Noise smoothed over a few pixels is correlated: planes of larger windows
// fit it worse than white noise of the same tile residuals would.
TEST(NoiseModel, CorrelatedNoiseShowsInThePlanarity) {
  std::mt19937 random(5);
  std::normal_distribution<double> unit(0.0, 1.0);
  const int w = 240, h = 180;
  std::vector<double> white(w * h);
  for (double& x : white) x = unit(random);
  // A 7 x 7 box filter of white noise plus a little white noise.
  std::vector<double> smooth(w * h, 0.0);
  for (int v = 3; v + 3 < h; ++v) {
    for (int u = 3; u + 3 < w; ++u) {
      double sum = 0;
      for (int dv = -3; dv <= 3; ++dv) {
        for (int du = -3; du <= 3; ++du) sum += white[(v + dv) * w + u + du];
      }
      smooth[v * w + u] = sum / 7.0;
    }
  }
  const PointGrid grid = Grid(OrthoCamera(w, h, 1.0, 1e-4), [&](int u, int v) {
    if (u < 3 || v < 3 || u + 3 >= w || v + 3 >= h) return std::nan("");
    return 100.0 + 0.1 * u + smooth[v * w + u] + 0.2 * unit(random);
  });
  const NoiseModel model = EstimateNoiseModel(grid);
  EXPECT_GT(model.planarity16, 1.3);
  EXPECT_GE(model.planarity16, model.planarity8);
  EXPECT_GT(model.Planarity(64.0), model.Planarity(16.0));
}

// A slanted face samples the surface off its pixel by the lateral noise:
// its depth is noisier, its distance from the plane not.
TEST(NoiseModel, NormalSigmaProjectsTheDepthNoise) {
  NoiseModel model;
  model.sigma_depth = 0.5;
  const Camera camera = OrthoCamera(10, 10);
  const Eigen::Vector3d point(0, 0, 100);
  const Eigen::Vector3d frontal(0, 0, -1);
  const Eigen::Vector3d slanted = Eigen::Vector3d(1, 0, -1).normalized();
  EXPECT_DOUBLE_EQ(model.NormalSigma(camera, point, frontal), 0.5);
  EXPECT_NEAR(model.NormalSigma(camera, point, slanted), 0.5 / std::sqrt(2.0),
              1e-12);
  model.sigma_lateral = 0.5;
  EXPECT_NEAR(model.NormalSigma(camera, point, slanted), 0.5, 1e-12);
  // Sums of one point give the same as the point.
  NoiseSums sums;
  sums.Add(point.z());
  EXPECT_NEAR(model.NormalSigma(camera, sums, point, slanted),
              model.NormalSigma(camera, point, slanted), 1e-12);
}

TEST(NoiseModel, PlanarLimitTightensWithCountAndGrowsWithPlanarity) {
  NoiseModel model;
  EXPECT_GT(model.PlanarLimit(1.0, 10, 100, 2.5),
            model.PlanarLimit(1.0, 100, 10000, 2.5));
  EXPECT_GT(model.PlanarLimit(1.0, 100, 10000, 2.5), 1.0);
  model.planarity8 = 1.2;
  model.planarity16 = 1.5;
  EXPECT_DOUBLE_EQ(model.Planarity(4), 1.2);
  EXPECT_DOUBLE_EQ(model.Planarity(16), 1.5);
  EXPECT_GT(model.PlanarLimit(1.0, 100, 10000, 2.5), 1.5 * 1.5);
}

TEST(NoiseModel, AnImageWithoutDataHasOnlyItsQuantisation) {
  const PointGrid empty = Grid(OrthoCamera(30, 20, 1.0, 0.5),
                               [](int, int) { return std::nan(""); });
  const NoiseModel model = EstimateNoiseModel(empty);
  EXPECT_EQ(model.tiles, 0);
  EXPECT_NEAR(model.DepthSigma(10.0), 0.5 / std::sqrt(12.0), 1e-12);
  EXPECT_FALSE(model.Describe().empty());
}

TEST(NoiseModel, OptionsAreChecked) {
  NoiseModelOptions options;
  options.max_slant_deg = 95;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = NoiseModelOptions();
  options.min_tiles_per_bin = 1;
  EXPECT_THROW(options.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace rangebrep
