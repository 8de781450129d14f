// Camera JSON: both models round-trip exactly; every bad field is refused
// by name.
#include <gtest/gtest.h>

#include <string>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::ErrorOf;
using ::rangebrep::testing::Has;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

const char kOrtho[] =
    R"({"model": "orthographic", "width": 256, "height": 256, "cx": 127.5,
        "cy": 127.5, "pixel_size": 0.6, "depth_scale": 0.05})";
const char kPinhole[] =
    R"({"model": "pinhole", "width": 640, "height": 480, "cx": 319.5,
        "cy": 239.5, "fx": 525.0, "fy": 525.0, "depth_scale": 1.0})";

// Parsing text (as file "cam.json") must fail naming the file, field and
// the problem.
void ExpectRefused(const std::string& text, const std::string& field,
                   const std::string& problem) {
  const std::string message =
      ErrorOf([&] { CameraFromJsonText(text, "scene/cam.json"); });
  EXPECT_TRUE(Has(message, "scene/cam.json")) << text;
  EXPECT_TRUE(Has(message, field)) << text;
  EXPECT_TRUE(Has(message, problem)) << text;
}

// kPinhole with one field replaced (or removed when value is empty).
std::string PinholeWith(const std::string& field, const std::string& value) {
  std::string text = R"({"model": "pinhole", "width": 640, "height": 480,
      "cx": 319.5, "cy": 239.5, "fx": 525.0, "fy": 525.0, "depth_scale": 1.0,
      "depth_offset": 2.0})";
  const std::string key = "\"" + field + "\": ";
  const size_t start = text.find(key);
  size_t end = text.find_first_of(",}", start);
  if (value.empty()) {
    if (text[end] == ',') ++end;
    return text.erase(start, end - start);
  }
  return text.replace(start + key.size(), end - start - key.size(), value);
}

TEST(IoCameraJsonTest, ReadsFormatExamples) {
  const Camera ortho = CameraFromJsonText(kOrtho, "o.json");
  EXPECT_EQ(ortho.model, CameraModel::kOrthographic);
  EXPECT_EQ(ortho.width, 256);
  EXPECT_EQ(ortho.height, 256);
  EXPECT_EQ(ortho.cx, 127.5);
  EXPECT_EQ(ortho.pixel_size, 0.6);
  EXPECT_EQ(ortho.depth_scale, 0.05);
  EXPECT_EQ(ortho.depth_offset, 0.0);
  const Camera pinhole = CameraFromJsonText(kPinhole, "p.json");
  EXPECT_EQ(pinhole.model, CameraModel::kPinhole);
  EXPECT_EQ(pinhole.width, 640);
  EXPECT_EQ(pinhole.height, 480);
  EXPECT_EQ(pinhole.cy, 239.5);
  EXPECT_EQ(pinhole.fx, 525.0);
  EXPECT_EQ(pinhole.fy, 525.0);
}

TEST(IoCameraJsonTest, ExtraKeysIgnoredAndOffsetMayBeNegative) {
  const Camera camera = CameraFromJsonText(
      R"({"model": "pinhole", "width": 4, "height": 3, "cx": -1, "cy": 0,
          "fx": 2, "fy": 3, "depth_scale": 0.5, "depth_offset": -7.25,
          "pixel_size": "ignored for pinhole", "name": "kinect",
          "extra": {"nested": [1, 2]}})",
      "c.json");
  EXPECT_EQ(camera.depth_offset, -7.25);
  EXPECT_EQ(camera.cx, -1.0);
  EXPECT_EQ(CameraFromJsonText(PinholeWith("depth_offset", "0"), "c.json")
                .depth_offset,
            0.0);
}

