// PGM, P2 (ascii) and P5 (binary), parsed here so that truncation is
// detected exactly and no size is trusted before it is checked.
#include <cstdint>
#include <string>

#include "io/byte_reader.h"
#include "io/decoders.h"
#include "io/text_scanner.h"
#include "rangebrep/errors.h"

namespace rangebrep::io_internal {

bool HasPgmMagic(const std::string& bytes) {
  return bytes.size() >= 2 && bytes[0] == 'P' &&
         (bytes[1] == '2' || bytes[1] == '5');
}

GreyImage DecodePgm(const std::string& bytes, const std::string& path,
                    int64_t max_pixels) {
  const bool binary = bytes[1] == '5';
  TextScanner header(bytes, path, "PGM header", /*comments=*/true);
  header.set_position(2);
  const int64_t width = header.Int("PGM width", 0, INT64_MAX);
  const int64_t height = header.Int("PGM height", 0, INT64_MAX);
  const int64_t maxval = header.Int("PGM maxval", 1, 65535);
  CheckImageSize(path, "PGM", width, height, max_pixels);
  const int64_t pixels = width * height;

  GreyImage out;
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.bits = maxval < 256 ? 8 : 16;

  if (binary) {
    // Exactly one whitespace byte separates maxval from the raster.
    size_t start = header.position() + 1;
    const int bytes_per_pixel = maxval < 256 ? 1 : 2;
    const int64_t left =
        static_cast<int64_t>(bytes.size()) - static_cast<int64_t>(start);
    if (left < 0 || pixels * bytes_per_pixel > left) {
      throw InputError(path, "truncated PGM data: header claims " +
                                 std::to_string(width) + "x" +
                                 std::to_string(height) + " pixels (" +
                                 std::to_string(pixels * bytes_per_pixel) +
                                 " bytes) but the file has " +
                                 std::to_string(left < 0 ? 0 : left));
    }
    ByteReader in(bytes, path, "PGM data");
    in.Skip(start);
    out.values.resize(static_cast<size_t>(pixels));
    for (int64_t i = 0; i < pixels; ++i) {
      const int value = bytes_per_pixel == 1 ? in.U8() : in.U16(true);
      if (value > maxval) {
        throw InputError(path, "PGM pixel " + std::to_string(i) + " is " +
                                   std::to_string(value) + ", above maxval " +
                                   std::to_string(maxval));
      }
      out.values[static_cast<size_t>(i)] = value;
    }
    return out;
  }

  // Each ascii value takes at least two bytes (a digit and a separator), so
  // a smaller file cannot hold the claimed raster.
  const int64_t left = static_cast<int64_t>(header.remaining());
  if (pixels > (left + 1) / 2) {
    throw InputError(path, "truncated PGM data: header claims " +
                               std::to_string(width) + "x" +
                               std::to_string(height) +
                               " pixels but the file has only " +
                               std::to_string(left) + " bytes left");
  }
  TextScanner raster(bytes, path, "PGM data", /*comments=*/true);
  raster.set_position(header.position());
  out.values.resize(static_cast<size_t>(pixels));
  for (int64_t i = 0; i < pixels; ++i) {
    out.values[static_cast<size_t>(i)] =
        static_cast<double>(raster.Int("PGM pixel value", 0, maxval));
  }
  return out;
}

}  // namespace rangebrep::io_internal
