// ReadDepthInput: a depth image, its camera and its mask, checked against
// each other.
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/decoders.h"
#include "rangebrep/errors.h"
#include "rangebrep/io.h"

namespace rangebrep {
namespace {

std::string SizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

std::string FileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

bool FileExists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

void ReadMask(const std::string& mask_path, const DepthInput& input,
              int64_t max_pixels, RangeImage* image) {
  const GreyImage mask = ReadGreyImage(mask_path, max_pixels);
  if (mask.width != image->width || mask.height != image->height) {
    throw InputError(mask_path, "mask is " + SizeText(mask.width, mask.height) +
                                    " but the depth image " + input.depth_path +
                                    " is " +
                                    SizeText(image->width, image->height));
  }
  image->mask.resize(mask.values.size());
  for (size_t i = 0; i < mask.values.size(); ++i) {
    image->mask[i] = mask.values[i] != 0.0 ? 1 : 0;
  }
}

}  // namespace

RangeImage RangeImageFromGrey(const GreyImage& grey, const std::string& path) {
  RangeImage image;
  image.width = grey.width;
  image.height = grey.height;
  image.raw_step = grey.is_float ? 0.0 : 1.0;
  image.raw.assign(grey.values.size(), 0.0);
  image.valid.assign(grey.values.size(), 0);
  for (size_t i = 0; i < grey.values.size(); ++i) {
    const double raw = grey.values[i];
    if (std::isnan(raw)) continue;
    if (raw < 0.0) {
      const size_t u = i % static_cast<size_t>(grey.width);
      const size_t v = i / static_cast<size_t>(grey.width);
      throw InputError(path, "negative depth at pixel (" + std::to_string(u) +
                                 ", " + std::to_string(v) + ")");
    }
    if (raw == 0.0 || !std::isfinite(raw)) continue;
    image.raw[i] = raw;
    image.valid[i] = 1;
  }
  return image;
}

void DepthInputOptions::Check() const {
  if (max_pixels <= 0) {
    throw std::invalid_argument(
        "DepthInputOptions: max_pixels must be "
        "positive");
  }
}

DepthInput ReadDepthInput(const std::string& path,
                          const DepthInputOptions& options) {
  options.Check();
  DepthInput input;
  input.depth_path = path;
  const std::string bytes = ReadFileBytes(path);
  const std::string prefix = ScenePrefix(path);
  const bool abw = io_internal::HasSunRasterMagic(bytes);

  GreyImage grey =
      io_internal::DecodeGreyImage(bytes, path, options.max_pixels);
  input.image = RangeImageFromGrey(grey, path);
  grey.values.clear();
  grey.values.shrink_to_fit();

  if (!options.camera_path.empty()) {
    input.camera_path = options.camera_path;
    input.camera = ReadCameraJson(input.camera_path);
  } else if (abw) {
    try {
      input.camera =
          AbwCamera(FileName(path), input.image.width, input.image.height);
      input.camera.Check();
    } catch (const std::exception& e) {
      throw InputError(path,
                       std::string("no ABW camera for this file: ") + e.what());
    }
  } else {
    input.camera_path = prefix + ".camera.json";
    if (!FileExists(input.camera_path)) {
      throw InputError(input.camera_path,
                       "camera file not found (looked for it beside " + path +
                           "); pass --camera FILE");
    }
    input.camera = ReadCameraJson(input.camera_path);
  }
  if (input.camera.width != input.image.width ||
      input.camera.height != input.image.height) {
    const std::string camera_name =
        input.camera_path.empty() ? "the ABW camera" : input.camera_path;
    throw InputError(
        path, "image is " + SizeText(input.image.width, input.image.height) +
                  " but camera " + camera_name + " is " +
                  SizeText(input.camera.width, input.camera.height));
  }

  if (!options.mask_path.empty()) {
    input.mask_path = options.mask_path;
  } else if (FileExists(prefix + ".mask.png")) {
    input.mask_path = prefix + ".mask.png";
  }
  if (!input.mask_path.empty()) {
    ReadMask(input.mask_path, input, options.max_pixels, &input.image);
  }
  return input;
}

}  // namespace rangebrep
