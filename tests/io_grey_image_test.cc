// ReadGreyImage (PNG, PGM, TIFF), the PNG writers and ReadLabelImage.
#include <gtest/gtest.h>
#include <tiffio.h>

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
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

// Reading path must fail with a message naming it and holding word.
void ExpectRefused(const std::string& path, const std::string& word) {
  const std::string message = ErrorOf([&] { ReadGreyImage(path); });
  EXPECT_TRUE(Has(message, path));
  EXPECT_TRUE(Has(message, word));
}

std::vector<double> AsDoubles(const std::vector<uint16_t>& v) {
  return std::vector<double>(v.begin(), v.end());
}

TEST(IoGreyImageTest, Png16RoundTrip) {
  TempDir dir;
  const std::vector<uint16_t> pixels = {0, 1, 255, 256, 40000, 65535};
  WritePng16(dir / "a.png", 3, 2, pixels);
  const GreyImage image = ReadGreyImage(dir / "a.png");
  EXPECT_EQ(image.width, 3);
  EXPECT_EQ(image.height, 2);
  EXPECT_EQ(image.bits, 16);
  EXPECT_FALSE(image.is_float);
  EXPECT_EQ(image.values, AsDoubles(pixels));
  const LabelImage labels = ReadLabelImage(dir / "a.png");
  EXPECT_EQ(labels.width, 3);
  EXPECT_EQ(labels.labels, std::vector<int>({0, 1, 255, 256, 40000, 65535}));
}

TEST(IoGreyImageTest, Png8RoundTripDetectedByContentNotName) {
  TempDir dir;
  const std::vector<uint8_t> pixels = {0, 7, 128, 255, 3};
  WritePng8(dir / "mask.dat", 5, 1, pixels);
  const GreyImage image = ReadGreyImage(dir / "mask.dat");
  EXPECT_EQ(image.width, 5);
  EXPECT_EQ(image.height, 1);
  EXPECT_EQ(image.bits, 8);
  EXPECT_EQ(image.values, std::vector<double>({0, 7, 128, 255, 3}));
  EXPECT_EQ(ReadLabelImage(dir / "mask.dat").labels,
            std::vector<int>({0, 7, 128, 255, 3}));
}

