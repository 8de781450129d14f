// Sun rasterfiles, 8-bit (SegComp's .range, .gt-seg, .ms-seg). Rows are
// padded to an even number of bytes, as the Sun format requires.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/byte_reader.h"
#include "io/decoders.h"
#include "rangebrep/errors.h"
#include "rangebrep/io.h"

namespace rangebrep {
namespace {

constexpr uint32_t kSunMagic = 0x59a66a95;
constexpr int kHeaderBytes = 32;

// Bytes per stored row of an 8-bit image: width rounded up to even.
int64_t RowBytes(int64_t width) { return width + (width & 1); }

void PutBigEndian32(std::string* out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) {
    out->push_back(static_cast<char>((v >> shift) & 0xff));
  }
}

}  // namespace

namespace io_internal {

bool HasSunRasterMagic(const std::string& bytes) {
  return bytes.size() >= 4 && static_cast<uint8_t>(bytes[0]) == 0x59 &&
         static_cast<uint8_t>(bytes[1]) == 0xa6 &&
         static_cast<uint8_t>(bytes[2]) == 0x6a &&
         static_cast<uint8_t>(bytes[3]) == 0x95;
}

GreyImage DecodeSunRaster(const std::string& bytes, const std::string& path,
                          int64_t max_pixels) {
  ByteReader in(bytes, path, "Sun raster header");
  if (in.U32(true) != kSunMagic) {
    throw InputError(path, "not a Sun rasterfile (wrong magic number)");
  }
  const int64_t width = in.I32BigEndian();
  const int64_t height = in.I32BigEndian();
  const int64_t depth = in.I32BigEndian();
  in.I32BigEndian();  // length: 0 in old (type 0) files, so not trusted
  const int64_t type = in.I32BigEndian();
  in.I32BigEndian();  // maptype: the colour map is skipped whatever it is
  const int64_t map_length = in.I32BigEndian();
  CheckImageSize(path, "Sun raster", width, height, max_pixels);
  if (depth != 8) {
    throw InputError(path, "Sun raster depth " + std::to_string(depth) +
                               " is not supported (only 8-bit)");
  }
  if (type == 2) {
    throw InputError(path,
                     "Sun raster is RLE-compressed (type 2), which is not "
                     "supported; convert it to a standard (type 1) file");
  }
  if (type != 0 && type != 1) {
    throw InputError(path, "Sun raster type " + std::to_string(type) +
                               " is not supported (only 0 and 1)");
  }
  if (map_length < 0 || map_length > static_cast<int64_t>(in.remaining())) {
    throw InputError(path, "truncated Sun raster: colour map of " +
                               std::to_string(map_length) +
                               " bytes does not fit in the file");
  }
  in.Skip(static_cast<size_t>(map_length));
  const int64_t row_bytes = RowBytes(width);
  // Some writers drop the pad byte of the last row: accept that.
  const int64_t need = row_bytes * (height - 1) + width;
  if (need > static_cast<int64_t>(in.remaining())) {
    throw InputError(
        path, "truncated Sun raster data: header claims " +
                  std::to_string(width) + "x" + std::to_string(height) +
                  " pixels (" + std::to_string(need) +
                  " bytes) but the file has " + std::to_string(in.remaining()));
  }
  GreyImage out;
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.bits = 8;
  out.values.resize(static_cast<size_t>(width * height));
  size_t i = 0;
  for (int64_t v = 0; v < height; ++v) {
    const std::string_view row = in.Take(static_cast<size_t>(width));
    if (v + 1 < height) in.Skip(static_cast<size_t>(row_bytes - width));
    for (int64_t u = 0; u < width; ++u) {
      out.values[i++] = static_cast<uint8_t>(row[static_cast<size_t>(u)]);
    }
  }
  return out;
}

}  // namespace io_internal

GreyImage ReadSunRaster(const std::string& path, int64_t max_pixels) {
  const std::string bytes = ReadFileBytes(path);
  if (!io_internal::HasSunRasterMagic(bytes)) {
    throw InputError(path, "not a Sun rasterfile (wrong magic number)");
  }
  return io_internal::DecodeSunRaster(bytes, path, max_pixels);
}

void WriteSunRaster(const std::string& path, int width, int height,
                    const std::vector<uint8_t>& pixels) {
  if (width <= 0 || height <= 0 ||
      pixels.size() != static_cast<size_t>(width) * height) {
    throw std::invalid_argument("WriteSunRaster: " + std::to_string(width) +
                                "x" + std::to_string(height) + " image with " +
                                std::to_string(pixels.size()) + " pixels");
  }
  const int64_t row_bytes = RowBytes(width);
  const int64_t length = row_bytes * height;
  if (length > INT32_MAX) {
    throw std::invalid_argument("WriteSunRaster: image too large");
  }
  std::string out;
  out.reserve(kHeaderBytes + static_cast<size_t>(length));
  PutBigEndian32(&out, kSunMagic);
  PutBigEndian32(&out, static_cast<uint32_t>(width));
  PutBigEndian32(&out, static_cast<uint32_t>(height));
  PutBigEndian32(&out, 8);  // depth
  PutBigEndian32(&out, static_cast<uint32_t>(length));
  PutBigEndian32(&out, 1);  // standard type
  PutBigEndian32(&out, 0);  // no colour map
  PutBigEndian32(&out, 0);
  for (int v = 0; v < height; ++v) {
    const auto* row = pixels.data() + static_cast<size_t>(v) * width;
    out.append(reinterpret_cast<const char*>(row), static_cast<size_t>(width));
    if (row_bytes > width) out.push_back('\0');
  }
  WriteFileAtomic(path, out);
}

}  // namespace rangebrep
