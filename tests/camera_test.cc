// Camera models of FORMAT.md against hand-computed points.
#include "rangebrep/camera.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "rangebrep/errors.h"
#include "rangebrep/point_grid.h"

namespace rangebrep {
namespace {

Camera Ortho() {
  Camera c;
  c.model = CameraModel::kOrthographic;
  c.width = 256;
  c.height = 256;
  c.cx = 127.5;
  c.cy = 127.5;
  c.pixel_size = 0.6;
  c.depth_scale = 0.05;
  return c;
}

Camera Pinhole() {
  Camera c;
  c.model = CameraModel::kPinhole;
  c.width = 640;
  c.height = 480;
  c.cx = 319.5;
  c.cy = 239.5;
  c.fx = 525.0;
  c.fy = 500.0;
  return c;
}

TEST(Camera, OrthographicBackprojectsByHand) {
  const Camera c = Ortho();
  // X = (u - cx) * s, Y = (v - cy) * s, Z = depth.
  const Eigen::Vector3d p = c.Backproject({0.0, 255.0}, 600.0);
  EXPECT_DOUBLE_EQ(p.x(), -127.5 * 0.6);
  EXPECT_DOUBLE_EQ(p.y(), 127.5 * 0.6);
  EXPECT_DOUBLE_EQ(p.z(), 600.0);
  const Eigen::Vector2d uv = c.Project(p);
  EXPECT_DOUBLE_EQ(uv.x(), 0.0);
  EXPECT_DOUBLE_EQ(uv.y(), 255.0);
  EXPECT_DOUBLE_EQ(c.Footprint(1000.0), 0.6);
}

TEST(Camera, PinholeBackprojectsByHand) {
  const Camera c = Pinhole();
  // u = 844.5 is 525 px right of cx: X = Z; v = 739.5 is 500 px below: Y = Z.
  const Eigen::Vector3d p = c.Backproject({844.5, 739.5}, 2.0);
  EXPECT_DOUBLE_EQ(p.x(), 2.0);
  EXPECT_DOUBLE_EQ(p.y(), 2.0);
  EXPECT_DOUBLE_EQ(p.z(), 2.0);
  const Eigen::Vector3d q = c.Backproject({319.5, 239.5}, 7.0);
  EXPECT_EQ(q, Eigen::Vector3d(0.0, 0.0, 7.0));
  const Eigen::Vector2d uv = c.Project({1.0, -0.5, 4.0});
  EXPECT_DOUBLE_EQ(uv.x(), 319.5 + 525.0 / 4.0);
  EXPECT_DOUBLE_EQ(uv.y(), 239.5 - 500.0 / 8.0);
}

TEST(Camera, RaysPassThroughTheirBackprojectedPoints) {
  for (const Camera& c : {Ortho(), Pinhole()}) {
    const Eigen::Vector2d uv(17.0, 101.0);
    const Ray ray = c.RayThrough(uv);
    const Eigen::Vector3d p = c.Backproject(uv, 50.0);
    const double t = (p.z() - ray.origin_cam.z()) / ray.direction_cam.z();
    EXPECT_TRUE((ray.origin_cam + t * ray.direction_cam).isApprox(p, 1e-12))
        << CameraModelName(c.model);
  }
}

TEST(Camera, ViewingPlaneHoldsEveryPointOfTheImageLine) {
  // The line u - 2 v + 30 = 0 through (10, 20) and (50, 40).
  const Eigen::Vector3d line(1.0, -2.0, 30.0);
  for (const Camera& c : {Ortho(), Pinhole()}) {
    const Eigen::Vector4d plane = c.ViewingPlane(line);
    for (const Eigen::Vector2d uv :
         {Eigen::Vector2d(10, 20), Eigen::Vector2d(50, 40)}) {
      for (double depth : {1.0, 100.0, 1000.0}) {
        const Eigen::Vector3d p = c.Backproject(uv, depth);
        EXPECT_NEAR(plane.head<3>().dot(p) + plane.w(), 0.0,
                    1e-9 * plane.head<3>().norm() * depth)
            << CameraModelName(c.model);
      }
    }
    // A point off the line is off the plane.
    const Eigen::Vector3d off = c.Backproject({10, 30}, 100.0);
    EXPECT_GT(std::abs(plane.head<3>().dot(off) + plane.w()), 1e-3);
  }
  // Pinhole viewing planes pass through the camera centre.
  EXPECT_EQ(Pinhole().ViewingPlane(line).w(), 0.0);
}

TEST(Camera, CheckNamesTheBadField) {
  Camera c = Pinhole();
  c.fx = 0.0;
  try {
    c.Check();
    FAIL() << "fx = 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fx"), std::string::npos);
  }
  c = Ortho();
  c.depth_scale = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(c.Check(), std::invalid_argument);
  c = Ortho();
  c.height = 0;
  EXPECT_THROW(c.Check(), std::invalid_argument);
  // Finite and positive but absurd.
  c = Pinhole();
  c.fx = 1e-300;
  EXPECT_THROW(c.Check(), std::invalid_argument);
  c = Ortho();
  c.depth_scale = 1e300;
  EXPECT_THROW(c.Check(), std::invalid_argument);
  c = Ortho();
  c.width = 1 << 20;
  EXPECT_THROW(c.Check(), std::invalid_argument);
  c = Pinhole();
  c.cx = 1e9;
  EXPECT_THROW(c.Check(), std::invalid_argument);
  EXPECT_NO_THROW(Ortho().Check());
  EXPECT_NO_THROW(Pinhole().Check());
}

