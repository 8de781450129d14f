// Jump edge map (thesis 3.2.1): Sobel on depth, with a threshold derived
// from the image's own noise and the camera instead of a hand-set one.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "edges/fast_math.h"
#include "edges/simd_clones.h"
#include "rangebrep/edges.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if RANGEBREP_HAVE_AVX2_TARGET
#include <immintrin.h>
#endif

namespace rangebrep {
namespace {

using edges_internal::NextSet;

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

  // The parameters of Exceeds for ExceedsFlat, which row loops call with
  // them in locals.
  bool pinhole() const { return pinhole_; }
  double root() const { return root_; }
  double factor() const { return factor_; }
  double ortho_limit() const { return ortho_limit_; }

 private:
  bool pinhole_;
  double root_;
  double factor_;
  double ortho_limit_;
};

// FootprintTest::Exceeds without branches, the same function of d and z
// (every comparison evaluated, the same selected), so that rows of it
// vectorise.
inline bool ExceedsFlat(double d, double z, bool pinhole, double root,
                        double factor, double ortho_limit) {
  const double lhs = d * root, rhs = factor * z;
  const double exact_rhs = factor * (z / root);
  const bool below = lhs<0.999 * rhs, above = lhs> 1.001 * rhs;
  const bool exact = d > exact_rhs;
  const bool pin = (!below) & (above | exact);
  return pinhole ? pin : d > ortho_limit;
}

// keep[u] = whether the triple around u in [1, w - 1) is sampled (all
// three valid, not across an obvious jump), residual[u] its second
// difference: NoiseEstimate::AddRow's tests in a loop that vectorises.
RANGEBREP_SIMD_CLONES void NoiseRow(const double* __restrict z,
                                    const uint8_t* __restrict ok3, int w,
                                    bool pinhole, double root, double factor,
                                    double ortho_limit,
                                    uint8_t* __restrict keep,
                                    float* __restrict residual) {
  for (int u = 1; u + 1 < w; ++u) {
    const double z0 = z[u - 1], z1 = z[u], z2 = z[u + 1];
    const bool jump =
        ExceedsFlat(std::abs(z2 - z0), z1, pinhole, root, factor, ortho_limit);
    keep[u] = ok3[u] & !jump;
    residual[u] = static_cast<float>(std::abs(z0 - 2 * z1 + z2));
  }
}

// Compact may write this many floats past the ones it keeps.
constexpr size_t kCompactSlack = 8;

// out[0..k) = the value[u] with keep[u] (0 or 1) set, in order; returns k.
inline size_t CompactScalar(const float* value, const uint8_t* keep, int n,
                            float* out) {
  size_t k = 0;
  for (int u = 0; u < n; ++u) {
    out[k] = value[u];
    k += keep[u];
  }
  return k;
}

#if RANGEBREP_HAVE_AVX2_TARGET
// For each 8-bit mask the positions of its set bits, one a byte, in order.
struct CompactTable {
  uint64_t index[256];
  CompactTable() {
    for (int m = 0; m < 256; ++m) {
      uint64_t packed = 0;
      int k = 0;
      for (int b = 0; b < 8; ++b) {
        if (m & (1 << b)) packed |= static_cast<uint64_t>(b) << (8 * k++);
      }
      index[m] = packed;
    }
  }
};

// The same eight at a time (a permutation per eight), writing up to
// kCompactSlack floats past the last kept one.
__attribute__((target("avx2"))) size_t CompactAvx2(const float* value,
                                                   const uint8_t* keep, int n,
                                                   float* out) {
  static const CompactTable table;
  size_t k = 0;
  int u = 0;
  for (; u + 8 <= n; u += 8) {
    const __m128i bytes =
        _mm_loadl_epi64(reinterpret_cast<const __m128i*>(keep + u));
    const int mask =
        _mm_movemask_epi8(_mm_cmpgt_epi8(bytes, _mm_setzero_si128())) & 0xff;
    const __m256i index = _mm256_cvtepu8_epi32(
        _mm_cvtsi64_si128(static_cast<long long>(table.index[mask])));
    _mm256_storeu_ps(
        out + k, _mm256_permutevar8x32_ps(_mm256_loadu_ps(value + u), index));
    k += static_cast<size_t>(__builtin_popcount(mask));
  }
  return k + CompactScalar(value + u, keep + u, n - u, out + k);
}
#endif

inline size_t Compact(const float* value, const uint8_t* keep, int n,
                      float* out) {
#if RANGEBREP_HAVE_AVX2_TARGET
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return CompactAvx2(value, keep, n, out);
#endif
  return CompactScalar(value, keep, n, out);
}

// Robust depth noise: the median absolute second difference along rows
// (a plane's is ~0; sigma of r = z0 - 2 z1 + z2 is sqrt(6) sigma), never
// below the quantisation step's own noise, depth_step / sqrt(12).
class NoiseEstimate {
 public:
  explicit NoiseEstimate(const PointGrid& grid)
      : depth_step_(grid.depth_step),
        across_jump_(grid.camera, 2 * kSlopeLimit) {
    residuals_.reserve(grid.valid.size() / 4);
  }

