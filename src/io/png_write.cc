// PNG writers: encoded in memory by libpng, then written atomically.
#include <png.h>

#include <csetjmp>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/decoders.h"
#include "io/png_errors.h"
#include "rangebrep/errors.h"
#include "rangebrep/io.h"

namespace rangebrep {
namespace {

void CheckPixels(const char* function, int width, int height, size_t size,
                 size_t channels) {
  if (width <= 0 || height <= 0 ||
      size != static_cast<size_t>(width) * height * channels) {
    throw std::invalid_argument(std::string(function) + ": " +
                                std::to_string(width) + "x" +
                                std::to_string(height) + " image with " +
                                std::to_string(size) + " values");
  }
}

using io_internal::OnPngError;
using io_internal::OnPngWarning;
using io_internal::PngErrorState;

struct PngSink {
  PngErrorState errors;
  std::string encoded;
};

void WritePngData(png_structp png, png_bytep data, png_size_t length) {
  static_cast<PngSink*>(png_get_io_ptr(png))
      ->encoded.append(reinterpret_cast<const char*>(data), length);
}

void FlushPngData(png_structp) {}

// Encodes rows (big-endian samples, as PNG stores them) into sink->encoded.
// Returns "" or libpng's description of the problem. Nothing with a
// destructor is made between setjmp and longjmp.
std::string EncodePng(int width, int height, int bit_depth, int colour_type,
                      png_bytep* rows, PngSink* sink) {
  png_structp png = png_create_write_struct(
      PNG_LIBPNG_VER_STRING, &sink->errors, OnPngError, OnPngWarning);
  if (png == nullptr) return "cannot start the PNG encoder";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(sink->errors.jump)) {
    png_destroy_write_struct(&png, &info);
    return sink->errors.message.empty() ? "cannot encode"
                                        : sink->errors.message;
  }
  png_set_write_fn(png, sink, WritePngData, FlushPngData);
  png_set_IHDR(png, info, width, height, bit_depth, colour_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return "";
}

// The samples (channels per pixel, 8 or 16 bits) as a PNG file at path.
template <typename Sample>
void EncodeAndWrite(const std::string& path, int width, int height,
                    int channels, int colour_type,
                    const std::vector<Sample>& samples) {
  constexpr int kBytes = sizeof(Sample);
  const size_t row_bytes = static_cast<size_t>(width) * channels * kBytes;
  std::vector<uint8_t> bytes(row_bytes * height);
  for (size_t i = 0; i < samples.size(); ++i) {
    if (kBytes == 2) {
      bytes[2 * i] = static_cast<uint8_t>(samples[i] >> 8);
      bytes[2 * i + 1] = static_cast<uint8_t>(samples[i] & 0xff);
    } else {
      bytes[i] = static_cast<uint8_t>(samples[i]);
    }
  }
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (size_t v = 0; v < rows.size(); ++v) rows[v] = &bytes[v * row_bytes];
  PngSink sink;
  const std::string problem =
      EncodePng(width, height, 8 * kBytes, colour_type, rows.data(), &sink);
  if (!problem.empty()) {
    throw InputError(path, "cannot encode PNG (" + problem + ")");
  }
  WriteFileAtomic(path, sink.encoded);
}

}  // namespace

void WritePng16(const std::string& path, int width, int height,
                const std::vector<uint16_t>& pixels) {
  CheckPixels("WritePng16", width, height, pixels.size(), 1);
  EncodeAndWrite(path, width, height, 1, PNG_COLOR_TYPE_GRAY, pixels);
}

void WritePng8(const std::string& path, int width, int height,
               const std::vector<uint8_t>& pixels) {
  CheckPixels("WritePng8", width, height, pixels.size(), 1);
  EncodeAndWrite(path, width, height, 1, PNG_COLOR_TYPE_GRAY, pixels);
}

void WritePngRgb(const std::string& path, int width, int height,
                 const std::vector<uint8_t>& rgb) {
  CheckPixels("WritePngRgb", width, height, rgb.size(), 3);
  EncodeAndWrite(path, width, height, 3, PNG_COLOR_TYPE_RGB, rgb);
}

}  // namespace rangebrep
