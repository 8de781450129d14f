// Total least squares line refit (orthogonal regression) of the lines stage,
// and the refit's subpixel accuracy through DetectJumpLines.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lines/line_fit.h"
#include "rangebrep/lines.h"

namespace rangebrep {
namespace {

using lines_internal::LineMoments;

constexpr double kPi = 3.14159265358979323846;

double Distance(const Eigen::Vector3d& line, double u, double v) {
  return std::abs(line.x() * u + line.y() * v + line.z());
}

TEST(LineMoments, ExactPointsGiveTheLine) {
  // 3u - 4v + 5 = 0, normalised (0.6, -0.8, 1).
  LineMoments m(Eigen::Vector2d(100, 100));
  for (int k = 0; k < 20; ++k) {
    const double u = 7.0 + 4.0 * k;
    m.Add(u, (3.0 * u + 5.0) / 4.0);
  }
  const LineMoments::Fit fit = m.Solve();
  ASSERT_TRUE(fit.ok);
  EXPECT_NEAR(fit.line.head<2>().norm(), 1.0, 1e-12);
  const double s = fit.line.x() > 0 ? 1.0 : -1.0;
  EXPECT_NEAR(s * fit.line.x(), 0.6, 1e-12);
  EXPECT_NEAR(s * fit.line.y(), -0.8, 1e-12);
  EXPECT_NEAR(s * fit.line.z(), 1.0, 1e-10);
  EXPECT_NEAR(fit.rms, 0.0, 1e-6);
  EXPECT_EQ(m.count(), 20);
}

TEST(LineMoments, VerticalAndHorizontalLines) {
  LineMoments vertical, horizontal;
  for (int v = 0; v < 50; ++v) {
    vertical.Add(12.25, v);
    horizontal.Add(v, -3.5);
  }
  const LineMoments::Fit fv = vertical.Solve(), fh = horizontal.Solve();
  ASSERT_TRUE(fv.ok);
  ASSERT_TRUE(fh.ok);
  EXPECT_NEAR(std::abs(fv.line.x()), 1.0, 1e-12);
  EXPECT_NEAR(fv.line.y(), 0.0, 1e-12);
  EXPECT_NEAR(-fv.line.z() / fv.line.x(), 12.25, 1e-10);
  EXPECT_NEAR(fh.line.x(), 0.0, 1e-12);
  EXPECT_NEAR(-fh.line.z() / fh.line.y(), -3.5, 1e-10);
}

TEST(LineMoments, SymmetricScatterIsOrthogonalRegression) {
  // Points +-0.5 either side of a 20 degree line, far from the origin:
  // ordinary least squares in v would tilt; TLS recovers it, rms 0.5.
  const double angle = 20.0 * kPi / 180.0;
  const Eigen::Vector2d along(std::cos(angle), std::sin(angle));
  const Eigen::Vector2d normal(-along.y(), along.x());
  const Eigen::Vector2d p0(400.3, 300.9);
  LineMoments m(p0);
  for (int k = 0; k < 100; ++k) {
    for (double side : {-0.5, 0.5}) {
      const Eigen::Vector2d p = p0 + (k - 50) * along + side * normal;
      m.Add(p.x(), p.y());
    }
  }
  const LineMoments::Fit fit = m.Solve();
  ASSERT_TRUE(fit.ok);
  EXPECT_LT(Distance(fit.line, p0.x(), p0.y()), 1e-9);
  EXPECT_LT(std::abs(Eigen::Vector2d(fit.line.x(), fit.line.y()).dot(along)),
            1e-12);
  EXPECT_NEAR(fit.rms, 0.5, 1e-9);
  EXPECT_NEAR((fit.centroid - (p0 - 0.5 * along)).norm(), 0.0, 1e-9);
}

TEST(LineMoments, DegenerateInputIsNotOk) {
  LineMoments none;
  EXPECT_FALSE(none.Solve().ok);
  LineMoments one;
  one.Add(3, 4);
  EXPECT_FALSE(one.Solve().ok);
  LineMoments same;
  for (int k = 0; k < 5; ++k) same.Add(3, 4);
  EXPECT_FALSE(same.Solve().ok);
  LineMoments two;
  two.Add(3, 4);
  two.Add(5, 4);
  EXPECT_TRUE(two.Solve().ok);
}

// Pixels of a thin line drawn at a subpixel position: the refit line lies
// within a small fraction of a pixel of the true one, at any angle but near
// 0 and 90 degrees (there the drawn band itself is off by up to 0.5 px).
TEST(DetectJumpLines, RefitIsSubpixelAtManyAngles) {
  for (double degrees = 2.3; degrees < 180.0; degrees += 13.7) {
    const double angle = degrees * kPi / 180.0;
    const Eigen::Vector2d along(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d normal(-along.y(), along.x());
    const Eigen::Vector2d centre(100.37, 95.81);
    const Eigen::Vector2d p0 = centre - 80.0 * along;
    const Eigen::Vector2d p1 = centre + 80.0 * along;
    JumpEdgeMap map;
    map.width = map.height = 200;
    map.is_jump.assign(200 * 200, 0);
    map.direction.assign(200 * 200, 0.0f);
    for (int v = 0; v < 200; ++v) {
      for (int u = 0; u < 200; ++u) {
        const Eigen::Vector2d q = Eigen::Vector2d(u, v) - p0;
        const double t = q.dot(along);
        if (std::abs(q.dot(normal)) < 1.0 && t >= 0.0 && t <= 160.0) {
          map.is_jump[v * 200 + u] = 1;
          map.direction[v * 200 + u] =
              static_cast<float>(std::atan2(normal.y(), normal.x()));
        }
      }
    }
    const std::vector<JumpLine> lines = DetectJumpLines(map);
    ASSERT_EQ(lines.size(), 1u) << degrees << " degrees";
    EXPECT_LT(Distance(lines[0].line_uv, p0.x(), p0.y()), 0.1) << degrees;
    EXPECT_LT(Distance(lines[0].line_uv, p1.x(), p1.y()), 0.1) << degrees;
    EXPECT_LT(lines[0].rms_px, 0.7) << degrees;
    // Normal along the gradient.
    EXPECT_GT(
        lines[0].line_uv.x() * normal.x() + lines[0].line_uv.y() * normal.y(),
        0.999)
        << degrees;
  }
}

}  // namespace
}  // namespace rangebrep