TEST(Camera, AbwCalibrationChosenByFileName) {
  const Camera first = AbwCamera("/data/abw.test.0.range", 512, 512);
  const Camera other = AbwCamera("abw.test.1.range", 512, 512);
  const Camera train = AbwCamera("abw.train.27.range", 512, 512);
  EXPECT_DOUBLE_EQ(first.depth_offset, 785.410786);
  EXPECT_DOUBLE_EQ(first.fx, 1610.981722);
  EXPECT_DOUBLE_EQ(first.fy, 1.4508 * 1610.981722);
  EXPECT_DOUBLE_EQ(first.depth_scale, 1.0 / 0.773545);
  EXPECT_DOUBLE_EQ(other.depth_offset, 771.016866);
  EXPECT_DOUBLE_EQ(other.fx, 1586.072821);
  EXPECT_DOUBLE_EQ(train.depth_offset, 785.410786);
  EXPECT_TRUE(first.IsPinhole());
  // Image 190 is not image 19; absurd numbers are no image of the first set.
  EXPECT_DOUBLE_EQ(AbwCamera("abw.test.190.range", 512, 512).depth_offset,
                   771.016866);
  EXPECT_DOUBLE_EQ(
      AbwCamera("abw.test.99999999999999.range", 512, 512).depth_offset,
      771.016866);
  // USF's range-to-coords for raw value 100 at row 300, column 400.
  const double z = 100 / 0.791686 + 771.016866;
  const Eigen::Vector3d p =
      other.Backproject({400.0, 300.0}, other.DepthFromRaw(100.0));
  EXPECT_NEAR(p.z(), z, 1e-9);
  EXPECT_NEAR(p.x(), (400 - 255) * z / 1586.072821, 1e-9);
  EXPECT_NEAR(p.y(), (300 - 255) * z / (1.4508 * 1586.072821), 1e-9);
}

TEST(PointGrid, BackprojectsUsablePixelsOnly) {
  Camera c = Ortho();
  c.width = 3;
  c.height = 2;
  c.cx = 1.0;
  c.cy = 0.5;
  c.depth_offset = -10.0;  // raw 100 -> Z = -5: behind, not valid
  RangeImage image;
  image.width = 3;
  image.height = 2;
  image.raw = {0, 1000, 2000, 3000, 100, 4000};
  image.valid = {0, 1, 1, 1, 1, 1};
  image.mask = {1, 1, 0, 1, 1, 1};
  const PointGrid grid = MakePointGrid(image, c);
  EXPECT_EQ(grid.valid, (std::vector<uint8_t>{0, 1, 0, 1, 0, 1}));
  EXPECT_EQ(grid.CountValid(), 3);
  // Pixel (0, 1): raw 3000 -> Z = 140.
  EXPECT_TRUE(grid.point_cam[3].isApprox(Eigen::Vector3d(-0.6, 0.3, 140.0)));
  image.width = 4;
  EXPECT_THROW(MakePointGrid(image, c), InputError);
}

}  // namespace
}  // namespace rangebrep
