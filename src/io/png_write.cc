// PNG writers: encoded in memory by OpenCV, then written atomically.
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/decoders.h"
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

void EncodeAndWrite(const std::string& path, const cv::Mat& mat) {
  std::vector<uchar> encoded;
  bool ok = false;
  {
    io_internal::QuietOpenCv quiet;
    try {
      ok = cv::imencode(".png", mat, encoded);
    } catch (const cv::Exception& e) {
      throw InputError(path, "cannot encode PNG (" + e.msg + ")");
    }
  }
  if (!ok) throw InputError(path, "cannot encode PNG");
  WriteFileAtomic(path, std::string(encoded.begin(), encoded.end()));
}

}  // namespace

void WritePng16(const std::string& path, int width, int height,
                const std::vector<uint16_t>& pixels) {
  CheckPixels("WritePng16", width, height, pixels.size(), 1);
  // OpenCV only reads the buffer here.
  const cv::Mat mat(height, width, CV_16UC1,
                    const_cast<uint16_t*>(pixels.data()));
  EncodeAndWrite(path, mat);
}

void WritePng8(const std::string& path, int width, int height,
               const std::vector<uint8_t>& pixels) {
  CheckPixels("WritePng8", width, height, pixels.size(), 1);
  const cv::Mat mat(height, width, CV_8UC1,
                    const_cast<uint8_t*>(pixels.data()));
  EncodeAndWrite(path, mat);
}

void WritePngRgb(const std::string& path, int width, int height,
                 const std::vector<uint8_t>& rgb) {
  CheckPixels("WritePngRgb", width, height, rgb.size(), 3);
  // OpenCV stores colour as B, G, R.
  cv::Mat bgr(height, width, CV_8UC3);
  size_t i = 0;
  for (int v = 0; v < height; ++v) {
    auto* row = bgr.ptr<cv::Vec3b>(v);
    for (int u = 0; u < width; ++u, i += 3) {
      row[u] = cv::Vec3b(rgb[i + 2], rgb[i + 1], rgb[i]);
    }
  }
  EncodeAndWrite(path, bgr);
}

}  // namespace rangebrep