TEST(IoGreyImageTest, RgbPngIsWrittenInRgbOrderAndRefusedAsGrey) {
  TempDir dir;
  const std::vector<uint8_t> rgb = {255, 0, 0, 0, 0, 200};
  WritePngRgb(dir / "c.png", 2, 1, rgb);
  const cv::Mat bgr = cv::imread(dir / "c.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(200, 0, 0));
  ExpectRefused(dir / "c.png", "colour");
}

TEST(IoGreyImageTest, WritersRefuseWrongPixelCounts) {
  TempDir dir;
  EXPECT_THROW(WritePng16(dir / "x.png", 2, 2, {1, 2, 3}),
               std::invalid_argument);
  EXPECT_THROW(WritePng8(dir / "x.png", 0, 2, {}), std::invalid_argument);
  EXPECT_THROW(WritePngRgb(dir / "x.png", 1, 1, {1, 2}), std::invalid_argument);
}

TEST(IoGreyImageTest, TruncatedPngIsRefused) {
  TempDir dir;
  std::vector<uint16_t> pixels(64 * 64);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = (i * 7919) % 65536;
  WritePng16(dir / "full.png", 64, 64, pixels);
  const std::string bytes = ReadText(dir / "full.png");
  WriteText(dir / "cut.png", bytes.substr(0, bytes.size() / 2));
  ExpectRefused(dir / "cut.png", "corrupt or truncated PNG");
  WriteText(dir / "header_only.png", bytes.substr(0, 20));
  ExpectRefused(dir / "header_only.png", "truncated");
}

// A PNG signature and IHDR chunk (CRC left zero: it is checked after us).
std::string PngHeader(uint32_t width, uint32_t height, int depth, int colour) {
  std::string out("\x89PNG\r\n\x1a\n", 8);
  auto be32 = [&](uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out.push_back(char((v >> s) & 0xff));
  };
  be32(13);
  out += "IHDR";
  be32(width);
  be32(height);
  out.push_back(char(depth));
  out.push_back(char(colour));
  out.append(3, '\0');
  be32(0);
  return out;
}

TEST(IoGreyImageTest, AbsurdPngSizeRefusedBeforeDecoding) {
  TempDir dir;
  WriteText(dir / "huge.png", PngHeader(1u << 20, 1u << 20, 16, 0));
  ExpectRefused(dir / "huge.png", "absurd");
  // Under the pixel limit but far more than 60 bytes of deflate can hold.
  WriteText(dir / "big.png",
            PngHeader(10000, 10000, 8, 0) + std::string(20, '\0'));
  ExpectRefused(dir / "big.png", "more than the file can hold");
  WriteText(dir / "zero.png", PngHeader(0, 10, 8, 0));
  ExpectRefused(dir / "zero.png", "empty");
  WriteText(dir / "palette.png", PngHeader(4, 4, 8, 3));
  ExpectRefused(dir / "palette.png", "colour");
  WriteText(dir / "grey4.png", PngHeader(4, 4, 4, 0));
  ExpectRefused(dir / "grey4.png", "bit depth");
}

TEST(IoGreyImageTest, PgmAsciiWithComments) {
  TempDir dir;
  WriteText(dir / "a.pgm",
            "P2\n# a comment\n3 2 # trailing comment\n255\n"
            "0 1 2\n# in the raster\n253 254 255\n");
  const GreyImage image = ReadGreyImage(dir / "a.pgm");
  EXPECT_EQ(image.width, 3);
  EXPECT_EQ(image.height, 2);
  EXPECT_EQ(image.bits, 8);
  EXPECT_EQ(image.values, std::vector<double>({0, 1, 2, 253, 254, 255}));
  WriteText(dir / "b.pgm", "P2 2 1 65535 65535 300");
  const GreyImage wide = ReadGreyImage(dir / "b.pgm");
  EXPECT_EQ(wide.bits, 16);
  EXPECT_EQ(wide.values, std::vector<double>({65535, 300}));
}

TEST(IoGreyImageTest, PgmBinary8And16Bit) {
  TempDir dir;
  WriteText(dir / "a.pgm", std::string("P5\n#c\n3 1\n255\n\x00\x0a\xff", 17));
  GreyImage image = ReadGreyImage(dir / "a.pgm");
  EXPECT_EQ(image.bits, 8);
  EXPECT_EQ(image.values, std::vector<double>({0, 10, 255}));
  // 16-bit samples are big-endian; the raster starts right after one
  // whitespace byte, even if that raster byte is itself whitespace.
  WriteText(dir / "b.pgm", std::string("P5 2 1 65535\n\x0a\x01\xff\xfe", 17));
  image = ReadGreyImage(dir / "b.pgm");
  EXPECT_EQ(image.bits, 16);
  EXPECT_EQ(image.values, std::vector<double>({0x0a01, 0xfffe}));
}

TEST(IoGreyImageTest, BadPgmIsRefused) {
  TempDir dir;
  WriteText(dir / "short.pgm", std::string("P5 3 1 255\n\x01\x02", 13));
  ExpectRefused(dir / "short.pgm", "truncated");
  WriteText(dir / "short16.pgm", std::string("P5 2 1 65535\n\x01\x02\x03", 16));
  ExpectRefused(dir / "short16.pgm", "truncated");
  WriteText(dir / "short.txt", "P2 3 2 255 1 2 3 4 5");
  ExpectRefused(dir / "short.txt", "truncated");
  WriteText(dir / "huge.pgm", "P5 100000 100000 255\n");
  ExpectRefused(dir / "huge.pgm", "absurd");
  // Under the pixel limit, but not in a 20-byte file.
  WriteText(dir / "big.pgm", "P5 10000 10000 255\n");
  ExpectRefused(dir / "big.pgm", "truncated");
  WriteText(dir / "big2.pgm", "P2 10000 10000 255\n");
  ExpectRefused(dir / "big2.pgm", "truncated");
  WriteText(dir / "over.pgm", "P2 2 1 100 50 101");
  ExpectRefused(dir / "over.pgm", "out of range");
  WriteText(dir / "word.pgm", "P2 2 x 100 50 101");
  ExpectRefused(dir / "word.pgm", "height");
  WriteText(dir / "maxval.pgm", "P5 1 1 70000\n\x01");
  ExpectRefused(dir / "maxval.pgm", "maxval");
}

TEST(IoGreyImageTest, WrongMagicMissingAndEmpty) {
  TempDir dir;
  WriteText(dir / "x.png", "hello, not an image");
  ExpectRefused(dir / "x.png", "magic");
  WriteText(dir / "p6.pgm", "P6 1 1 255\nabc");
  ExpectRefused(dir / "p6.pgm", "magic");
  WriteText(dir / "empty.png", "");
  ExpectRefused(dir / "empty.png", "empty");
  ExpectRefused(dir / "missing.png", "not found");
}

TEST(IoGreyImageTest, Tiff16AndFloat) {
  TempDir dir;
  cv::Mat grey16(2, 3, CV_16UC1);
  for (int i = 0; i < 6; ++i) grey16.at<uint16_t>(i / 3, i % 3) = i * 10000;
  ASSERT_TRUE(cv::imwrite(dir / "a.tif", grey16));
  GreyImage image = ReadGreyImage(dir / "a.tif");
  EXPECT_EQ(image.width, 3);
  EXPECT_EQ(image.height, 2);
  EXPECT_EQ(image.bits, 16);
  EXPECT_FALSE(image.is_float);
  EXPECT_EQ(image.values,
            std::vector<double>({0, 10000, 20000, 30000, 40000, 50000}));

  cv::Mat depth(1, 4, CV_32FC1);
  depth.at<float>(0, 0) = 1.5f;
  depth.at<float>(0, 1) = std::nanf("");
  depth.at<float>(0, 2) = 0.0f;
  depth.at<float>(0, 3) = 1234.25f;
  ASSERT_TRUE(cv::imwrite(dir / "d.tiff", depth));
  image = ReadGreyImage(dir / "d.tiff");
  EXPECT_EQ(image.width, 4);
  EXPECT_EQ(image.bits, 32);
  EXPECT_TRUE(image.is_float);
  ASSERT_EQ(image.values.size(), 4u);
  EXPECT_EQ(image.values[0], 1.5);
  EXPECT_TRUE(std::isnan(image.values[1]));
  EXPECT_EQ(image.values[2], 0.0);
  EXPECT_EQ(image.values[3], 1234.25);
  EXPECT_TRUE(Has(ErrorOf([&] { ReadLabelImage(dir / "d.tiff"); }), "float"));

  cv::Mat grey8(1, 2, CV_8UC1);
  grey8.at<uint8_t>(0, 0) = 3;
  grey8.at<uint8_t>(0, 1) = 250;
  ASSERT_TRUE(cv::imwrite(dir / "g.tif", grey8));
  image = ReadGreyImage(dir / "g.tif");
  EXPECT_EQ(image.bits, 8);
  EXPECT_EQ(image.values, std::vector<double>({3, 250}));
}

// Tiles (partly outside the image), LZW and big-endian samples: written
// by libtiff, so the reader's tile path and byte order are checked too.
TEST(IoGreyImageTest, TiledCompressedBigEndianTiff) {
  TempDir dir;
  const std::string path = dir / "tiled.tif";
  constexpr int kWidth = 37, kHeight = 23, kTile = 16;
  auto value = [](int u, int v) { return static_cast<uint16_t>(u * 1000 + v); };
  TIFF* tiff = TIFFOpen(path.c_str(), "wb");
  ASSERT_NE(tiff, nullptr);
  TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, kWidth);
  TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, kHeight);
  TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, 16);
  TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, 1);
  TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
  TIFFSetField(tiff, TIFFTAG_COMPRESSION, COMPRESSION_LZW);
  TIFFSetField(tiff, TIFFTAG_TILEWIDTH, kTile);
  TIFFSetField(tiff, TIFFTAG_TILELENGTH, kTile);
  std::vector<uint16_t> tile(kTile * kTile);
  for (int y = 0; y < kHeight; y += kTile) {
    for (int x = 0; x < kWidth; x += kTile) {
      for (int k = 0; k < kTile * kTile; ++k) {
        tile[k] = value(x + k % kTile, y + k / kTile);
      }
      ASSERT_GE(TIFFWriteTile(tiff, tile.data(), x, y, 0, 0), 0);
    }
  }
  TIFFClose(tiff);
  ASSERT_EQ(ReadText(path).substr(0, 2), "MM");
  const GreyImage image = ReadGreyImage(path);
  ASSERT_EQ(image.width, kWidth);
  ASSERT_EQ(image.height, kHeight);
  EXPECT_EQ(image.bits, 16);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      ASSERT_EQ(image.values[v * kWidth + u], value(u, v)) << u << "," << v;
    }
  }
  // Cut inside the compressed tiles: refused, naming the file.
  const std::string bytes = ReadText(path);
  WriteText(dir / "cut.tif", bytes.substr(0, bytes.size() / 2));
  ExpectRefused(dir / "cut.tif", "TIFF");
}

