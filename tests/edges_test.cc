// Jump edges, normals and roof edges on point grids made by hand, against
// what the geometry says they must be.
#include "rangebrep/edges.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "grid_fixture.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::Grid;
Camera Ortho(int w, int h, double pixel_size = 1.0, double depth_scale = 1.0) {
  return ::rangebrep::testing::OrthoCamera(w, h, pixel_size, depth_scale);
}
Camera Pinhole(int w, int h) {
  return ::rangebrep::testing::PinholeCamera(w, h);
}

int CountJumps(const JumpEdgeMap& map) {
  return static_cast<int>(
      std::count(map.is_jump.begin(), map.is_jump.end(), 1));
}

TEST(JumpEdges, StepIsAJumpOnBothSides) {
  // Depth 100 left of column 20, 150 from it on: a jump of 50 footprints.
  const PointGrid g =
      Grid(Ortho(40, 10), [](int u, int) { return u < 20 ? 100.0 : 150.0; });
  const JumpEdgeMap map = DetectJumpEdges(g);
  for (int v = 0; v < 10; ++v) {
    for (int u = 0; u < 40; ++u) {
      EXPECT_EQ(map.is_jump[v * 40 + u], u == 19 || u == 20) << u << "," << v;
    }
  }
  // The gradient points to the deeper side (+u).
  EXPECT_NEAR(map.direction[5 * 40 + 19], 0.0, 1e-6);
  EXPECT_NEAR(map.magnitude[5 * 40 + 19], 25.0, 1e-4);  // half the step
}

TEST(JumpEdges, SteepPlaneAndNoDataAreNoJumps) {
  // A plane rising 20 footprints per pixel (87 degrees from the view).
  const PointGrid steep =
      Grid(Ortho(40, 10), [](int u, int) { return 100.0 + 20.0 * u; });
  EXPECT_EQ(CountJumps(DetectJumpEdges(steep)), 0);
  // The end of the data is not a jump.
  const PointGrid holes = Grid(Ortho(40, 10), [](int u, int v) {
    return (u > 10 && u < 15) || v == 3 ? NAN : 100.0;
  });
  EXPECT_EQ(CountJumps(DetectJumpEdges(holes)), 0);
}

TEST(JumpEdges, NoiseOfAQuantisedPlaneIsTheQuantisationNoise) {
  const Camera c = Ortho(64, 64, 1.0, 2.0);
  const PointGrid g = Grid(c, [](int u, int v) {
    return 2.0 * std::round((300.0 + 0.37 * u + 0.11 * v) / 2.0);
  });
  EXPECT_NEAR(DetectJumpEdges(g).noise_sigma, 2.0 / std::sqrt(12.0), 1e-9);
}

TEST(JumpEdges, AFloatDepthMapHasNoQuantisationFloor) {
  // A plane with a tiny ripple (sigma ~0.01): from integer samples of step
  // 1 the noise is at least 1 / sqrt(12); from floating-point ones (step 0)
  // it is the ripple's.
  PointGrid g = Grid(Ortho(64, 64), [](int u, int v) {
    return 300.0 + 0.37 * u + 0.11 * v + 0.01 * (((u * 7 + v * 13) % 5) - 2);
  });
  EXPECT_NEAR(DetectJumpEdges(g).noise_sigma, 1.0 / std::sqrt(12.0), 1e-9);
  g.depth_step = 0.0;
  const double sigma = DetectJumpEdges(g).noise_sigma;
  EXPECT_GT(sigma, 0.0);
  EXPECT_LT(sigma, 0.05);
}

// The unit normal of Z = a X + b Y + c facing an orthographic camera.
Eigen::Vector3d OrthoPlaneNormal(double a, double b) {
  return Eigen::Vector3d(a, b, -1.0).normalized();
}

TEST(Normals, BothMethodsAreExactOnANoiseFreePlane) {
  const double a = 0.3, b = -0.45;
  const PointGrid g = Grid(Ortho(30, 30, 0.5), [&](int u, int v) {
    const Eigen::Vector3d p = Ortho(30, 30, 0.5).Backproject({u, v}, 0.0);
    return 200.0 + a * p.x() + b * p.y();
  });
  const JumpEdgeMap jumps = DetectJumpEdges(g);
  for (NormalMethod method :
       {NormalMethod::kLeastSquares, NormalMethod::kGradient}) {
    NormalOptions options;
    options.method = method;
    const NormalMap normals = EstimateNormals(g, jumps, options);
    int checked = 0;
    for (int i = 0; i < 900; ++i) {
      if (!normals.has_normal[i]) continue;
      EXPECT_LT((normals.normal_cam[i].cast<double>() - OrthoPlaneNormal(a, b))
                    .norm(),
                1e-5);
      ++checked;
    }
    EXPECT_GT(checked, 700);
  }
}