  // Row v of the image: depths with a one-pixel frame at -1 and w, and
  // ok3[u] = whether u - 1, u, u + 1 are valid. Only every second row is
  // sampled.
  void AddRow(int v, const double* z, const uint8_t* ok3, int w) {
    if (v % 2 != 0 || w < 3) return;
    keep_.resize(w);
    row_.resize(w);
    NoiseRow(z, ok3, w, across_jump_.pinhole(), across_jump_.root(),
             across_jump_.factor(), across_jump_.ortho_limit(), keep_.data(),
             row_.data());
    // Appended in order without branches.
    const size_t old = residuals_.size();
    residuals_.resize(old + w + kCompactSlack);
    const size_t k = Compact(row_.data() + 1, keep_.data() + 1, w - 2,
                             residuals_.data() + old);
    residuals_.resize(old + k);
  }

  double Sigma() {
    const double quantisation = depth_step_ / std::sqrt(12.0);
    if (residuals_.empty()) return quantisation;
    auto mid = residuals_.begin() + residuals_.size() / 2;
    std::nth_element(residuals_.begin(), mid, residuals_.end());
    const double sigma = 1.4826 * *mid / std::sqrt(6.0);
    return std::max(sigma, quantisation);
  }

 private:
  static constexpr double kSlopeLimit = 4.0;
  const double depth_step_;
  FootprintTest across_jump_;
  std::vector<float> residuals_;
  std::vector<uint8_t> keep_;  // a row's NoiseRow
  std::vector<float> row_;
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

// smooth[u] = (z[u - 1] + 2 z[u]) + z[u + 1], z framed.
RANGEBREP_SIMD_CLONES void SmoothRow(const double* __restrict z, int n,
                                     double* __restrict smooth) {
  for (int u = 0; u < n; ++u) smooth[u] = (z[u - 1] + 2 * z[u]) + z[u + 1];
}

// The separable Sobel / 8 of a row (depth rows above, at and below, framed;
// smoothed rows above and below) and float(|gradient|), the sums in the
// direct form's order. x / 8 and x * 0.125 round the same real number.
inline void GradientRowScalar(const double* za, const double* z,
                              const double* zb, const double* sa,
                              const double* sb, int from, int n, double* gu,
                              double* gv, float* magnitude) {
  for (int u = from; u < n; ++u) {
    const double left = (za[u - 1] + 2 * z[u - 1]) + zb[u - 1];
    const double right = (za[u + 1] + 2 * z[u + 1]) + zb[u + 1];
    gu[u] = (right - left) / 8;
    gv[u] = (sb[u] - sa[u]) / 8;
  }
  Magnitudes(gu + from, gv + from, n - from, magnitude + from);
}

#if RANGEBREP_HAVE_AVX2_TARGET
// The same four at a time (sqrt does not auto-vectorise with errno).
__attribute__((target("avx2"))) void GradientRowAvx2(
    const double* za, const double* z, const double* zb, const double* sa,
    const double* sb, int n, double* gu, double* gv, float* magnitude) {
  const __m256d two = _mm256_set1_pd(2.0), eighth = _mm256_set1_pd(0.125);
  int u = 0;
  for (; u + 4 <= n; u += 4) {
    // The columns' sums at u - 1 and u + 1 (a lambda would not be AVX2).
    const __m256d left = _mm256_add_pd(
        _mm256_add_pd(_mm256_loadu_pd(za + u - 1),
                      _mm256_mul_pd(two, _mm256_loadu_pd(z + u - 1))),
        _mm256_loadu_pd(zb + u - 1));
    const __m256d right = _mm256_add_pd(
        _mm256_add_pd(_mm256_loadu_pd(za + u + 1),
                      _mm256_mul_pd(two, _mm256_loadu_pd(z + u + 1))),
        _mm256_loadu_pd(zb + u + 1));
    const __m256d g_u = _mm256_mul_pd(_mm256_sub_pd(right, left), eighth);
    const __m256d g_v = _mm256_mul_pd(
        _mm256_sub_pd(_mm256_loadu_pd(sb + u), _mm256_loadu_pd(sa + u)),
        eighth);
    _mm256_storeu_pd(gu + u, g_u);
    _mm256_storeu_pd(gv + u, g_v);
    const __m256d m = _mm256_sqrt_pd(
        _mm256_add_pd(_mm256_mul_pd(g_u, g_u), _mm256_mul_pd(g_v, g_v)));
    _mm_storeu_ps(magnitude + u, _mm256_cvtpd_ps(m));
  }
  GradientRowScalar(za, z, zb, sa, sb, u, n, gu, gv, magnitude);
}
#endif

void GradientRow(const double* za, const double* z, const double* zb,
                 const double* sa, const double* sb, int n, double* gu,
                 double* gv, float* magnitude) {
#if RANGEBREP_HAVE_AVX2_TARGET
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return GradientRowAvx2(za, z, zb, sa, sb, n, gu, gv, magnitude);
#endif
  GradientRowScalar(za, z, zb, sa, sb, 0, n, gu, gv, magnitude);
}

// A row's magnitudes into the map (0 where not valid) and what is left to
// do one by one: flag[u] = 1 where the pixel is valid but a neighbour is
// not (the gradient is fixed up), 2 where the 3x3 is valid and the
// gradient passes the footprint floor (a candidate). Selects, so it
// vectorises.
RANGEBREP_SIMD_CLONES void ScreenRow(
    const float* __restrict m, const double* __restrict z,
    const uint8_t* __restrict ok, const uint8_t* __restrict ok3_above,
    const uint8_t* __restrict ok3_mid, const uint8_t* __restrict ok3_below,
    int n, bool pinhole, double root, double factor, double limit,
    float* __restrict magnitude, uint8_t* __restrict flag) {
  for (int u = 0; u < n; ++u) {
    const bool valid = ok[u] != 0;
    const bool all = (ok3_above[u] & ok3_mid[u] & ok3_below[u]) != 0;
    const double md = m[u];
    const bool pass = ExceedsFlat(md, z[u], pinhole, root, factor, limit);
    magnitude[u] = valid ? m[u] : 0.0f;
    flag[u] = (valid & !all) | ((valid & all & pass) << 1);
  }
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
  // Rows v - 1, v, v + 1 (ring slot (r + 3) % 3): framed depths and
  // validity, horizontal smoothing, and validity of the three pixels.
  std::vector<double> depth_rows(3 * static_cast<size_t>(s), 0.0);
  std::vector<uint8_t> ok_rows(3 * static_cast<size_t>(s), 0);
  std::vector<double> smooth_rows(3 * static_cast<size_t>(w));
  std::vector<uint8_t> ok3_rows(3 * static_cast<size_t>(w));
  std::vector<double> gu_row(w), gv_row(w);
  std::vector<float> magnitude_row(w);
  std::vector<uint8_t> flag_row(w);
  // ScreenRow's floor: the footprint test, or a fixed threshold as an
  // orthographic one.
  const bool screen_pinhole = !fixed && above_floor.pinhole();
  const double screen_limit =
      fixed ? options.threshold_override : above_floor.ortho_limit();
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
    }
    SmoothRow(z, w, &smooth_rows[slot(r) * w]);
    AllThree(ok - 1, w, &ok3_rows[slot(r) * w]);
    if (r >= 0 && r < h) noise.AddRow(r, z, &ok3_rows[slot(r) * w], w);
  };
  load_row(-1);
  load_row(0);
  for (int v = 0; v < h; ++v) {
    load_row(v + 1);
    const double* z = &depth_rows[slot(v) * s + 1];
    const double* z_above = &depth_rows[slot(v - 1) * s + 1];
    const double* z_below = &depth_rows[slot(v + 1) * s + 1];
    const uint8_t* ok = &ok_rows[slot(v) * s + 1];
    GradientRow(z_above, z, z_below, &smooth_rows[slot(v - 1) * w],
                &smooth_rows[slot(v + 1) * w], w, gu_row.data(), gv_row.data(),
                magnitude_row.data());
    const uint8_t* ok3_above = &ok3_rows[slot(v - 1) * w];
    const uint8_t* ok3_mid = &ok3_rows[slot(v) * w];
    const uint8_t* ok3_below = &ok3_rows[slot(v + 1) * w];
    float* magnitude = &map.magnitude[grid.Index(0, v)];
    uint8_t* flag = flag_row.data();
    ScreenRow(magnitude_row.data(), z, ok, ok3_above, ok3_mid, ok3_below, w,
              screen_pinhole, above_floor.root(), above_floor.factor(),
              screen_limit, magnitude, flag);
    for (int u = NextSet(flag, 0, w); u < w; u = NextSet(flag, u + 1, w)) {
      if (flag[u] == 2) {  // passes the floor, as ScreenRow found
        candidates.push_back({u, v, gu_row[u], gv_row[u]});
        continue;
      }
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
      const double g_u =
          ((z_ur + 2 * z_r + z_dr) - (z_ul + 2 * z_l + z_dl)) / 8;
      const double g_v =
          ((z_dl + 2 * z_d + z_dr) - (z_ul + 2 * z_u + z_ur)) / 8;
      const float m = static_cast<float>(std::sqrt(g_u * g_u + g_v * g_v));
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
