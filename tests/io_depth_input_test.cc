// ReadDepthInput: generated scenes (depth, camera, mask), float TIFFs, Sun
// rasterfiles and the real ABW images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "rangebrep/point_grid.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::ErrorOf;
using ::rangebrep::testing::Has;
using ::rangebrep::testing::TempDir;

Camera OrthoCamera(int width, int height) {
  Camera camera;
  camera.width = width;
  camera.height = height;
  camera.cx = (width - 1) / 2.0;
  camera.cy = (height - 1) / 2.0;
  camera.pixel_size = 0.5;
  camera.depth_scale = 0.05;
  camera.depth_offset = 10.0;
  return camera;
}

// dir/box.depth.png (4x3, two zeros), dir/box.camera.json and, if asked,
// dir/box.mask.png.
void WriteScene(const TempDir& dir, bool with_mask) {
  WritePng16(dir / "box.depth.png", 4, 3,
             {100, 0, 300, 400, 500, 600, 700, 0, 900, 1000, 1100, 1200});
  WriteCameraJson(dir / "box.camera.json", OrthoCamera(4, 3));
  if (with_mask) {
    WritePng8(dir / "box.mask.png", 4, 3,
              {255, 255, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0});
  }
}

TEST(IoDepthInputTest, GeneratedSceneWithMask) {
  TempDir dir;
  WriteScene(dir, /*with_mask=*/true);
  const DepthInput input = ReadDepthInput(dir / "box.depth.png");
  EXPECT_EQ(input.depth_path, dir / "box.depth.png");
  EXPECT_EQ(input.camera_path, dir / "box.camera.json");
  EXPECT_EQ(input.mask_path, dir / "box.mask.png");
  const RangeImage& image = input.image;
  EXPECT_EQ(image.width, 4);
  EXPECT_EQ(image.height, 3);
  EXPECT_EQ(image.raw[image.Index(2, 0)], 300.0);
  EXPECT_EQ(image.raw[image.Index(3, 2)], 1200.0);
  EXPECT_EQ(image.valid,
            std::vector<uint8_t>({1, 0, 1, 1, 1, 1, 1, 0, 1, 1, 1, 1}));
  EXPECT_EQ(image.mask,
            std::vector<uint8_t>({1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0}));
  EXPECT_FALSE(image.Usable(image.Index(1, 0)));  // no measurement
  EXPECT_FALSE(image.Usable(image.Index(2, 0)));  // outside the mask
  EXPECT_TRUE(image.Usable(image.Index(0, 0)));
  EXPECT_EQ(input.camera.depth_offset, 10.0);
  EXPECT_EQ(input.camera.DepthFromRaw(image.raw[0]), 15.0);
}

TEST(IoDepthInputTest, NoMaskAndExplicitPaths) {
  TempDir dir;
  WriteScene(dir, /*with_mask=*/false);
  DepthInput input = ReadDepthInput(dir / "box.depth.png");
  EXPECT_EQ(input.mask_path, "");
  EXPECT_FALSE(input.image.HasMask());

  Camera other = OrthoCamera(4, 3);
  other.pixel_size = 2.0;
  WriteCameraJson(dir / "other.json", other);
  WritePng8(dir / "roi.png", 4, 3, std::vector<uint8_t>(12, 1));
  DepthInputOptions options;
  options.camera_path = dir / "other.json";
  options.mask_path = dir / "roi.png";
  input = ReadDepthInput(dir / "box.depth.png", options);
  EXPECT_EQ(input.camera_path, dir / "other.json");
  EXPECT_EQ(input.camera.pixel_size, 2.0);
  EXPECT_EQ(input.image.mask, std::vector<uint8_t>(12, 1));

  options.mask_path = dir / "absent.png";
  EXPECT_TRUE(
      Has(ErrorOf([&] { ReadDepthInput(dir / "box.depth.png", options); }),
          dir / "absent.png"));
  options = {};
  options.max_pixels = 0;
  EXPECT_THROW(ReadDepthInput(dir / "box.depth.png", options),
               std::invalid_argument);
}

TEST(IoDepthInputTest, MissingCameraSaysWhereItLooked) {
  TempDir dir;
  WritePng16(dir / "lone.depth.png", 2, 2, {1, 2, 3, 4});
  const std::string message =
      ErrorOf([&] { ReadDepthInput(dir / "lone.depth.png"); });
  EXPECT_TRUE(Has(message, dir / "lone.camera.json"));
  EXPECT_TRUE(Has(message, "--camera"));
}

TEST(IoDepthInputTest, SizeMismatchNamesBothFilesAndSizes) {
  TempDir dir;
  WriteScene(dir, /*with_mask=*/false);
  WriteCameraJson(dir / "box.camera.json", OrthoCamera(5, 3));
  std::string message = ErrorOf([&] { ReadDepthInput(dir / "box.depth.png"); });
  EXPECT_TRUE(Has(message, dir / "box.depth.png"));
  EXPECT_TRUE(Has(message, dir / "box.camera.json"));
  EXPECT_TRUE(Has(message, "4x3"));
  EXPECT_TRUE(Has(message, "5x3"));

  WriteCameraJson(dir / "box.camera.json", OrthoCamera(4, 3));
  WritePng8(dir / "box.mask.png", 3, 4, std::vector<uint8_t>(12, 255));
  message = ErrorOf([&] { ReadDepthInput(dir / "box.depth.png"); });
  EXPECT_TRUE(Has(message, dir / "box.mask.png"));
  EXPECT_TRUE(Has(message, "3x4"));
  EXPECT_TRUE(Has(message, "4x3"));
}

