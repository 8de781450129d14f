// A range image as read from a file, before it is given a camera.
#ifndef RANGEBREP_RANGE_IMAGE_H_
#define RANGEBREP_RANGE_IMAGE_H_

#include <cstdint>
#include <vector>

namespace rangebrep {

struct RangeImage {
  int width = 0;
  int height = 0;
  // Raw value per pixel, row-major; depth is camera.DepthFromRaw(raw).
  std::vector<double> raw;
  // 1 where the sensor measured something (raw != 0 and finite).
  std::vector<uint8_t> valid;
  // The raw values' quantisation step: 1 for integer samples, 0 for
  // floating-point ones (no step to speak of).
  double raw_step = 1.0;
  // Region of interest (the thesis's flag image): empty for "everything",
  // else width * height values, 1 = use the pixel.
  std::vector<uint8_t> mask;

  int Index(int u, int v) const { return v * width + u; }
  bool HasMask() const { return !mask.empty(); }
  // Valid and inside the region of interest.
  bool Usable(int i) const { return valid[i] && (mask.empty() || mask[i]); }
};

}  // namespace rangebrep

#endif  // RANGEBREP_RANGE_IMAGE_H_
