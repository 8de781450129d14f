// ReadGreyImage and ReadLabelImage: the format is chosen by the first bytes.
#include <cstdint>
#include <string>

#include "io/decoders.h"
#include "rangebrep/errors.h"
#include "rangebrep/io.h"

namespace rangebrep {
namespace io_internal {

void CheckImageSize(const std::string& path, const std::string& what,
                    int64_t width, int64_t height, int64_t max_pixels) {
  if (width <= 0 || height <= 0) {
    throw InputError(path, what + " header gives an empty or negative size " +
                               std::to_string(width) + "x" +
                               std::to_string(height));
  }
  // width, height < 2^32 each here, so the product fits.
  if (width > INT32_MAX || height > INT32_MAX || width * height > max_pixels) {
    throw InputError(path, what + " header claims an absurd size " +
                               std::to_string(width) + "x" +
                               std::to_string(height) + " (limit " +
                               std::to_string(max_pixels) + " pixels)");
  }
}

GreyImage DecodeGreyImage(const std::string& bytes, const std::string& path,
                          int64_t max_pixels) {
  if (bytes.empty()) throw InputError(path, "empty file, not an image");
  if (HasPngMagic(bytes)) return DecodePng(bytes, path, max_pixels);
  if (HasPgmMagic(bytes)) return DecodePgm(bytes, path, max_pixels);
  if (HasTiffMagic(bytes)) return DecodeTiff(bytes, path, max_pixels);
  if (HasSunRasterMagic(bytes)) return DecodeSunRaster(bytes, path, max_pixels);
  throw InputError(path,
                   "unknown image format: wrong magic bytes (expected a PNG, "
                   "PGM (P2/P5), TIFF or Sun rasterfile)");
}

}  // namespace io_internal

GreyImage ReadGreyImage(const std::string& path, int64_t max_pixels) {
  return io_internal::DecodeGreyImage(ReadFileBytes(path), path, max_pixels);
}

LabelImage ReadLabelImage(const std::string& path, int64_t max_pixels) {
  GreyImage grey = ReadGreyImage(path, max_pixels);
  if (grey.is_float) {
    throw InputError(path, "a label image must hold whole numbers, not float");
  }
  LabelImage out;
  out.width = grey.width;
  out.height = grey.height;
  out.labels.reserve(grey.values.size());
  for (double v : grey.values) out.labels.push_back(static_cast<int>(v));
  return out;
}

}  // namespace rangebrep