TEST(IoDepthInputTest, FloatTiffNanAndZeroInvalidNegativeRefused) {
  TempDir dir;
  cv::Mat depth(2, 2, CV_32FC1);
  depth.at<float>(0, 0) = 812.5f;
  depth.at<float>(0, 1) = std::nanf("");
  depth.at<float>(1, 0) = 0.0f;
  depth.at<float>(1, 1) = 0.25f;
  ASSERT_TRUE(cv::imwrite(dir / "f.depth.tif", depth));
  WriteCameraJson(dir / "f.camera.json", OrthoCamera(2, 2));
  const DepthInput input = ReadDepthInput(dir / "f.depth.tif");
  EXPECT_EQ(input.image.valid, std::vector<uint8_t>({1, 0, 0, 1}));
  EXPECT_EQ(input.image.raw[0], 812.5);
  EXPECT_EQ(input.image.raw[1], 0.0);  // NaN is not passed on
  EXPECT_EQ(input.image.raw[3], 0.25);
  EXPECT_EQ(input.image.raw_step, 0.0);  // floats: no quantisation
  EXPECT_EQ(MakePointGrid(input.image, input.camera).depth_step, 0.0);

  depth.at<float>(1, 0) = -3.0f;
  ASSERT_TRUE(cv::imwrite(dir / "f.depth.tif", depth));
  const std::string message =
      ErrorOf([&] { ReadDepthInput(dir / "f.depth.tif"); });
  EXPECT_TRUE(Has(message, dir / "f.depth.tif"));
  EXPECT_TRUE(Has(message, "negative depth at pixel (0, 1)"));
}

TEST(IoDepthInputTest, PgmDepthWithCameraBeside) {
  TempDir dir;
  testing::WriteText(dir / "p.depth.pgm", "P2 3 1 255 0 5 9");
  WriteCameraJson(dir / "p.camera.json", OrthoCamera(3, 1));
  const DepthInput input = ReadDepthInput(dir / "p.depth.pgm");
  EXPECT_EQ(input.image.valid, std::vector<uint8_t>({0, 1, 1}));
  EXPECT_EQ(input.image.raw[2], 9.0);
  EXPECT_EQ(input.image.raw_step, 1.0);  // integers: a step of one
  EXPECT_EQ(MakePointGrid(input.image, input.camera).depth_step,
            input.camera.depth_scale);
}

TEST(IoDepthInputTest, SunRasterGetsAbwCameraOrTheGivenOne) {
  TempDir dir;
  WriteSunRaster(dir / "abw.test.3.range", 3, 1, {0, 20, 255});
  DepthInput input = ReadDepthInput(dir / "abw.test.3.range");
  EXPECT_EQ(input.camera_path, "");
  EXPECT_TRUE(input.camera.IsPinhole());
  EXPECT_EQ(input.camera.width, 3);
  EXPECT_EQ(input.image.valid, std::vector<uint8_t>({0, 1, 1}));
  EXPECT_EQ(input.image.raw[2], 255.0);

  WriteCameraJson(dir / "cam.json", OrthoCamera(4, 1));
  DepthInputOptions options;
  options.camera_path = dir / "cam.json";
  const std::string message =
      ErrorOf([&] { ReadDepthInput(dir / "abw.test.3.range", options); });
  EXPECT_TRUE(Has(message, dir / "cam.json"));
  EXPECT_TRUE(Has(message, "3x1"));
  WriteCameraJson(dir / "cam.json", OrthoCamera(3, 1));
  input = ReadDepthInput(dir / "abw.test.3.range", options);
  EXPECT_FALSE(input.camera.IsPinhole());
  EXPECT_EQ(input.camera_path, dir / "cam.json");
}

TEST(IoDepthInputTest, RealAbwImagesHaveTheirCalibrations) {
  RANGEBREP_REQUIRE_SHARED(abw, "abw");
  const DepthInput first = ReadDepthInput(abw + "/abw.test.0.range");
  const DepthInput second = ReadDepthInput(abw + "/abw.test.1.range");
  for (const DepthInput* input : {&first, &second}) {
    EXPECT_EQ(input->image.width, 512);
    EXPECT_EQ(input->image.height, 512);
    EXPECT_EQ(input->camera.width, 512);
    EXPECT_TRUE(input->camera.IsPinhole());
    EXPECT_EQ(input->camera.cx, 255.0);
    EXPECT_EQ(input->camera_path, "");
    int valid = 0;
    for (uint8_t v : input->image.valid) valid += v;
    EXPECT_GT(valid, 10000);
    EXPECT_LT(valid, 512 * 512);  // shadows: no data
  }
  EXPECT_NEAR(first.camera.depth_offset, 785.410786, 1e-9);
  EXPECT_NEAR(first.camera.depth_scale, 1.0 / 0.773545, 1e-9);
  EXPECT_NEAR(first.camera.fx, 1610.981722, 1e-9);
  EXPECT_NEAR(second.camera.depth_offset, 771.016866, 1e-9);
  EXPECT_NEAR(second.camera.depth_scale, 1.0 / 0.791686, 1e-9);
  EXPECT_NEAR(second.camera.fy, 1.4508 * 1586.072821, 1e-9);
}

TEST(IoDepthInputTest, SharedSceneReads) {
  RANGEBREP_REQUIRE_SHARED(scenes, "scenes");
  const DepthInput input = ReadDepthInput(scenes + "/box_clean.depth.png");
  EXPECT_EQ(input.image.width, 256);
  EXPECT_EQ(input.camera_path, scenes + "/box_clean.camera.json");
  int valid = 0;
  for (uint8_t v : input.image.valid) valid += v;
  EXPECT_GT(valid, 0);
}

}  // namespace
}  // namespace rangebrep
