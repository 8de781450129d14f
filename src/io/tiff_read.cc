// TIFF grey images (8/16-bit unsigned, 32-bit float, one channel). The
// first IFD is read here to check size and sample format before libtiff
// decodes anything.
#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/byte_reader.h"
#include "io/decoders.h"
#include "rangebrep/errors.h"

namespace rangebrep::io_internal {
namespace {

struct TiffInfo {
  int64_t width = -1;
  int64_t height = -1;
  int64_t bits = 1;  // TIFF defaults
  int64_t samples = 1;
  int64_t sample_format = 1;  // 1 unsigned, 2 signed, 3 float
  int64_t compression = 1;    // 1 = none
};

TiffInfo ReadFirstIfd(const std::string& bytes, const std::string& path) {
  const bool big = bytes[0] == 'M';
  ByteReader header(bytes, path, "TIFF header");
  header.Skip(4);
  const uint32_t ifd = header.U32(big);
  if (ifd < 8 || ifd >= bytes.size()) {
    throw InputError(path, "corrupt or truncated TIFF: first IFD offset " +
                               std::to_string(ifd) + " is outside the file");
  }
  ByteReader in(std::string_view(bytes).substr(ifd), path, "TIFF IFD");
  const int entries = in.U16(big);
  TiffInfo info;
  for (int e = 0; e < entries; ++e) {
    const int tag = in.U16(big);
    const int type = in.U16(big);
    const uint32_t count = in.U32(big);
    const std::string_view field = in.Take(4);
    // Only single SHORT or LONG values matter here; they sit in the entry.
    if (count != 1 || (type != 3 && type != 4)) {
      if (tag == 258 && count > 1)
        info.samples = std::max<int64_t>(2, info.samples);
      continue;
    }
    ByteReader value(field, path, "TIFF IFD entry");
    const int64_t v = type == 3 ? value.U16(big) : value.U32(big);
    switch (tag) {
      case 256:
        info.width = v;
        break;
      case 257:
        info.height = v;
        break;
      case 258:
        info.bits = v;
        break;
      case 259:
        info.compression = v;
        break;
      case 277:
        info.samples = v;
        break;
      case 339:
        info.sample_format = v;
        break;
      default:
        break;
    }
  }
  return info;
}

// The file's bytes as libtiff's client I/O (read only).
struct TiffSource {
  const std::string* bytes;
  toff_t offset = 0;
  std::string problem;  // libtiff's first error message
};

tsize_t ReadTiff(thandle_t handle, tdata_t out, tsize_t size) {
  auto* source = static_cast<TiffSource*>(handle);
  const toff_t left = source->bytes->size() -
                      std::min<toff_t>(source->offset, source->bytes->size());
  const toff_t n = std::min<toff_t>(left, static_cast<toff_t>(size));
  std::memcpy(out, source->bytes->data() + source->offset, n);
  source->offset += n;
  return static_cast<tsize_t>(n);
}

tsize_t WriteTiff(thandle_t, tdata_t, tsize_t) { return 0; }

toff_t SeekTiff(thandle_t handle, toff_t offset, int whence) {
  auto* source = static_cast<TiffSource*>(handle);
  if (whence == SEEK_CUR) offset += source->offset;
  if (whence == SEEK_END) offset += source->bytes->size();
  source->offset = offset;
  return offset;
}

int CloseTiff(thandle_t) { return 0; }

toff_t TiffSize(thandle_t handle) {
  return static_cast<TiffSource*>(handle)->bytes->size();
}

int MapTiff(thandle_t, tdata_t*, toff_t*) { return 0; }
void UnmapTiff(thandle_t, tdata_t, toff_t) {}

// Keeps libtiff's first error for our message, and prints nothing.
int OnTiffError(TIFF*, void* user_data, const char*, const char* format,
                va_list args) {
  auto* source = static_cast<TiffSource*>(user_data);
  if (source->problem.empty()) {
    char text[256];
    std::vsnprintf(text, sizeof text, format, args);
    source->problem = text;
  }
  return 1;
}

int OnTiffWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

// Decodes the first image's samples (sample_bytes each, width x height,
// strips or tiles, any codec libtiff has) into out, row by row. Returns ""
// or what went wrong.
std::string DecodeTiffPixels(const std::string& bytes, int64_t width,
                             int64_t height, int sample_bytes,
                             std::vector<uint8_t>* out) {
  TiffSource source{&bytes, 0, ""};
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(options, OnTiffError, &source);
  TIFFOpenOptionsSetWarningHandlerExtR(options, OnTiffWarning, &source);
  TIFF* tiff =
      TIFFClientOpenExt("memory", "rm", &source, ReadTiff, WriteTiff, SeekTiff,
                        CloseTiff, TiffSize, MapTiff, UnmapTiff, options);
  TIFFOpenOptionsFree(options);
  if (tiff == nullptr) {
    return source.problem.empty() ? "cannot open" : source.problem;
  }
  uint32_t w = 0, h = 0;
  uint16_t bits = 0, samples = 0;
  TIFFGetField(tiff, TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(tiff, TIFFTAG_IMAGELENGTH, &h);
  TIFFGetFieldDefaulted(tiff, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tiff, TIFFTAG_SAMPLESPERPIXEL, &samples);
  if (w != width || h != height || bits != 8 * sample_bytes || samples != 1) {
    TIFFClose(tiff);
    return "the decoder reads another size or sample type than the header "
           "gives";
  }
  const size_t row_bytes = static_cast<size_t>(width) * sample_bytes;
  out->assign(row_bytes * height, 0);
  bool ok = true;
  if (TIFFIsTiled(tiff)) {
    uint32_t tile_w = 0, tile_h = 0;
    TIFFGetField(tiff, TIFFTAG_TILEWIDTH, &tile_w);
    TIFFGetField(tiff, TIFFTAG_TILELENGTH, &tile_h);
    const tmsize_t tile_bytes = TIFFTileSize(tiff);
    if (tile_w == 0 || tile_h == 0 ||
        tile_bytes != static_cast<tmsize_t>(tile_w) * tile_h * sample_bytes) {
      TIFFClose(tiff);
      return "unsupported tile layout";
    }
    std::vector<uint8_t> tile(static_cast<size_t>(tile_bytes));
    for (uint32_t y = 0; ok && y < h; y += tile_h) {
      for (uint32_t x = 0; ok && x < w; x += tile_w) {
        ok = TIFFReadTile(tiff, tile.data(), x, y, 0, 0) >= 0;
        const uint32_t cols = std::min(tile_w, w - x);
        for (uint32_t r = 0; ok && r < tile_h && y + r < h; ++r) {
          std::memcpy(
              out->data() + (y + r) * row_bytes + x * sample_bytes,
              tile.data() + static_cast<size_t>(r) * tile_w * sample_bytes,
              static_cast<size_t>(cols) * sample_bytes);
        }
      }
    }
  } else {
    if (TIFFScanlineSize(tiff) != static_cast<tmsize_t>(row_bytes)) {
      TIFFClose(tiff);
      return "unsupported strip layout";
    }
    for (uint32_t y = 0; ok && y < h; ++y) {
      ok = TIFFReadScanline(tiff, out->data() + y * row_bytes, y, 0) >= 0;
    }
  }
  TIFFClose(tiff);
  if (!ok) return source.problem.empty() ? "cannot decode" : source.problem;
  return "";
}

}  // namespace

bool HasTiffMagic(const std::string& bytes) {
  return bytes.compare(0, 4, "II*\0", 4) == 0 ||
         bytes.compare(0, 4, "MM\0*", 4) == 0;
}

GreyImage DecodeTiff(const std::string& bytes, const std::string& path,
                     int64_t max_pixels) {
  const TiffInfo info = ReadFirstIfd(bytes, path);
  if (info.width < 0 || info.height < 0) {
    throw InputError(path, "corrupt TIFF: no image width or height tag");
  }
  CheckImageSize(path, "TIFF", info.width, info.height, max_pixels);
  if (info.samples != 1) {
    throw InputError(path, "TIFF has " + std::to_string(info.samples) +
                               " samples per pixel (colour?), not one grey "
                               "channel");
  }
  const bool is_float = info.sample_format == 3;
  const bool ok =
      (info.sample_format == 1 && (info.bits == 8 || info.bits == 16)) ||
      (is_float && info.bits == 32);
  if (!ok) {
    throw InputError(path, "unsupported TIFF sample type (" +
                               std::to_string(info.bits) + "-bit, format " +
                               std::to_string(info.sample_format) +
                               "): only 8/16-bit unsigned and 32-bit float "
                               "are read");
  }
  // The pixels must fit in the file: exactly when uncompressed, and within
  // the codec's best ratio for the classic lossless ones (deflate 1032:1,
  // LZW about 1365:1, PackBits 64:1). Other codecs: only max_pixels.
  const int64_t raw_bytes = info.width * info.height * (info.bits / 8);
  int64_t max_ratio = 0;
  if (info.compression == 1) max_ratio = 1;
  if (info.compression == 5 || info.compression == 8 ||
      info.compression == 32946 || info.compression == 32773) {
    max_ratio = 2048;
  }
  if (max_ratio > 0 &&
      raw_bytes / max_ratio > static_cast<int64_t>(bytes.size())) {
    throw InputError(
        path, "truncated TIFF: header claims " + std::to_string(info.width) +
                  "x" + std::to_string(info.height) +
                  " pixels, more than the file's " +
                  std::to_string(bytes.size()) + " bytes can hold");
  }
  if (bytes.size() > static_cast<size_t>(INT32_MAX)) {
    throw InputError(path, "TIFF file too large to decode (over 2 GB)");
  }

  const int sample_bytes = static_cast<int>(info.bits / 8);
  std::vector<uint8_t> pixels;
  const std::string problem =
      DecodeTiffPixels(bytes, info.width, info.height, sample_bytes, &pixels);
  if (!problem.empty()) {
    throw InputError(path, "corrupt or truncated TIFF data (" + problem + ")");
  }
  GreyImage out;
  out.width = static_cast<int>(info.width);
  out.height = static_cast<int>(info.height);
  out.bits = static_cast<int>(info.bits);
  out.is_float = is_float;
  out.values.resize(static_cast<size_t>(out.width) * out.height);
  // libtiff gives the samples in the machine's byte order.
  for (size_t i = 0; i < out.values.size(); ++i) {
    const uint8_t* sample = pixels.data() + i * sample_bytes;
    if (is_float) {
      float value;
      std::memcpy(&value, sample, sizeof value);
      out.values[i] = value;
    } else if (sample_bytes == 2) {
      uint16_t value;
      std::memcpy(&value, sample, sizeof value);
      out.values[i] = value;
    } else {
      out.values[i] = *sample;
    }
  }
  return out;
}

}  // namespace rangebrep::io_internal
