// Sensor noise of synthetic range images (see synth.h for the model).
#ifndef RANGEBREP_SYNTH_NOISE_H_
#define RANGEBREP_SYNTH_NOISE_H_

#include <cstdint>
#include <random>
#include <vector>

#include "rangebrep/camera.h"
#include "rangebrep/synth.h"

namespace rangebrep {

// Uniform and Gaussian numbers from std::mt19937_64's raw output with our
// own transforms, so the stream is the same on every standard library.
class NoiseRng {
 public:
  explicit NoiseRng(uint64_t seed) : engine_(seed) {}
  // [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Standard normal by Box-Muller (one of the pair), two draws.
  double Gaussian();

 private:
  std::mt19937_64 engine_;
};

struct DepthImage {
  std::vector<uint16_t> raw;     // 0 = no measurement
  std::vector<uint8_t> dropped;  // 1 = lost to dropout (keeps its label)
  std::vector<uint8_t> lost;     // 1 = depth outside the sensor's range
};

// raw = round((Z - offset) / scale), at least 1; 0 when Z is NaN, below the
// offset or beyond 65535 (then *out_of_range is set, if given).
uint16_t QuantiseDepth(const Camera& camera, double depth,
                       bool* out_of_range = nullptr);

// The measured image of the true depth (NaN = no surface) and the face seen
// at each pixel (-1 = none). Without add_noise only quantisation happens.
DepthImage MakeDepthImage(const Camera& camera,
                          const std::vector<double>& true_depth,
                          const std::vector<int>& face, const SceneNoise& noise,
                          bool add_noise, uint64_t seed);

}  // namespace rangebrep

#endif  // RANGEBREP_SYNTH_NOISE_H_
