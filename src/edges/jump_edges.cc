// Jump edge map (thesis 3.2.1): Sobel on depth, with a threshold derived
// from the image's own noise and the camera instead of a hand-set one.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "edges/simd_clones.h"
#include "rangebrep/edges.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rangebrep {
namespace {

// Whether d > factor * camera.Footprint(z), bit for bit, without the
// division unless it is close: the product form is within a few ulps of
// the quotient form, far inside the 0.1% margins.
class FootprintTest {
 public:
  FootprintTest(const Camera& camera, double factor)
      : pinhole_(camera.IsPinhole()),
        root_(std::sqrt(camera.fx * camera.fy)),
        factor_(factor),
        ortho_limit_(factor * camera.pixel_size) {}

  bool Exceeds(double d, double z) const {
    if (!pinhole_) return d > ortho_limit_;
    const double lhs = d * root_, rhs = factor_ * z;
    if (lhs < 0.999 * rhs) return false;  // (most pixels)
    if (lhs > 1.001 * rhs) return true;
    return d > factor_ * (z / root_);  // Camera::Footprint's own arithmetic
  }

 private:
  bool pinhole_;
  double root_;
  double factor_;
  double ortho_limit_;
};

// Robust depth noise: the median absolute second difference along rows
// (a plane's is ~0; sigma of r = z0 - 2 z1 + z2 is sqrt(6) sigma), never
// below the quantisation step's own noise, depth_scale / sqrt(12).
class NoiseEstimate {
 public:
  explicit NoiseEstimate(const PointGrid& grid)
      : camera_(grid.camera), across_jump_(grid.camera, 2 * kSlopeLimit) {
    residuals_.reserve(grid.valid.size() / 4);
  }

  // Row v of the image: depths and validity with a one-pixel frame at -1
  // and w. Only every second row is sampled.
  void AddRow(int v, const double* z, const uint8_t* ok, int w) {
    if (v % 2 != 0) return;
    for (int u = 1; u + 1 < w; ++u) {
      if (!(ok[u - 1] & ok[u] & ok[u + 1])) continue;
      const double z0 = z[u - 1], z1 = z[u], z2 = z[u + 1];
      // Skip triples across obvious jumps.
      if (across_jump_.Exceeds(std::abs(z2 - z0), z1)) continue;
      residuals_.push_back(static_cast<float>(std::abs(z0 - 2 * z1 + z2)));
    }
  }

  double Sigma() {
    const double quantisation = camera_.depth_scale / std::sqrt(12.0);
    if (residuals_.empty()) return quantisation;
    auto mid = residuals_.begin() + residuals_.size() / 2;
    std::nth_element(residuals_.begin(), mid, residuals_.end());
    const double sigma = 1.4826 * *mid / std::sqrt(6.0);
    return std::max(sigma, quantisation);
  }

 private:
  static constexpr double kSlopeLimit = 4.0;
  const Camera& camera_;
  FootprintTest across_jump_;
  std::vector<float> residuals_;
};

// magnitude[u] = float(sqrt(gu^2 + gv^2)), two at a time where SSE2 is
// there (Eigen's array sqrt is one at a time with GCC, and sqrt is slow).
void Magnitudes(const double* gu, const double* gv, int n, float* magnitude) {
  int u = 0;
#if defined(__SSE2__)
  for (; u + 2 <= n; u += 2) {
    const __m128d a = _mm_loadu_pd(gu + u), b = _mm_loadu_pd(gv + u);
    const __m128d m =
        _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(a, a), _mm_mul_pd(b, b)));
    _mm_storel_pi(reinterpret_cast<__m64*>(magnitude + u), _mm_cvtpd_ps(m));
  }
#endif
  for (; u < n; ++u) {
    magnitude[u] = static_cast<float>(std::sqrt(gu[u] * gu[u] + gv[u] * gv[u]));
  }
}

// A row's validity and depths (0 where not valid), in a loop that
// vectorises.
RANGEBREP_SIMD_CLONES void LoadRow(const Eigen::Vector3d* __restrict points,
                                   const uint8_t* __restrict valid, int n,
                                   double* __restrict z,
                                   uint8_t* __restrict ok) {
  const double* p = points[0].data();
  for (int u = 0; u < n; ++u) {
    const bool measured = valid[u] != 0;
    const double depth = p[3 * u + 2];
    ok[u] = measured;
    z[u] = measured ? depth : 0.0;
  }
}

