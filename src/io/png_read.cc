// PNG grey images: the IHDR is checked here first (size, colour type), so
// libpng only ever decodes what we accept.
#include <png.h>

#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/byte_reader.h"
#include "io/decoders.h"
#include "io/png_errors.h"
#include "rangebrep/errors.h"

namespace rangebrep::io_internal {
namespace {

constexpr char kPngMagic[] = "\x89PNG\r\n\x1a\n";

// Deflate cannot expand data more than 1032 times, so a PNG smaller than
// this cannot hold the pixels its header claims.
constexpr int64_t kMaxDeflateRatio = 1032;

std::string ColourTypeName(int type) {
  switch (type) {
    case 2:
      return "RGB colour";
    case 3:
      return "palette (colour)";
    case 4:
      return "grey+alpha";
    case 6:
      return "RGBA colour";
    default:
      return "colour type " + std::to_string(type);
  }
}

struct PngSource {
  const std::string* bytes;
  size_t offset;
};

void ReadPngData(png_structp png, png_bytep out, png_size_t length) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (source->bytes->size() - source->offset < length) {
    png_error(png, "file ends early");
  }
  std::memcpy(out, source->bytes->data() + source->offset, length);
  source->offset += length;
}

// Decodes the rows of a grey PNG whose header was checked already into
// rows (each row_bytes long). Returns "" or libpng's description of the
// problem. Nothing with a destructor is made between setjmp and longjmp.
std::string DecodePngPixels(const std::string& bytes, int bit_depth,
                            png_bytep* rows, size_t row_bytes) {
  PngErrorState state;
  PngSource source{&bytes, 0};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state,
                                           OnPngError, OnPngWarning);
  if (png == nullptr) return "cannot start the PNG decoder";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(state.jump)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return state.message.empty() ? "cannot decode" : state.message;
  }
  png_set_read_fn(png, &source, ReadPngData);
  // The image size was checked against max_pixels already.
  png_set_user_limits(png, 0x7fffffff, 0x7fffffff);
  png_read_info(png, info);
  if (png_get_bit_depth(png, info) != bit_depth ||
      png_get_rowbytes(png, info) != row_bytes) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "header changed while decoding";
  }
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return "";
}

}  // namespace

bool HasPngMagic(const std::string& bytes) {
  return bytes.compare(0, 8, kPngMagic, 8) == 0;
}

GreyImage DecodePng(const std::string& bytes, const std::string& path,
                    int64_t max_pixels) {
  ByteReader in(bytes, path, "PNG header");
  in.Skip(8);
  const uint32_t length = in.U32(true);
  const std::string_view type = in.Take(4);
  if (type != "IHDR" || length != 13) {
    throw InputError(path, "corrupt PNG: the first chunk is not a valid IHDR");
  }
  const int64_t width = in.U32(true);
  const int64_t height = in.U32(true);
  const int bit_depth = in.U8();
  const int colour_type = in.U8();
  CheckImageSize(path, "PNG", width, height, max_pixels);
  if (colour_type != 0) {
    throw InputError(path, "PNG is " + ColourTypeName(colour_type) +
                               ", not a single-channel grey image");
  }
  if (bit_depth != 8 && bit_depth != 16) {
    throw InputError(path, "unsupported PNG bit depth " +
                               std::to_string(bit_depth) +
                               " (only 8- and 16-bit grey are read)");
  }
  const int64_t raw_bytes = width * height * (bit_depth / 8);
  if (raw_bytes / kMaxDeflateRatio > static_cast<int64_t>(bytes.size())) {
    throw InputError(path, "PNG header claims " + std::to_string(width) + "x" +
                               std::to_string(height) +
                               " pixels, far more than the file can hold "
                               "(truncated or corrupt)");
  }

  // libpng directly, with error and warning handlers that print nothing:
  // the one message the user sees is ours.
  std::vector<uint8_t> pixels(static_cast<size_t>(raw_bytes));
  const size_t row_bytes = static_cast<size_t>(width) * (bit_depth / 8);
  std::vector<png_bytep> rows(static_cast<size_t>(height));
  for (size_t v = 0; v < rows.size(); ++v) rows[v] = &pixels[v * row_bytes];
  const std::string problem =
      DecodePngPixels(bytes, bit_depth, rows.data(), row_bytes);
  if (!problem.empty()) {
    throw InputError(path, "corrupt or truncated PNG data (" + problem + ")");
  }
  GreyImage out;
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.bits = bit_depth;
  out.values.resize(static_cast<size_t>(width) * height);
  for (size_t i = 0; i < out.values.size(); ++i) {
    // PNG stores 16-bit samples big-endian.
    out.values[i] =
        bit_depth == 16 ? (pixels[2 * i] << 8 | pixels[2 * i + 1]) : pixels[i];
  }
  return out;
}

}  // namespace rangebrep::io_internal
