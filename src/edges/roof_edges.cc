// Roof edge map (thesis 3.2.4): the largest angle between surface normals
// across a pixel, and roof pixels next to jumps removed (figure 3.7).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "edges/fast_math.h"
#include "edges/simd_clones.h"
#include "rangebrep/edges.h"

namespace rangebrep {
namespace {

// acos(x) in degrees for x in [-1, 1], within 1.2e-6 degrees before the
// rounding to float (Abramowitz & Stegun 4.4.46: acos |x| =
// sqrt(1 - |x|) P(|x|) + e, |e| <= 2e-8 rad; libm's acosf in float is within
// 1.8e-5 degrees). Plain arithmetic, so a row of it vectorises: acosf per
// pixel was a third of the stage.
inline float AcosDegrees(float x) {
  const double t = std::abs(static_cast<double>(x));
  double p = -0.0012624911;
  p = p * t + 0.0066700901;
  p = p * t - 0.0170881256;
  p = p * t + 0.0308918810;
  p = p * t - 0.0501743046;
  p = p * t + 0.0889789874;
  p = p * t - 0.2145988016;
  p = p * t + 1.5707963050;
  const double y = 1.0 - t;
  // sqrt(y) = y / sqrt(y) (0 for y = 0).
  const double r = edges_internal::InverseSqrt(y);
  // acos x = pi - acos |x| for x < 0 (selects of constants vectorise).
  const bool negative = x < 0.0f;
  const double base = negative ? M_PI : 0.0, sign = negative ? -1.0 : 1.0;
  return static_cast<float>((base + sign * (y * r * p)) * (180.0 / M_PI));
}

RANGEBREP_SIMD_CLONES void AcosDegreesRow(const float* __restrict x, int n,
                                          float* __restrict degrees) {
  for (int u = 0; u < n; ++u) degrees[u] = AcosDegrees(x[u]);
}

// Eigen's Vector3f dot, in its order: x0 y0 + (x1 y1 + x2 y2).
inline float Dot(const float* a, const float* b) {
  return a[0] * b[0] + (a[1] * b[1] + a[2] * b[2]);
}

// min_dot[u] = min(min_dot[u], d) (std::min's order; First: min_dot
// starts at 1) for rows of normal components x, y, z stride apart: d = a[u]
// . b[u] where both sides have a normal (present_a, present_b: 1 or 0),
// else the one that has against the centre c[u], and no d where neither
// has. The scalar per-pixel rule in selects, so it vectorises for every
// pixel, those whose neighbours all have normals (d = a . b) and the rest.
template <bool First>
RANGEBREP_SIMD_CLONES void MinDotAcross(const float* __restrict a,
                                        const float* __restrict b,
                                        const float* __restrict c,
                                        const float* __restrict present_a,
                                        const float* __restrict present_b,
                                        int stride, int n,
                                        float* __restrict min_dot) {
  const float *ax = a, *ay = a + stride, *az = a + 2 * stride;
  const float *bx = b, *by = b + stride, *bz = b + 2 * stride;
  const float *cx = c, *cy = c + stride, *cz = c + 2 * stride;
  for (int u = 0; u < n; ++u) {
    const bool has_a = present_a[u] != 0.0f, has_b = present_b[u] != 0.0f;
    const bool both = has_a & has_b, either = has_a | has_b;
    // (a, b), (a, c) or (b, c), in Dot's order. Every load unconditional,
    // so the selects need no masked loads.
    const float a0 = ax[u], a1 = ay[u], a2 = az[u];
    const float b0 = bx[u], b1 = by[u], b2 = bz[u];
    const float c0 = cx[u], c1 = cy[u], c2 = cz[u];
    const float fx = has_a ? a0 : b0, fy = has_a ? a1 : b1,
                fz = has_a ? a2 : b2;
    const float sx = both ? b0 : c0, sy = both ? b1 : c1, sz = both ? b2 : c2;
    const float d = fx * sx + (fy * sy + fz * sz);
    const float current = First ? 1.0f : min_dot[u];
    min_dot[u] = (either & (d < current)) ? d : current;
  }
}

// Row vv of normals (x, y, z, stride apart, 0 where there is none) and of
// has_normal (1 or 0) into the padded ring rows at x and present: r empty
// columns either side. Selects rather than branches, so it vectorises.
RANGEBREP_SIMD_CLONES void SplitRow(const float* __restrict normal,
                                    const uint8_t* __restrict has, int w, int r,
                                    int stride, float* __restrict x,
                                    float* __restrict present) {
  float* y = x + stride;
  float* z = y + stride;
  for (int k = 0; k < r; ++k) {
    x[k] = y[k] = z[k] = 0.0f;
    x[r + w + k] = y[r + w + k] = z[r + w + k] = 0.0f;
    present[k] = present[r + w + k] = 0.0f;
  }
  x += r, y += r, z += r, present += r;
  // Two loops: GCC vectorises each, not the two in one.
  for (int u = 0; u < w; ++u) {
    x[u] = normal[3 * u];
    y[u] = normal[3 * u + 1];
    z[u] = normal[3 * u + 2];
  }
  for (int u = 0; u < w; ++u) {
    const bool h = has[u] != 0;
    x[u] = h ? x[u] : 0.0f;
    y[u] = h ? y[u] : 0.0f;
    z[u] = h ? z[u] : 0.0f;
    present[u] = h ? 1.0f : 0.0f;
  }
}

// A row's clamped smallest dot product across (1 where there is no normal,
// so acos gives 0) and raw roof flags.
RANGEBREP_SIMD_CLONES void DecideRow(const float* __restrict across,
                                     const uint8_t* __restrict has,
                                     float cos_threshold, int n,
                                     float* __restrict dot_row,
                                     uint8_t* __restrict raw) {
  for (int u = 0; u < n; ++u) {
    const bool h = has[u] != 0;
    const float d = across[u];
    const float clamped = d < -1.0f ? -1.0f : (d > 1.0f ? 1.0f : d);
    dot_row[u] = h ? clamped : 1.0f;
    raw[u] = h & (d < cos_threshold);
  }
}

// Zero where where is 0 (where, raw: 0 or 1), in a loop that vectorises.
RANGEBREP_SIMD_CLONES void KeepWhere(const uint8_t* __restrict where, int n,
                                     uint8_t* __restrict raw,
                                     float* __restrict magnitude) {
  for (int u = 0; u < n; ++u) {
    raw[u] &= where[u];
    magnitude[u] = where[u] ? magnitude[u] : 0.0f;
  }
}

}  // namespace

void RoofEdgeOptions::Check() const {
  if (radius < 0 || radius > 50) {
    throw std::invalid_argument("roof edges: radius must be 0 to 50");
  }
  if (!(angle_deg > 0.0 && angle_deg < 90.0)) {
    throw std::invalid_argument("roof edges: angle_deg must be in (0, 90)");
  }
  if (jump_clearance < 0 || jump_clearance > 20) {
    throw std::invalid_argument("roof edges: jump_clearance must be 0 to 20");
  }
}

namespace {

// Columns [lo, hi) of a row holding every pixel of where in it: gaps of
// fewer than kGap columns are taken along, each piece is fed to visit.
template <typename Visit>
void ForPieces(const uint8_t* where, int w, Visit&& visit) {
  constexpr int kGap = 32;
  for (int lo = edges_internal::NextSet(where, 0, w); lo < w;) {
    int hi = lo + 1;
    for (;;) {
      const int limit = std::min(w, hi + kGap);
      const int next = edges_internal::NextSet(where, hi, limit);
      if (next >= limit) break;
      hi = next + 1;
    }
    visit(lo, hi);
    lo = edges_internal::NextSet(where, hi, w);
  }
}

// DetectRoofEdges, everywhere (where == nullptr) or only where where is 1.
RoofEdgeMap RoofEdges(const NormalMap& normals, const JumpEdgeMap& jumps,
                      int normal_window, const RoofEdgeOptions& options,
                      const uint8_t* where) {
  options.Check();
  const int w = normals.width, h = normals.height;
  // The windows of normals r apart on either side do not overlap, so at the
  // crest they see the two faces whole.
  const int r = options.Reach(normal_window);
  const int rd = std::max(1, static_cast<int>(std::lround(r / std::sqrt(2.0))));
  const int offsets[4][2] = {{r, 0}, {0, r}, {rd, rd}, {rd, -rd}};
  RoofEdgeMap map;
  map.width = w;
  map.height = h;
  const size_t n = static_cast<size_t>(w) * h;
  map.magnitude_deg.assign(n, 0.0f);
  map.is_roof_raw.assign(n, 0);
  map.is_roof.assign(n, 0);
  if (n == 0) return map;
  const float cos_threshold =
      static_cast<float>(std::cos(options.angle_deg * M_PI / 180.0));
  const uint8_t* has = normals.has_normal.data();
  // Eigen::Vector3f is three packed floats.
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "packed");
  const float* normal = normals.normal_cam.data()->data();
  // Rows of normal components (0 where there is none) with r empty columns
  // either side, and the same for has_normal, for a ring of the 2 r + 1 rows a
  // row's comparisons reach (empty beyond the image). For pixels whose eight
  // neighbours all have normals (most) the comparisons are then a row at a time
  // in loops that vectorise.
  const int padded = w + 2 * r, ring_rows = 2 * r + 1;
  std::vector<float> components(static_cast<size_t>(ring_rows) * 3 * padded);
  std::vector<float> presence(static_cast<size_t>(ring_rows) * padded);
  auto slot = [&](int vv) {
    return static_cast<size_t>((vv + ring_rows) % ring_rows);
  };
  auto load_row = [&](int vv) {
    float* x = &components[slot(vv) * 3 * padded];
    float* present = &presence[slot(vv) * padded];
    if (vv < 0 || vv >= h) {
      std::fill(x, x + 3 * padded, 0.0f);
      std::fill(present, present + padded, 0.0f);
      return;
    }
    const size_t first = static_cast<size_t>(vv) * w;
    SplitRow(normal + 3 * first, has + first, w, r, padded, x, present);
  };
  // With where, only the rows within r of a row that has a pixel of it are
  // loaded, and only those rows compared.
  std::vector<uint8_t> asked(h, 1), in_reach(h, 1);
  if (where != nullptr) {
    for (int v = 0; v < h; ++v) {
      asked[v] =
          edges_internal::NextSet(where + static_cast<size_t>(v) * w, 0, w) < w;
    }
    for (int v = 0; v < h; ++v) {
      in_reach[v] = 0;
      for (int k = std::max(0, v - r); k <= std::min(h - 1, v + r); ++k) {
        in_reach[v] |= asked[k];
      }
    }
  }
  auto load = [&](int vv) {
    if (vv < 0 || vv >= h || in_reach[vv]) load_row(vv);
  };
  for (int vv = -r; vv < r; ++vv) load(vv);
  std::vector<float> row_dot(w), across(w);
  for (int v = 0; v < h; ++v) {
    load(v + r);
    if (!asked[v]) continue;
    // Across the pixel when both sides have normals, else against it (the
    // ring's empty rows and columns have none).
    const size_t first = static_cast<size_t>(v) * w;
    // Columns [lo, hi) of the row (each pixel on its own).
    auto compare = [&](int lo, int hi) {
      const float* centre = &components[slot(v) * 3 * padded + r + lo];
      for (int k = 0; k < 4; ++k) {
        const int du = offsets[k][0], dv = offsets[k][1];
        const size_t a = slot(v - dv) * 3 * padded + r - du + lo;
        const size_t b = slot(v + dv) * 3 * padded + r + du + lo;
        const float* pa = &presence[slot(v - dv) * padded + r - du + lo];
        const float* pb = &presence[slot(v + dv) * padded + r + du + lo];
        (k == 0 ? MinDotAcross<true>
                : MinDotAcross<false>)(&components[a], &components[b], centre,
                                       pa, pb, padded, hi - lo,
                                       across.data() + lo);
      }
      float* dot_row = row_dot.data() + lo;
      uint8_t* raw = &map.is_roof_raw[first + lo];
      DecideRow(across.data() + lo, has + first + lo, cos_threshold, hi - lo,
                dot_row, raw);
      float* magnitude = &map.magnitude_deg[first + lo];
      AcosDegreesRow(dot_row, hi - lo, magnitude);
      if (where != nullptr) {
        KeepWhere(where + first + lo, hi - lo, raw, magnitude);
      }
    };
    if (where == nullptr) {
      compare(0, w);
    } else {
      ForPieces(where + first, w, compare);
    }
  }