// all[u] = ok[u] & ok[u + 1] & ok[u + 2]: whether the three pixels around
// u + 1 are valid (restrict, so it vectorises).
RANGEBREP_SIMD_CLONES void AllThree(const uint8_t* __restrict ok, int n,
                                    uint8_t* __restrict all) {
  for (int u = 0; u < n; ++u) all[u] = ok[u] & ok[u + 1] & ok[u + 2];
}

// A pixel whose gradient passes the footprint and noise floor, with its
// Sobel components (the aside test needs the direction).
struct Candidate {
  int u, v;
  double gu, gv;
};

}  // namespace

void JumpEdgeOptions::Check() const {
  if (!(footprint_factor > 0.0)) {
    throw std::invalid_argument("jump edges: footprint_factor must be > 0");
  }
  if (!(slope_ratio >= 1.0)) {
    throw std::invalid_argument("jump edges: slope_ratio must be >= 1");
  }
  if (!(noise_factor >= 0.0)) {
    throw std::invalid_argument("jump edges: noise_factor must be >= 0");
  }
  if (!(threshold_override >= 0.0) || !std::isfinite(threshold_override)) {
    throw std::invalid_argument("jump edges: threshold_override must be >= 0");
  }
}

JumpEdgeMap DetectJumpEdges(const PointGrid& grid,
                            const JumpEdgeOptions& options) {
  options.Check();
  const int w = grid.width, h = grid.height;
  JumpEdgeMap map;
  map.width = w;
  map.height = h;
  const size_t n = static_cast<size_t>(w) * h;
  map.magnitude.assign(n, 0.0f);
  map.direction.assign(n, 0.0f);
  map.is_jump.assign(n, 0);
  const bool fixed = options.threshold_override > 0.0;
  const FootprintTest above_floor(grid.camera, options.footprint_factor);
  NoiseEstimate noise(grid);
  if (n == 0) {
    map.noise_sigma = noise.Sigma();
    return map;
  }

  // The gradient everywhere (the aside test reads it). Pixels above the
  // footprint floor are kept with their Sobel components: the noise floor
  // is known only once every row is seen, and no other pixel can be a jump.
  // Where the 3x3 neighbourhood is valid Sobel is separable, a row at a
  // time in SIMD; the sums keep the direct form's order, so the values are
  // the same. Rows stream through rings (no image-sized temporaries: fresh
  // pages are dear).
  std::vector<Candidate> candidates;
  const int s = w + 2;  // framed row
  using Row = Eigen::Map<Eigen::ArrayXd>;
  using ConstRow = Eigen::Map<const Eigen::ArrayXd>;
  // Rows v - 1, v, v + 1 (ring slot (r + 3) % 3): framed depths and
  // validity, horizontal smoothing, and validity of the three pixels.
  std::vector<double> depth_rows(3 * static_cast<size_t>(s), 0.0);
  std::vector<uint8_t> ok_rows(3 * static_cast<size_t>(s), 0);
  std::vector<double> smooth_rows(3 * static_cast<size_t>(w));
  std::vector<uint8_t> ok3_rows(3 * static_cast<size_t>(w));
  std::vector<double> column_sums(s), gu_row(w), gv_row(w);
  std::vector<float> magnitude_row(w);
  auto slot = [](int r) { return static_cast<size_t>((r + 3) % 3); };
  auto load_row = [&](int r) {  // r in [-1, h]; outside the image: no data
    double* z = &depth_rows[slot(r) * s + 1];
    uint8_t* ok = &ok_rows[slot(r) * s + 1];
    if (r < 0 || r >= h) {
      std::fill(ok - 1, ok + w + 1, 0);
      std::fill(z - 1, z + w + 1, 0.0);
    } else {
      // (z where not ok is read only by fix-ups)
      LoadRow(&grid.point_cam[grid.Index(0, r)], &grid.valid[grid.Index(0, r)],
              w, z, ok);
      noise.AddRow(r, z, ok, w);
    }
    Row(&smooth_rows[slot(r) * w], w) =
        (ConstRow(z - 1, w) + 2 * ConstRow(z, w)) + ConstRow(z + 1, w);
    AllThree(ok - 1, w, &ok3_rows[slot(r) * w]);
  };
  load_row(-1);
  load_row(0);
  for (int v = 0; v < h; ++v) {
    load_row(v + 1);
    const double* z = &depth_rows[slot(v) * s + 1];
    const double* z_above = &depth_rows[slot(v - 1) * s + 1];
    const double* z_below = &depth_rows[slot(v + 1) * s + 1];
    const uint8_t* ok = &ok_rows[slot(v) * s + 1];
    Row(column_sums.data(), s) =
        (ConstRow(z_above - 1, s) + 2 * ConstRow(z - 1, s)) +
        ConstRow(z_below - 1, s);
    Row gu(gu_row.data(), w), gv(gv_row.data(), w);
    gu = (ConstRow(column_sums.data() + 2, w) -
          ConstRow(column_sums.data(), w)) /
         8;
    gv = (ConstRow(&smooth_rows[slot(v + 1) * w], w) -
          ConstRow(&smooth_rows[slot(v - 1) * w], w)) /
         8;
    Magnitudes(gu_row.data(), gv_row.data(), w, magnitude_row.data());
    const uint8_t* ok3_above = &ok3_rows[slot(v - 1) * w];
    const uint8_t* ok3_mid = &ok3_rows[slot(v) * w];
    const uint8_t* ok3_below = &ok3_rows[slot(v + 1) * w];
    float* magnitude = &map.magnitude[grid.Index(0, v)];
    for (int u = 0; u < w; ++u) {
      if (!ok[u]) continue;
      double g_u = gu_row[u], g_v = gv_row[u];
      float m = magnitude_row[u];
      if (!(ok3_above[u] & ok3_mid[u] & ok3_below[u])) {
        // Missing neighbours (border, no data) take the centre's depth, so
        // the end of the data is not a jump.
        const double zc = z[u];
        auto at = [&](const double* row, const uint8_t* row_ok, int j) {
          return row_ok[j] ? row[j] : zc;
        };
        const uint8_t* ok_above = &ok_rows[slot(v - 1) * s + 1];
        const uint8_t* ok_below = &ok_rows[slot(v + 1) * s + 1];
        const double z_ul = at(z_above, ok_above, u - 1),
                     z_u = at(z_above, ok_above, u),
                     z_ur = at(z_above, ok_above, u + 1);
        const double z_l = at(z, ok, u - 1), z_r = at(z, ok, u + 1);
        const double z_dl = at(z_below, ok_below, u - 1),
                     z_d = at(z_below, ok_below, u),
                     z_dr = at(z_below, ok_below, u + 1);
        // Sobel / 8: the depth change per pixel.
        g_u = ((z_ur + 2 * z_r + z_dr) - (z_ul + 2 * z_l + z_dl)) / 8;
        g_v = ((z_dl + 2 * z_d + z_dr) - (z_ul + 2 * z_u + z_ur)) / 8;
        m = static_cast<float>(std::sqrt(g_u * g_u + g_v * g_v));
      }
      magnitude[u] = m;
      const double md = m;
      if (fixed ? md > options.threshold_override
                : above_floor.Exceeds(md, z[u])) {
        candidates.push_back({u, v, g_u, g_v});
      }
    }
  }
  map.noise_sigma = noise.Sigma();
  const double noise_threshold = options.noise_factor * map.noise_sigma;

  // A jump is a gradient much larger than the pixel footprint and the noise,
  // and also much larger than the surface's gradient a few pixels away on
  // either side across it: a steep surface has a large gradient everywhere,
  // a discontinuity only along a line.
  constexpr double kAside = 3.0;  // pixels, beyond the 3x3 operator's reach
  for (const Candidate& c : candidates) {
    const int i = grid.Index(c.u, c.v);
    const double magnitude = map.magnitude[i];
    // The larger floor (max(footprint, noise) in the thesis's form).
    if (!fixed && !(magnitude > noise_threshold)) continue;
    const float direction = static_cast<float>(std::atan2(c.gv, c.gu));
    map.direction[i] = direction;
    if (fixed) {
      map.is_jump[i] = 1;
      continue;
    }
    const double du = kAside * std::cos(direction);
    const double dv = kAside * std::sin(direction);
    auto aside = [&](double sign) {
      const int uu = static_cast<int>(std::lround(c.u + sign * du));
      const int vv = static_cast<int>(std::lround(c.v + sign * dv));
      if (uu < 0 || vv < 0 || uu >= w || vv >= h) return -1.0;
      const int j = grid.Index(uu, vv);
      return grid.valid[j] ? static_cast<double>(map.magnitude[j]) : -1.0;
    };
    // Where one side is missing (image border, no data) the other tells.
    const double ahead = aside(1.0), behind = aside(-1.0);
    const double beside = ahead < 0.0    ? std::max(behind, 0.0)
                          : behind < 0.0 ? ahead
                                         : std::min(ahead, behind);
    map.is_jump[i] = magnitude > noise_threshold + options.slope_ratio * beside;
  }
  return map;
}

}  // namespace rangebrep