// A little-endian TIFF header and IFD with LONG width, height and SHORT
// bits and compression (no strips: these files only test the header).
std::string TiffHeader(uint32_t width, uint32_t height, int bits,
                       int compression) {
  std::string out("II*\0\x08\0\0\0", 8);
  auto le = [&](uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(char((v >> (8 * i)) & 0xff));
  };
  le(4, 2);  // entries
  auto entry = [&](int tag, int type, uint32_t value) {
    le(tag, 2);
    le(type, 2);
    le(1, 4);
    le(value, 4);
  };
  entry(256, 4, width);
  entry(257, 4, height);
  entry(258, 3, bits);
  entry(259, 3, compression);
  le(0, 4);  // no next IFD
  return out;
}

TEST(IoGreyImageTest, BadTiffIsRefused) {
  TempDir dir;
  cv::Mat colour(2, 2, CV_8UC3, cv::Scalar(1, 2, 3));
  ASSERT_TRUE(cv::imwrite(dir / "c.tif", colour));
  ExpectRefused(dir / "c.tif", "colour");

  cv::Mat grey16(64, 64, CV_16UC1, cv::Scalar(4321));
  const std::vector<int> no_compression = {cv::IMWRITE_TIFF_COMPRESSION, 1};
  ASSERT_TRUE(cv::imwrite(dir / "a.tif", grey16, no_compression));
  const std::string bytes = ReadText(dir / "a.tif");
  WriteText(dir / "cut.tif", bytes.substr(0, 6));
  ExpectRefused(dir / "cut.tif", "truncated");
  // Hand-made IFDs: 10000x10000 16-bit uncompressed cannot be in 100 bytes;
  // 100000x100000 is over the pixel limit whatever the compression.
  WriteText(dir / "big.tif",
            TiffHeader(10000, 10000, 16, 1) + std::string(100, '\0'));
  ExpectRefused(dir / "big.tif", "can hold");
  WriteText(dir / "lzw.tif", TiffHeader(10000, 10000, 16, 5));
  ExpectRefused(dir / "lzw.tif", "can hold");
  WriteText(dir / "huge.tif", TiffHeader(100000, 100000, 8, 7));
  ExpectRefused(dir / "huge.tif", "absurd");
  WriteText(dir / "bits.tif", TiffHeader(4, 4, 12, 1) + std::string(64, 0));
  ExpectRefused(dir / "bits.tif", "sample type");
  // A little-endian header pointing at an IFD far past the end.
  WriteText(dir / "ifd.tif", std::string("II*\0\xff\xff\x00\x00", 8));
  ExpectRefused(dir / "ifd.tif", "outside the file");
}

}  // namespace
}  // namespace rangebrep
