// TIFF grey images (8/16-bit unsigned, 32-bit float, one channel). The
// first IFD is read here to check size and sample format before OpenCV
// decodes anything.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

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

  cv::Mat mat;
  {
    QuietOpenCv quiet;
    try {
      const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1,
                           const_cast<char*>(bytes.data()));
      mat = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception& e) {
      throw InputError(path, "corrupt TIFF data (" + e.msg + ")");
    }
  }
  if (mat.empty()) throw InputError(path, "corrupt or truncated TIFF data");
  const int want = is_float ? CV_32FC1 : info.bits == 16 ? CV_16UC1 : CV_8UC1;
  if (mat.type() != want || mat.cols != info.width || mat.rows != info.height) {
    throw InputError(path,
                     "TIFF decoded to something other than its header "
                     "says (corrupt data or an unsupported variant)");
  }
  GreyImage out;
  out.width = mat.cols;
  out.height = mat.rows;
  out.bits = static_cast<int>(info.bits);
  out.is_float = is_float;
  out.values.resize(static_cast<size_t>(out.width) * out.height);
  size_t i = 0;
  for (int v = 0; v < mat.rows; ++v) {
    for (int u = 0; u < mat.cols; ++u) {
      double value;
      if (is_float) {
        value = mat.at<float>(v, u);
      } else if (info.bits == 16) {
        value = mat.at<uint16_t>(v, u);
      } else {
        value = mat.at<uint8_t>(v, u);
      }
      out.values[i++] = value;
    }
  }
  return out;
}

}  // namespace rangebrep::io_internal
