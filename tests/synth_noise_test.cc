// Synthetic sensor noise: statistics, quantisation, dropout, mixed pixels
// and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "rangebrep/synth.h"
#include "synth/noise.h"

namespace rangebrep {
namespace {

// A slab whose front face (label 1) at Z = depth fills a w x h image.
Scene PlaneScene(double depth, double depth_scale, int w = 256, int h = 256) {
  Scene scene;
  scene.camera.model = CameraModel::kOrthographic;
  scene.camera.width = w;
  scene.camera.height = h;
  scene.camera.cx = (w - 1) / 2.0;
  scene.camera.cy = (h - 1) / 2.0;
  scene.camera.pixel_size = 1.0;
  scene.camera.depth_scale = depth_scale;
  scene.objects.push_back(TransformPolyhedron(MakeBox({4000, 4000, 10}),
                                              Eigen::Matrix3d::Identity(),
                                              {0, 0, depth + 5}));
  scene.objects[0].name = "plane";
  return scene;
}

// Mean and standard deviation of the measured depth minus the truth.
void Residual(const SynthResult& r, double* mean, double* sigma, int* n) {
  double sum = 0, sum2 = 0;
  *n = 0;
  for (size_t i = 0; i < r.depth_raw.size(); ++i) {
    if (r.depth_raw[i] == 0) continue;
    const double e = r.camera.DepthFromRaw(r.depth_raw[i]) - r.true_depth[i];
    sum += e;
    sum2 += e * e;
    ++*n;
  }
  *mean = sum / *n;
  *sigma = std::sqrt(sum2 / *n - *mean * *mean);
}

TEST(SynthNoise, GaussianSigmaOnAPlane) {
  Scene scene = PlaneScene(50, 0.001);
  scene.noise.sigma = 0.5;
  scene.seed = 7;
  const SynthResult r = RenderScene(scene);
  double mean, sigma;
  int n;
  Residual(r, &mean, &sigma, &n);
  EXPECT_EQ(n, 256 * 256);
  EXPECT_NEAR(sigma, 0.5, 0.05);
  EXPECT_NEAR(mean, 0.0, 0.02);
}

TEST(SynthNoise, DepthDependentSigma) {
  Scene scene = PlaneScene(1000, 0.02);
  scene.noise.sigma_z2 = 1.43e-6;  // sigma 1.43 at Z = 1000
  const SynthResult r = RenderScene(scene);
  double mean, sigma;
  int n;
  Residual(r, &mean, &sigma, &n);
  EXPECT_NEAR(sigma, 1.43, 0.143);
}

TEST(SynthNoise, QuantisationIsRoundToNearest) {
  Camera c;
  c.depth_scale = 0.5;
  c.depth_offset = 100;
  EXPECT_EQ(QuantiseDepth(c, 100.74), 1);
  EXPECT_EQ(QuantiseDepth(c, 100.76), 2);
  EXPECT_EQ(QuantiseDepth(c, 100.1), 1);  // clamped to 1: 0 means no data
  bool out = false;
  EXPECT_EQ(QuantiseDepth(c, 99.0, &out), 0);
  EXPECT_TRUE(out);
  EXPECT_EQ(QuantiseDepth(c, 100 + 0.5 * 65535, &out), 65535);
  EXPECT_FALSE(out);
  EXPECT_EQ(QuantiseDepth(c, 100 + 0.5 * 65536, &out), 0);
  EXPECT_TRUE(out);
  EXPECT_EQ(QuantiseDepth(c, std::nan("")), 0);
}

TEST(SynthNoise, ThesisQuantisationToWholeUnits) {
  Scene scene = PlaneScene(500.3, 1.0, 64, 64);
  const SynthResult r = RenderScene(scene);
  for (uint16_t raw : r.depth_raw) ASSERT_EQ(raw, 500);
}

TEST(SynthNoise, DropoutRateAndLabelsKept) {
  Scene scene = PlaneScene(500, 0.01);
  scene.noise.dropout = 0.1;
  const SynthResult r = RenderScene(scene);
  const double dropped = std::count(r.depth_raw.begin(), r.depth_raw.end(), 0) /
                         static_cast<double>(r.depth_raw.size());
  EXPECT_NEAR(dropped, 0.1, 0.01);
  // Dropped pixels keep their true label, as the shared scene set does.
  EXPECT_EQ(std::count(r.labels.begin(), r.labels.end(), 1),
            static_cast<long>(r.labels.size()));
  EXPECT_EQ(r.face_labels[0].pixels, 256 * 256);
}

TEST(SynthNoise, MixedPixelsBlendAcrossJumps) {
  // A small box at Z = 300 in front of a plane at Z = 500.
  Scene scene = PlaneScene(500, 0.01, 100, 100);
  scene.objects.push_back(TransformPolyhedron(
      MakeBox({40, 40, 40}), Eigen::Matrix3d::Identity(), {0, 0, 320}));
  scene.noise.mixed = 1.0;
  const SynthResult r = RenderScene(scene);
  int mixed = 0, jump_side = 0;
  for (int v = 0; v < 100; ++v) {
    for (int u = 0; u < 100; ++u) {
      const int i = v * 100 + u;
      const double z = r.camera.DepthFromRaw(r.depth_raw[i]);
      const bool changed = std::abs(z - r.true_depth[i]) > 0.01;
      const bool beside =
          u > 0 && u < 99 && v > 0 && v < 99 &&
          (r.labels[i - 1] != r.labels[i] || r.labels[i + 1] != r.labels[i] ||
           r.labels[i - 100] != r.labels[i] ||
           r.labels[i + 100] != r.labels[i]);
      if (beside) ++jump_side;
      if (changed) {
        ++mixed;
        EXPECT_TRUE(beside) << u << "," << v;
        EXPECT_GE(z, 300 - 0.01);
        EXPECT_LE(z, 500 + 0.01);
      }
    }
  }
  // The box's outer pixel ring and the plane's ring around it.
  EXPECT_EQ(jump_side, (4 * 40 - 4) + 4 * 40);
  EXPECT_GT(mixed, jump_side * 9 / 10);
}

TEST(SynthNoise, SameSeedSameBytesOtherSeedOtherBytes) {
  Scene scene = PlaneScene(500, 0.01, 64, 64);
  scene.noise.sigma = 0.3;
  scene.noise.dropout = 0.05;
  scene.seed = 11;
  const SynthResult a = RenderScene(scene);
  const SynthResult b = RenderScene(scene);
  EXPECT_EQ(a.depth_raw, b.depth_raw);
  scene.seed = 12;
  const SynthResult c = RenderScene(scene);
  EXPECT_NE(a.depth_raw, c.depth_raw);
  SynthOptions options;
  options.seed = 11;  // the option replaces the scene's seed
  EXPECT_EQ(RenderScene(scene, options).depth_raw, a.depth_raw);
  options.add_noise = false;
  const SynthResult clean = RenderScene(scene, options);
  for (uint16_t raw : clean.depth_raw) ASSERT_EQ(raw, 50000);
  EXPECT_FALSE(clean.noise.Any());
}

TEST(SynthNoise, RandomStreamIsFixed) {
  // std::mt19937_64's output is fixed by the standard, our transforms by us:
  // these values must never change (they would change every scene).
  NoiseRng rng(0);
  const double u = rng.Uniform();
  EXPECT_DOUBLE_EQ(u,
                   static_cast<double>(std::mt19937_64(0)() >> 11) * 0x1.0p-53);
  NoiseRng g(5489);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = g.Gaussian();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
}

}  // namespace
}  // namespace rangebrep