TEST(Normals, PinholePlaneNormalIsExact) {
  // The plane n.X + d = 0 with n = (0.2, -0.3, -0.93...), d = 500.
  const Eigen::Vector3d n = Eigen::Vector3d(0.2, -0.3, -1.0).normalized();
  const double d = 500.0;
  const Camera c = Pinhole(40, 30);
  const PointGrid g = Grid(c, [&](int u, int v) {
    const Ray ray = c.RayThrough({u, v});
    return -d / n.dot(ray.direction_cam);  // direction has z = 1
  });
  const NormalMap normals = EstimateNormals(g, DetectJumpEdges(g));
  int checked = 0;
  for (size_t i = 0; i < normals.has_normal.size(); ++i) {
    if (!normals.has_normal[i]) continue;
    EXPECT_LT((normals.normal_cam[i].cast<double>() - n).norm(), 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, 900);
}

TEST(Normals, NoWindowReachesAcrossAJump) {
  // Near plane left (tilted), far plane right; no normal may mix them, so
  // every normal on either side is its own plane's exactly.
  const Camera c = Ortho(40, 20);
  const PointGrid g = Grid(
      c, [](int u, int) { return u < 20 ? 100.0 + 0.5 * u : 400.0 - 0.8 * u; });
  const JumpEdgeMap jumps = DetectJumpEdges(g);
  const NormalMap normals = EstimateNormals(g, jumps);
  for (int v = 0; v < 20; ++v) {
    for (int u = 0; u < 40; ++u) {
      const int i = v * 40 + u;
      if (!normals.has_normal[i]) continue;
      const Eigen::Vector3d expected =
          OrthoPlaneNormal(u < 20 ? 0.5 : -0.8, 0.0);
      EXPECT_LT((normals.normal_cam[i].cast<double>() - expected).norm(), 1e-5)
          << u << "," << v;
    }
    EXPECT_FALSE(normals.has_normal[v * 40 + 18]);  // beside the jump band
    EXPECT_TRUE(normals.has_normal[v * 40 + 16]);   // a 3x3 window fits
  }
}

TEST(RoofEdges, CreaseIsARoofAndJumpsAreNot) {
  // A tent: Z rises left of column 30 and falls right of it (90 degree
  // crease), and a step down at column 50.
  const Camera c = Ortho(70, 20);
  const PointGrid g = Grid(c, [](int u, int) {
    if (u >= 50) return 300.0;
    return 100.0 + std::abs(u - 30.0);
  });
  const JumpEdgeMap jumps = DetectJumpEdges(g);
  const int window = 5;
  NormalOptions normal_options;
  normal_options.window = window;
  const NormalMap normals = EstimateNormals(g, jumps, normal_options);
  const RoofEdgeMap roofs = DetectRoofEdges(normals, jumps, window);
  for (int v = 2; v < 18; ++v) {
    EXPECT_TRUE(roofs.is_roof[v * 70 + 30]) << v;
    EXPECT_GT(roofs.magnitude_deg[v * 70 + 30], 80.0);
    EXPECT_FALSE(roofs.is_roof[v * 70 + 15]);  // inside a face
    EXPECT_FALSE(roofs.is_roof[v * 70 + 40]);
    for (int u = 47; u <= 52; ++u) EXPECT_FALSE(roofs.is_roof[v * 70 + u]);
  }
}

TEST(RoofEdges, OnlyWhereAskedTheSameAsEverywhere) {
  // The tent and step of the test above; roofs asked for at scattered
  // pixels and in a block that takes the crest.
  const Camera c = Ortho(70, 20);
  const PointGrid g = Grid(c, [](int u, int) {
    if (u >= 50) return 300.0;
    return 100.0 + std::abs(u - 30.0);
  });
  const JumpEdgeMap jumps = DetectJumpEdges(g);
  NormalOptions normal_options;
  normal_options.window = 5;
  const NormalMap normals = EstimateNormals(g, jumps, normal_options);
  const RoofEdgeMap all = DetectRoofEdges(normals, jumps, 5);
  std::vector<uint8_t> where(70 * 20, 0);
  for (size_t i = 0; i < where.size(); i += 37) where[i] = 1;
  for (int v = 5; v < 12; ++v) {
    for (int u = 25; u < 53; ++u) where[v * 70 + u] = 1;
  }
  const RoofEdgeMap some = DetectRoofEdges(normals, jumps, 5, {}, where);
  for (size_t i = 0; i < where.size(); ++i) {
    const bool asked = where[i] != 0;
    EXPECT_EQ(some.is_roof[i], asked ? all.is_roof[i] : 0) << i;
    EXPECT_EQ(some.is_roof_raw[i], asked ? all.is_roof_raw[i] : 0) << i;
    EXPECT_EQ(some.magnitude_deg[i], asked ? all.magnitude_deg[i] : 0.0f) << i;
  }
}

TEST(EdgeOptions, CheckRefusesNonsense) {
  JumpEdgeOptions jumps;
  jumps.slope_ratio = 0.5;
  EXPECT_THROW(jumps.Check(), std::invalid_argument);
  NormalOptions normals;
  normals.window = 4;
  EXPECT_THROW(normals.Check(), std::invalid_argument);
  RoofEdgeOptions roofs;
  roofs.angle_deg = 0.0;
  EXPECT_THROW(roofs.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace rangebrep