TEST(IoCameraJsonTest, BothModelsRoundTripExactly) {
  TempDir dir;
  Camera pinhole;
  pinhole.model = CameraModel::kPinhole;
  pinhole.width = 512;
  pinhole.height = 511;
  pinhole.cx = 255.1 / 3.0;
  pinhole.cy = 1e-300;
  pinhole.fx = 1610.981722;
  pinhole.fy = 1.4508 * 1610.981722;
  pinhole.depth_scale = 1.0 / 0.773545;
  pinhole.depth_offset = -785.410786;
  WriteCameraJson(dir / "p.camera.json", pinhole);
  const Camera p = ReadCameraJson(dir / "p.camera.json");
  EXPECT_EQ(p.model, pinhole.model);
  EXPECT_EQ(p.width, pinhole.width);
  EXPECT_EQ(p.height, pinhole.height);
  EXPECT_EQ(p.cx, pinhole.cx);
  EXPECT_EQ(p.cy, pinhole.cy);
  EXPECT_EQ(p.fx, pinhole.fx);
  EXPECT_EQ(p.fy, pinhole.fy);
  EXPECT_EQ(p.depth_scale, pinhole.depth_scale);
  EXPECT_EQ(p.depth_offset, pinhole.depth_offset);

  Camera ortho;
  ortho.width = 3;
  ortho.height = 2;
  ortho.cx = 0.1 + 0.2;
  ortho.cy = 1.0 / 7.0;
  ortho.pixel_size = 0.6 / 7.0;
  ortho.depth_scale = 0.05 / 3.0;
  const std::string text = CameraToJsonText(ortho);
  EXPECT_TRUE(Has(text, "\"orthographic\""));
  EXPECT_FALSE(Has(text, "fx"));
  const Camera o = CameraFromJsonText(text, "o.json");
  EXPECT_EQ(o.model, CameraModel::kOrthographic);
  EXPECT_EQ(o.cx, ortho.cx);
  EXPECT_EQ(o.cy, ortho.cy);
  EXPECT_EQ(o.pixel_size, ortho.pixel_size);
  EXPECT_EQ(o.depth_scale, ortho.depth_scale);
  EXPECT_EQ(o.depth_offset, 0.0);
}

TEST(IoCameraJsonTest, RefusesBadFieldsByName) {
  ExpectRefused(PinholeWith("fx", ""), "fx", "missing");
  ExpectRefused(PinholeWith("cy", ""), "cy", "missing");
  ExpectRefused(PinholeWith("depth_scale", ""), "depth_scale", "missing");
  ExpectRefused(PinholeWith("model", ""), "model", "missing");
  ExpectRefused(PinholeWith("fx", "\"525\""), "fx", "number");
  ExpectRefused(PinholeWith("cx", "null"), "cx", "number");
  ExpectRefused(PinholeWith("width", "true"), "width", "number");
  ExpectRefused(PinholeWith("depth_offset", "[1]"), "depth_offset", "number");
  ExpectRefused(PinholeWith("fx", "-525"), "fx", "positive");
  ExpectRefused(PinholeWith("fy", "0"), "fy", "positive");
  ExpectRefused(PinholeWith("depth_scale", "0"), "depth_scale", "positive");
  ExpectRefused(PinholeWith("height", "-3"), "height", "positive");
  ExpectRefused(PinholeWith("width", "640.5"), "width", "whole");
  ExpectRefused(PinholeWith("width", "1e12"), "width", "whole");
  ExpectRefused(PinholeWith("model", "\"fisheye\""), "model", "pinhole");
  ExpectRefused(PinholeWith("model", "3"), "model", "string");
  ExpectRefused(R"({"model": "orthographic", "width": 2, "height": 2,
                   "cx": 0, "cy": 0, "depth_scale": 1, "fx": 1})",
                "pixel_size", "missing");
  // JSON has no NaN: the text is refused as JSON.
  ExpectRefused(PinholeWith("fx", "NaN"), "JSON", "parse error");
  ExpectRefused(PinholeWith("fx", "1e999"), "JSON", "overflow");
  ExpectRefused("[1, 2]", "JSON", "object");
  ExpectRefused("", "JSON", "parse error");
}

TEST(IoCameraJsonTest, MissingFileNamesIt) {
  TempDir dir;
  const std::string message =
      ErrorOf([&] { ReadCameraJson(dir / "none.camera.json"); });
  EXPECT_TRUE(Has(message, dir / "none.camera.json"));
  EXPECT_TRUE(Has(message, "not found"));
  WriteText(dir / "bad.camera.json", "{\"model\": ");
  EXPECT_TRUE(Has(ErrorOf([&] { ReadCameraJson(dir / "bad.camera.json"); }),
                  dir / "bad.camera.json"));
}

TEST(IoCameraJsonTest, SharedSceneCamerasRead) {
  RANGEBREP_REQUIRE_SHARED(scenes, "scenes");
  const Camera camera = ReadCameraJson(scenes + "/box_clean.camera.json");
  EXPECT_EQ(camera.width, 256);
  EXPECT_EQ(camera.pixel_size, 0.6);
}

}  // namespace
}  // namespace rangebrep
