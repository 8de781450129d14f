#include "synth/noise.h"

#include <algorithm>
#include <cmath>

namespace rangebrep {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// The neighbour across the largest depth jump from pixel i, or -1.
int JumpNeighbour(const Camera& camera, const std::vector<double>& depth,
                  const std::vector<int>& face, int u, int v) {
  const int w = camera.width, h = camera.height;
  const int i = v * w + u;
  if (face[i] < 0) return -1;
  int best = -1;
  double best_jump = 0.0;
  const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
  for (int k = 0; k < 4; ++k) {
    const int uu = u + du[k], vv = v + dv[k];
    if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
    const int j = vv * w + uu;
    if (face[j] < 0 || face[j] == face[i]) continue;
    const double jump = std::abs(depth[i] - depth[j]);
    const double threshold =
        kMixedJumpFootprints * camera.Footprint(std::min(depth[i], depth[j]));
    if (jump > threshold && jump > best_jump) {
      best = j;
      best_jump = jump;
    }
  }
  return best;
}

}  // namespace

double NoiseRng::Gaussian() {
  const double u1 = 1.0 - Uniform();  // (0, 1]: log is finite
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

uint16_t QuantiseDepth(const Camera& camera, double depth, bool* out_of_range) {
  if (out_of_range != nullptr) *out_of_range = false;
  if (!std::isfinite(depth)) return 0;
  const double q = (depth - camera.depth_offset) / camera.depth_scale;
  if (!(q >= 0.0) || q >= 65535.5) {
    if (out_of_range != nullptr) *out_of_range = true;
    return 0;
  }
  const double r = std::round(q);
  return static_cast<uint16_t>(r < 1.0 ? 1.0 : r);
}

DepthImage MakeDepthImage(const Camera& camera,
                          const std::vector<double>& true_depth,
                          const std::vector<int>& face, const SceneNoise& noise,
                          bool add_noise, uint64_t seed) {
  const int w = camera.width, h = camera.height;
  const size_t n = static_cast<size_t>(w) * h;
  DepthImage out;
  out.raw.assign(n, 0);
  out.dropped.assign(n, 0);
  out.lost.assign(n, 0);
  NoiseRng rng(seed);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      // Five draws for every pixel, used or not, so one pixel's noise does
      // not depend on what the others saw.
      const double u_mixed = rng.Uniform();
      const double weight = rng.Uniform();
      const double gauss = rng.Gaussian();
      const double u_drop = rng.Uniform();
      double z = true_depth[i];
      if (face[i] < 0 || !std::isfinite(z)) continue;
      if (add_noise) {
        if (noise.mixed > 0.0 && u_mixed < noise.mixed) {
          const int j = JumpNeighbour(camera, true_depth, face, u, v);
          if (j >= 0) z = (1.0 - weight) * z + weight * true_depth[j];
        }
        const double s_z2 = noise.sigma_z2 * z * z;
        const double sigma = std::sqrt(noise.sigma * noise.sigma + s_z2 * s_z2);
        z += sigma * gauss;
      }
      bool out_of_range = false;
      out.raw[i] = QuantiseDepth(camera, z, &out_of_range);
      out.lost[i] = out_of_range ? 1 : 0;
      if (add_noise && out.raw[i] != 0 && u_drop < noise.dropout) {
        out.raw[i] = 0;
        out.dropped[i] = 1;
      }
    }
  }
  return out;
}

}  // namespace rangebrep
