// Sun rasterfiles: round trips (even and odd widths), hand-made variants and
// refusals.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::ErrorOf;
using ::rangebrep::testing::Has;
using ::rangebrep::testing::ReadText;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

void ExpectRefused(const std::string& path, const std::string& word) {
  const std::string message = ErrorOf([&] { ReadSunRaster(path); });
  EXPECT_TRUE(Has(message, path));
  EXPECT_TRUE(Has(message, word));
}

std::string Header(int32_t width, int32_t height, int32_t depth, int32_t length,
                   int32_t type, int32_t map_type, int32_t map_length) {
  std::string out;
  for (int32_t v : {int32_t(0x59a66a95), width, height, depth, length, type,
                    map_type, map_length}) {
    const uint32_t u = static_cast<uint32_t>(v);
    for (int s = 24; s >= 0; s -= 8) out.push_back(char((u >> s) & 0xff));
  }
  return out;
}

std::vector<uint8_t> Ramp(int n) {
  std::vector<uint8_t> out(n);
  for (int i = 0; i < n; ++i) out[i] = static_cast<uint8_t>(i * 37 + 1);
  return out;
}

TEST(IoSunRasterTest, RoundTripEvenWidth) {
  TempDir dir;
  const std::vector<uint8_t> pixels = Ramp(4 * 3);
  WriteSunRaster(dir / "a.range", 4, 3, pixels);
  EXPECT_EQ(ReadText(dir / "a.range").size(), 32u + 12u);
  const GreyImage image = ReadSunRaster(dir / "a.range");
  EXPECT_EQ(image.width, 4);
  EXPECT_EQ(image.height, 3);
  EXPECT_EQ(image.bits, 8);
  EXPECT_EQ(image.values, std::vector<double>(pixels.begin(), pixels.end()));
}

TEST(IoSunRasterTest, RoundTripOddWidthPadsRows) {
  TempDir dir;
  const std::vector<uint8_t> pixels = Ramp(5 * 3);
  WriteSunRaster(dir / "a.gt-seg", 5, 3, pixels);
  const std::string bytes = ReadText(dir / "a.gt-seg");
  ASSERT_EQ(bytes.size(), 32u + 6u * 3u);
  EXPECT_EQ(bytes.substr(0, 32), Header(5, 3, 8, 18, 1, 0, 0));
  EXPECT_EQ(bytes[32 + 5], '\0');  // the pad byte of row 0
  EXPECT_EQ(static_cast<uint8_t>(bytes[32 + 6]), pixels[5]);
  const GreyImage image = ReadSunRaster(dir / "a.gt-seg");
  EXPECT_EQ(image.width, 5);
  EXPECT_EQ(image.height, 3);
  EXPECT_EQ(image.values, std::vector<double>(pixels.begin(), pixels.end()));
  // ReadGreyImage knows the format too, by its magic.
  EXPECT_EQ(ReadGreyImage(dir / "a.gt-seg").values, image.values);
}

TEST(IoSunRasterTest, OldTypeWithColourMapAndNoLength) {
  TempDir dir;
  // Type 0, length 0, a 6-byte colour map to skip; width 3 pads to 4.
  const std::string file = Header(3, 2, 8, 0, 0, 1, 6) + "cmapcm" +
                           std::string("\x01\x02\x03\x00\x04\x05\x06", 7);
  WriteText(dir / "old.ras", file);
  const GreyImage image = ReadSunRaster(dir / "old.ras");
  EXPECT_EQ(image.values, std::vector<double>({1, 2, 3, 4, 5, 6}));
}

TEST(IoSunRasterTest, Refusals) {
  TempDir dir;
  WriteText(dir / "rle.ras", Header(2, 1, 8, 2, 2, 0, 0) + "ab");
  ExpectRefused(dir / "rle.ras", "RLE");
  WriteText(dir / "rgb.ras", Header(2, 1, 24, 6, 1, 0, 0) + "abcdef");
  ExpectRefused(dir / "rgb.ras", "depth");
  WriteText(dir / "huge.ras", Header(32768, 32768, 8, 0, 1, 0, 0));
  ExpectRefused(dir / "huge.ras", "absurd");
  WriteText(dir / "neg.ras", Header(-4, 2, 8, 0, 1, 0, 0));
  ExpectRefused(dir / "neg.ras", "negative");
  WriteText(dir / "big.ras", Header(10000, 10000, 8, 0, 1, 0, 0) + "xx");
  ExpectRefused(dir / "big.ras", "truncated");
  WriteText(dir / "map.ras", Header(2, 1, 8, 2, 1, 1, 1000) + "ab");
  ExpectRefused(dir / "map.ras", "colour map");
  WriteText(dir / "short_header.ras",
            Header(2, 1, 8, 2, 1, 0, 0).substr(0, 20));
  ExpectRefused(dir / "short_header.ras", "truncated");

  WriteSunRaster(dir / "ok.range", 7, 4, Ramp(28));
  const std::string bytes = ReadText(dir / "ok.range");
  WriteText(dir / "cut.range", bytes.substr(0, bytes.size() - 2));
  ExpectRefused(dir / "cut.range", "truncated");
  WriteText(dir / "magic.range", "P5 1 1 255\n\x01");
  ExpectRefused(dir / "magic.range", "magic");
  ExpectRefused(dir / "missing.range", "not found");
  EXPECT_THROW(WriteSunRaster(dir / "x.ras", 3, 3, Ramp(8)),
               std::invalid_argument);
}

TEST(IoSunRasterTest, RealAbwImage) {
  RANGEBREP_REQUIRE_SHARED(abw, "abw");
  const GreyImage range = ReadSunRaster(abw + "/abw.test.0.range");
  EXPECT_EQ(range.width, 512);
  EXPECT_EQ(range.height, 512);
  const GreyImage truth = ReadSunRaster(abw + "/abw.test.0.gt-seg");
  ASSERT_EQ(truth.values.size(), 512u * 512u);
  int regions = 0;
  for (double v : truth.values) regions = std::max(regions, int(v));
  EXPECT_GE(regions, 10);  // labels from 10 upward are true regions
}

}  // namespace
}  // namespace rangebrep