  // A jump pixel within the clearance means the normal discontinuity is the
  // jump's own (background behind an object), not a roof. The jump map dilated
  // by the clearance, a row at a time: rows, then columns.
  const int c = options.jump_clearance;
  std::vector<uint8_t> column_any(w + 2 * c, 0);  // c zeros either side
  std::vector<uint8_t> near(w);
  for (int v = 0; v < h; ++v) {
    const uint8_t* raw = &map.is_roof_raw[static_cast<size_t>(v) * w];
    uint8_t* roof = &map.is_roof[static_cast<size_t>(v) * w];
    if (std::find(raw, raw + w, 1) == raw + w) continue;
    uint8_t* any = column_any.data() + c;
    std::fill(any, any + w, 0);
    for (int vv = std::max(0, v - c); vv <= std::min(h - 1, v + c); ++vv) {
      const uint8_t* jump = &jumps.is_jump[static_cast<size_t>(vv) * w];
      for (int u = 0; u < w; ++u) any[u] |= jump[u];
    }
    std::fill(near.begin(), near.end(), 0);
    for (int du = -c; du <= c; ++du) {
      for (int u = 0; u < w; ++u) near[u] |= any[u + du];
    }
    for (int u = 0; u < w; ++u) roof[u] = raw[u] & !near[u];
  }
  return map;
}

}  // namespace

RoofEdgeMap DetectRoofEdges(const NormalMap& normals, const JumpEdgeMap& jumps,
                            int normal_window, const RoofEdgeOptions& options) {
  return RoofEdges(normals, jumps, normal_window, options, nullptr);
}

RoofEdgeMap DetectRoofEdges(const NormalMap& normals, const JumpEdgeMap& jumps,
                            int normal_window, const RoofEdgeOptions& options,
                            const std::vector<uint8_t>& where) {
  if (where.size() != normals.has_normal.size()) {
    throw std::invalid_argument(
        "roof edges: the mask must be of the normal map's size");
  }
  return RoofEdges(normals, jumps, normal_window, options, where.data());
}

}  // namespace rangebrep
