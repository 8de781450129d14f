// Surface normals per pixel (thesis 3.2.3), both of the thesis's methods.
//
// The least-squares method runs as one sweep down the image for all the
// windows at once. The summed-area table of the fit's moments is kept only
// for the rows the largest window reaches (a ring, cache resident, instead
// of ~19 MB), built in the same order as a whole table so the sums are the
// same. Windows whose pixels are all usable (most) are fitted a row at a
// time in loops the compiler vectorises, from known geometric moments; the
// others (near jumps, holes and the border) one by one.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "edges/fast_math.h"
#include "edges/simd_clones.h"
#include "rangebrep/edges.h"

namespace rangebrep {
namespace {

using edges_internal::InverseSqrt;
using edges_internal::NextSet;

// Turns n to face the sensor from point_cam.
Eigen::Vector3d TowardsSensor(const Eigen::Vector3d& n,
                              const Eigen::Vector3d& point_cam,
                              const Camera& camera) {
  const double facing = camera.IsPinhole() ? -n.dot(point_cam) : -n.z();
  return facing < 0.0 ? -n : n;
}

// Whether InverseSqrt may be used for a squared length (else the length
// is zero, not finite or extreme).
inline bool Normalisable(double length2) {
  return (length2 > 1e-290) & (length2 < 1e290);
}

// w[u] of the fit from the row's depths: Z, or 1 / Z for a pinhole camera
// (see MomentRing::Build). Where the pixel is not usable w[u] is anything
// (inf for a depth of 0): Build never reads it. No selects, so the loop
// vectorises to a few instructions.
RANGEBREP_SIMD_CLONES void FitValues(const double* __restrict depth, int n,
                                     bool pinhole, double scale,
                                     double* __restrict w) {
  if (pinhole) {
    for (int u = 0; u < n; ++u) w[u] = (1.0 / depth[u]) * scale;
  } else {
    for (int u = 0; u < n; ++u) w[u] = depth[u] * scale;
  }
}

// The usable pixels of a row (measured, not a jump edge).
RANGEBREP_SIMD_CLONES void UsableRow(const uint8_t* __restrict valid,
                                     const uint8_t* __restrict jump, int n,
                                     uint8_t* __restrict usable) {
  for (int u = 0; u < n; ++u) usable[u] = (valid[u] != 0) & (jump[u] == 0);
}

// A row of points as x, y and z rows, n apart.
RANGEBREP_SIMD_CLONES void SplitPoints(const Eigen::Vector3d* __restrict points,
                                       int n, double* __restrict xyz) {
  const double* p = points[0].data();
  for (int u = 0; u < n; ++u) {
    xyz[u] = p[3 * u];
    xyz[n + u] = p[3 * u + 1];
    xyz[2 * n + u] = p[3 * u + 2];
  }
}

// v = y n, uv = y u, vv = y^2 n: the row's running sums of y, x y and y^2
// from those of 1 and x.
RANGEBREP_SIMD_CLONES void ScaleRows(const double* __restrict n,
                                     const double* __restrict u, int count,
                                     double y, double* __restrict v,
                                     double* __restrict uv,
                                     double* __restrict vv) {
  const double yy = y * y;
  for (int k = 0; k < count; ++k) {
    v[k] = y * n[k];
    uv[k] = y * u[k];
    vv[k] = yy * n[k];
  }
}

// sum[k] = above[k] + sum[k], as a whole table adds a row's running sums to
// the row above.
RANGEBREP_SIMD_CLONES void AddRow(const double* __restrict above, int n,
                                  double* __restrict sum) {
  for (int k = 0; k < n; ++k) sum[k] = above[k] + sum[k];
}

// The summed-area table of the nine moments of the least-squares fit of
// w = a u + b v + c over the usable pixels (measured, not jump edges), for a
// ring of 2 reach + 2 table rows; channel by channel, so a row of windows
// reads contiguous sums.
class MomentRing {
 public:
  enum Channel { kN, kU, kV, kUU, kUV, kVV, kW, kUW, kVW, kChannels };

  MomentRing(const PointGrid& grid, int reach, double w_scale)
      : grid_(grid),
        w_scale_(w_scale),
        row_size_(grid.width + 1),
        rows_(2 * reach + 2),
        sums_(static_cast<size_t>(rows_) * kChannels * row_size_, 0.0),
        w_(grid.width) {}

  // Adds table row t (the sums over image rows < t), from image row t - 1
  // (its usable pixels and depths) and table row t - 1; rows before
  // t - 2 reach - 1 are overwritten.
  void Build(int t, const uint8_t* usable, const double* depth) {
    const int width = grid_.width;
    const int v = t - 1;
    // A plane is linear in the image in Z (orthographic) or 1/Z (pinhole:
    // n.X + d = 0 with X = Z ((u - cx) / fx, ...) ).
    FitValues(depth, width, grid_.camera.IsPinhole(), w_scale_, w_.data());
    double* out[kChannels];
    const double* above[kChannels];
    for (int c = 0; c < kChannels; ++c) {
      out[c] = Channel(t, c);
      above[c] = Channel(t - 1, c);
    }
    // The row's running sums over its usable pixels, then the row above
    // added to them, as a whole table does. The sums of y, x y and y^2 are
    // y, y and y^2 times those of 1 and x (exact: all are multiples of
    // 1/4, far below 2^53), a row at a time after the running sums.
    const double u0 = 0.5 * width, y = v - 0.5 * grid_.height;
    double n = 0, su = 0, suu = 0, sw = 0, suw = 0, svw = 0;
    for (int c = 0; c < kChannels; ++c) out[c][0] = 0.0;
    for (int u = 0; u < width; ++u) {
      const double x = u - u0, w = w_[u];
      if (usable[u]) {
        n += 1;
        su += x;
        suu += x * x;
        sw += w;
        suw += x * w;
        svw += y * w;
      }
      out[kN][u + 1] = n;
      out[kU][u + 1] = su;
      out[kUU][u + 1] = suu;
      out[kW][u + 1] = sw;
      out[kUW][u + 1] = suw;
      out[kVW][u + 1] = svw;
    }
    ScaleRows(out[kN] + 1, out[kU] + 1, width, y, out[kV] + 1, out[kUV] + 1,
              out[kVV] + 1);
    // The channels of a table row are contiguous (entry 0 of each is 0).
    AddRow(above[0], kChannels * row_size_, out[0]);
  }

  // Table row t, channel c: entry u is the sum over columns < u. Channel
  // c + 1 follows channel_stride() entries on.
  int channel_stride() const { return row_size_; }
  const double* Channel(int t, int c) const {
    return &sums_[(static_cast<size_t>(t % rows_) * kChannels + c) * row_size_];
  }

 private:
  double* Channel(int t, int c) {
    return &sums_[(static_cast<size_t>(t % rows_) * kChannels + c) * row_size_];
  }

  const PointGrid& grid_;
  double w_scale_;
  int row_size_;
  int rows_;
  std::vector<double> sums_;
  std::vector<double> w_;
};

// d[u] = min(d[u], max(k, along[u])): a row k away's distances taken in.
RANGEBREP_SIMD_CLONES void NearerRow(const uint8_t* __restrict along, uint8_t k,
                                     int n, uint8_t* __restrict d) {
  for (int u = 0; u < n; ++u) d[u] = std::min(d[u], std::max(k, along[u]));
}

// run[u]: usable with no jump within reach (distance > reach); rest[u]:
// usable with one 1 to reach away (distance >= 2).
RANGEBREP_SIMD_CLONES void SplitRuns(const uint8_t* __restrict usable,
                                     const uint8_t* __restrict distance,
                                     uint8_t reach, int n,
                                     uint8_t* __restrict run,
                                     uint8_t* __restrict rest) {
  for (int u = 0; u < n; ++u) {
    const uint8_t clear = distance[u] > reach;
    run[u] = usable[u] & clear;
    rest[u] = usable[u] & !clear & (distance[u] >= 2);
  }
}

// Chebyshev distance from each pixel to the nearest jump pixel, capped at
// cap, row by row: a window of radius d - 1 around the pixel holds no jump
// pixel, and so no pixel from the far side of a jump either. The distance
// along each row is kept for a ring of 2 cap - 1 rows; the distance is the
// least over the rows dv away of max(|dv|, distance along the row), the
// same as the two-pass chamfer transform.
class JumpDistance {
 public:
  JumpDistance(const JumpEdgeMap& jumps, int cap)
      : jumps_(jumps),
        cap_(cap),
        rows_(2 * cap - 1),
        along_(static_cast<size_t>(rows_) * jumps.width),
        any_(rows_, 0),
        distance_(jumps.width) {}

  // The distances of image row v; rows up to v + cap - 1 are read.
  const uint8_t* Row(int v) {
    const int w = jumps_.width, h = jumps_.height;
    while (built_ < std::min(h - 1, v + cap_ - 1)) BuildAlong(++built_);
    uint8_t* d = distance_.data();
    std::fill(d, d + w, static_cast<uint8_t>(cap_));
    const int lo = std::max(0, v - cap_ + 1);
    const int hi = std::min(h - 1, v + cap_ - 1);
    for (int r = lo; r <= hi; ++r) {
      if (!any_[r % rows_]) continue;  // no jump: all cap
      const uint8_t k = static_cast<uint8_t>(std::abs(r - v));
      const uint8_t* along = &along_[static_cast<size_t>(r % rows_) * w];
      NearerRow(along, k, w, d);
    }
    return d;
  }

 private:
  // The distance along row r to its nearest jump pixel (capped): cap
  // everywhere, then less within cap of each jump pixel (few per row).
  void BuildAlong(int r) {
    const int w = jumps_.width;
    const uint8_t* jump = &jumps_.is_jump[static_cast<size_t>(r) * w];
    uint8_t* along = &along_[static_cast<size_t>(r % rows_) * w];
    bool any = false;
    for (int u = 0; u < w; ++u) {
      // Eight pixels at a time where there is no jump.
      if ((u & 7) == 0 && u + 8 <= w) {
        uint64_t word;
        std::memcpy(&word, jump + u, sizeof word);
        if (word == 0) {
          u += 7;
          continue;
        }
      }
      if (!jump[u]) continue;
      if (!any) std::fill(along, along + w, static_cast<uint8_t>(cap_));
      any = true;
      const int lo = std::max(0, u - cap_ + 1),
                hi = std::min(w - 1, u + cap_ - 1);
      for (int k = lo; k <= hi; ++k) {
        along[k] = std::min(along[k], static_cast<uint8_t>(std::abs(k - u)));
      }
    }
    any_[r % rows_] = any;
  }

  const JumpEdgeMap& jumps_;
  int cap_;
  int rows_;
  std::vector<uint8_t> along_;
  std::vector<uint8_t> any_;
  std::vector<uint8_t> distance_;
  int built_ = -1;
};

// The image-domain fit's scale: w = Z / mean Z or mean Z / Z is about 1,
// so the determinant test below is scale free.
double DepthScale(const PointGrid& grid, const JumpEdgeMap& jumps) {
  double z_sum = 0.0;
  int z_count = 0;
  // Branch free (adding 0 changes no bit of the sum): which pixels are
  // usable is hard to predict.
  for (size_t i = 0; i < grid.valid.size(); ++i) {
    const bool usable = (grid.valid[i] != 0) & (jumps.is_jump[i] == 0);
    z_sum += usable ? grid.point_cam[i].z() : 0.0;
    z_count += usable;
  }
  if (z_count == 0) return 0.0;
  const double z_mean = z_sum / z_count;
  return grid.camera.IsPinhole() ? z_mean : 1.0 / z_mean;
}

// The unit normal (nx, ny, nz) / sqrt(length2) turned towards the sensor
// from the point (px, py, pz) (along -z for an orthographic camera), stored
// as floats: the tail the vectorised fits share, inlined into each.
template <bool kPinhole>
[[gnu::always_inline]] inline void StoreFacing(double nx, double ny, double nz,
                                               double length2, double px,
                                               double py, double pz, float* ox,
                                               float* oy, float* oz) {
  const double inverse = InverseSqrt(length2);
  nx *= inverse;
  ny *= inverse;
  nz *= inverse;
  const double facing = kPinhole ? -(nx * px + ny * py + nz * pz) : -nz;
  const double sign = facing < 0.0 ? -1.0 : 1.0;
  *ox = static_cast<float>(sign * nx);
  *oy = static_cast<float>(sign * ny);
  *oz = static_cast<float>(sign * nz);
}

// The first u in [from, to) with flag[u] == 0 for flags that are 0 or 1,
// else to; eight at a time over runs of 1.
inline int NextClear(const uint8_t* flag, int from, int to) {
  int u = from;
  for (; u < to && (u & 7) != 0; ++u) {
    if (!flag[u]) return u;
  }
  for (; u + 8 <= to; u += 8) {
    uint64_t word;
    std::memcpy(&word, flag + u, sizeof word);
    if (word != 0x0101010101010101ull) break;
  }
  for (; u < to; ++u) {
    if (!flag[u]) return u;
  }
  return to;
}

// A row of normals (x, y, z rows n apart; 0 where has is not set, in
// place) and has_normal into the map, in loops that vectorise.
RANGEBREP_SIMD_CLONES void StoreRow(float* __restrict xyz,
                                    const uint8_t* __restrict has, int n,
                                    float* __restrict normal,
                                    uint8_t* __restrict has_normal) {
  float *x = xyz, *y = xyz + n, *z = xyz + 2 * n;
  // Two loops: GCC vectorises each well, not the two in one.
  for (int u = 0; u < n; ++u) {
    const bool h = has[u] != 0;
    x[u] = h ? x[u] : 0.0f;
    y[u] = h ? y[u] : 0.0f;
    z[u] = h ? z[u] : 0.0f;
    has_normal[u] = h;
  }
  for (int u = 0; u < n; ++u) {
    normal[3 * u] = x[u];
    normal[3 * u + 1] = y[u];
    normal[3 * u + 2] = z[u];
  }
}

// has[j] = whether state[j] is 1 (a normal), other[j] = whether it is 3
// (left to FitListed), in a loop that vectorises.
RANGEBREP_SIMD_CLONES void Classify(const double* __restrict state, int n,
                                    uint8_t* __restrict has,
                                    uint8_t* __restrict other) {
  for (int j = 0; j < n; ++j) {
    has[j] = state[j] == 1.0;
    other[j] = state[j] == 3.0;
  }
}

// undecided[j] = whether state[j] is 0 (left to FitRunWindows), in a loop
// that vectorises.
RANGEBREP_SIMD_CLONES void Undecided(const double* __restrict state, int n,
                                     uint8_t* __restrict undecided) {
  for (int j = 0; j < n; ++j) undecided[j] = state[j] == 0.0;
}

// What the windows of one image row share.
struct RowInput {
  int v;
  const uint8_t* usable;
  const uint8_t* jump_distance;  // see JumpDistance
  const double *x, *y, *z;       // point_cam
};

// Fills the normals of one window, an image row at a time, into row
// buffers stored whole at the row's end (so the maps need no clearing).
class WindowFit {
 public:
  WindowFit(const PointGrid& grid, const NormalOptions& options, double w_scale,
            NormalMap& map)
      : grid_(grid),
        camera_(grid.camera),
        w_scale_(w_scale),
        map_(map),
        r_max_(options.window / 2),
        state_(grid.width),
        run_(grid.width),
        rest_(grid.width),
        other_(grid.width),
        has_(grid.width),
        normal_(3 * static_cast<size_t>(grid.width)),
        list_u_(grid.width + 1),
        list_r_(grid.width + 1),
        listed_stride_(grid.width + 8),
        listed_moments_(static_cast<size_t>(kListed) * listed_stride_),
        listed_state_(grid.width),
        listed_normal_(3 * static_cast<size_t>(grid.width)),
        table_rows_(2 * r_max_ + 2),
        min_support_(r_max_ + 1) {
    for (int r = 1; r <= r_max_; ++r) {
      const int side = 2 * r + 1;
      min_support_[r] = options.min_support > 0
                            ? std::min(options.min_support, side * side)
                            : (side * side + 1) / 2;
    }
    any_constants_ = Constants{};
    any_constants_.u0 = 0.5 * grid.width;
    any_constants_.v0 = 0.5 * grid.height;
    any_constants_.fx = camera_.fx;
    any_constants_.fy = camera_.fy;
    any_constants_.cx = camera_.cx;
    any_constants_.cy = camera_.cy;
    any_constants_.ortho_scale = -w_scale_ * camera_.pixel_size;
    const double side = 2 * r_max_ + 1;
    full_count_ = side * side;
    // A full window's centred second moments: var(u) = var(v) =
    // (side^2 - 1) / 12, cov(u, v) = 0.
    full_variance_ = (side * side - 1) / 12;
  }

  void Row(const RowInput& in, const MomentRing& ring) {
    const int w = grid_.width, h = grid_.height, r_max = r_max_;
    const int v = in.v;
    const int stride = ring.channel_stride();
    // Table rows v - r_max .. v + r_max + 1 (clipped to the table).
    for (int k = 0; k < 2 * r_max + 2; ++k) {
      table_rows_[k] = ring.Channel(std::clamp(v - r_max + k, 0, h), 0);
    }
    // Full-radius windows inside the image a run of columns at a time
    // (runs of usable pixels with no jump in reach), the rest listed and
    // fitted together (usable pixels with a jump 1 to r_max away or near
    // the border).
    const uint8_t* usable = in.usable;
    const uint8_t* distance = in.jump_distance;
    uint8_t* run = run_.data();
    uint8_t* rest = rest_.data();
    const int lo = r_max, hi = w - r_max;
    const bool rows_inside = v >= r_max && v + r_max < h && lo < hi;
    const uint8_t reach = static_cast<uint8_t>(r_max);
    SplitRuns(usable, distance, reach, w, run, rest);
    std::fill(has_.begin(), has_.end(), 0);
    listed_ = 0;
    if (rows_inside) {
      for (int u = NextSet(run, lo, hi); u < hi; u = NextSet(run, u, hi)) {
        const int first = u;
        u = NextClear(run, u, hi);
        if (camera_.IsPinhole()) {
          RunOfWindows<true>(in, first, u, stride);
        } else {
          RunOfWindows<false>(in, first, u, stride);
        }
      }
    }
    // Runs could not take the border columns (or any, near the border rows).
    const int first_run = rows_inside ? lo : w, last_run = rows_inside ? hi : w;
    for (int u = 0; u < w; ++u) {
      if (u == first_run) u = last_run;  // the runs' columns: rest only
      if (u >= w) break;
      rest[u] |= run[u];
    }
    // Smaller windows near jumps, none right beside one.
    for (int u = NextSet(rest, 0, w); u < w; u = NextSet(rest, u + 1, w)) {
      list_u_[listed_] = u;
      list_r_[listed_++] = std::min(r_max, distance[u] - 1);
    }
    if (camera_.IsPinhole()) {
      FitListed<true>(in, stride);
    } else {
      FitListed<false>(in, stride);
    }
    const int i = grid_.Index(0, v);
    StoreRow(normal_.data(), has_.data(), w, map_.normal_cam[i].data(),
             &map_.has_normal[i]);
  }

 private:
  // The windows of columns [lo, hi), all full-radius, inside the image
  // and with no jump: first as full windows (no unusable pixel, most),
  // then the others as general ones, a run of them at a time; the few
  // those cannot decide are listed for FitListed.
  template <bool kPinhole>
  void RunOfWindows(const RowInput& in, int lo, int hi, int stride) {
    const int r_max = r_max_, v = in.v, n = hi - lo;
    // Entry u - r_max of the table rows v - r_max and v + r_max + 1, and
    // the entry side further: the window's corners.
    Corners corners;
    corners.side = 2 * r_max + 1;
    for (int k = 0; k < MomentRing::kChannels; ++k) {
      corners.top[k] = table_rows_[0] + k * stride + lo - r_max;
      corners.bottom[k] = table_rows_[2 * r_max + 1] + k * stride + lo - r_max;
    }
    Constants f;
    f.first_u = lo;
    f.u0 = 0.5 * grid_.width;
    f.v0 = 0.5 * grid_.height;
    f.yc = v - f.v0;
    f.fx = camera_.fx;
    f.fy = camera_.fy;
    f.cx = camera_.cx;
    f.cy = camera_.cy;
    f.dy = camera_.cy - v;
    f.count = full_count_;
    f.variance = full_variance_;
    f.ortho_z = -full_count_ * full_variance_ * camera_.pixel_size * w_scale_;
    f.ortho_scale = -w_scale_ * camera_.pixel_size;
    f.min_support = min_support_[r_max];
    double* state = state_.data();
    const int w = grid_.width;
    float *x = normal_.data() + lo, *y = x + w, *z = y + w;
    FitFullWindows<kPinhole>(corners, f, in.x + lo, in.y + lo, in.z + lo, n,
                             state, x, y, z);
    // The others: a run at a time, from the same corners. (A run's fits
    // change only its own states, so the runs can be found first.)
    uint8_t* undecided = other_.data();
    Undecided(state, n, undecided);
    for (int j = NextSet(undecided, 0, n); j < n;
         j = NextSet(undecided, j, n)) {
      const int first = j;
      j = NextClear(undecided, j, n);
      Corners part = corners;
      for (int k = 0; k < MomentRing::kChannels; ++k) {
        part.top[k] += first;
        part.bottom[k] += first;
      }
      Constants g = f;
      g.first_u = lo + first;
      FitRunWindows<kPinhole>(part, g, in.x + lo + first, in.y + lo + first,
                              in.z + lo + first, j - first, state + first,
                              x + first, y + first, z + first);
    }
    // Those FitRunWindows could not decide (state 3, few) are listed for
    // FitListed.
    uint8_t* has = has_.data() + lo;
    uint8_t* other = other_.data();
    Classify(state, n, has, other);
    for (int j = NextSet(other, 0, n); j < n; j = NextSet(other, j + 1, n)) {
      list_u_[listed_] = lo + j;
      list_r_[listed_++] = r_max;
    }
  }

  // The listed windows (list_u_, list_r_: column and radius), any clipped
  // by the border or with unusable pixels: their moments gathered, then
  // fitted in a loop that vectorises; AnyWindow takes the few it cannot
  // decide.
  template <bool kPinhole>
  void FitListed(const RowInput& in, int stride) {
    using M = MomentRing;
    const int n = listed_, w = grid_.width;
    if (n == 0) return;
    const int* list_u = list_u_.data();
    const int* list_r = list_r_.data();
    // Entry k of row c at c * s + k.
    double* m = listed_moments_.data();
    const int s = listed_stride_;
    for (int k = 0; k < n; ++k) {
      const int u = list_u[k], r = list_r[k];
      const int bu0 = std::max(0, u - r), bu1 = std::min(w - 1, u + r) + 1;
      // Table rows max(0, v - r) and min(h, v + r + 1).
      const double* top = table_rows_[r_max_ - r];
      const double* bottom = table_rows_[r_max_ + r + 1];
      for (int c = 0; c < M::kChannels; ++c) {
        const double* t = top + c * stride;
        const double* b = bottom + c * stride;
        m[c * s + k] = b[bu1] - b[bu0] - t[bu1] + t[bu0];
      }
      m[kSupport * s + k] = min_support_[r];
      m[kX * s + k] = in.x[u];
      m[kY * s + k] = in.y[u];
      m[kZ * s + k] = in.z[u];
    }
    double* state = listed_state_.data();
    float *x = listed_normal_.data(), *y = x + w, *z = y + w;
    FitWindows<kPinhole>(m, s, any_constants_, n, state, x, y, z);
    for (int k = 0; k < n; ++k) {
      const int u = list_u[k];
      normal_[u] = x[k];
      normal_[w + u] = y[k];
      normal_[2 * w + u] = z[k];
      has_[u] = state[k] == 1.0;
      if (state[k] == 3.0) AnyWindow(in, u, list_r[k], stride);
    }
  }

  struct Corners {
    int side;
    const double* top[MomentRing::kChannels];
    const double* bottom[MomentRing::kChannels];
  };
  struct Constants {
    int first_u;
    double u0, v0, yc, fx, fy, cx, cy, dy, count, variance, ortho_z;
    double ortho_scale, min_support;
  };

  // The full windows of a run (see RunOfWindows), in a loop that
  // vectorises: state[j] 1 with the normal's components, or 0 (not full).
  template <bool kPinhole>
  RANGEBREP_SIMD_CLONES static void FitFullWindows(
      const Corners& s, const Constants& f, const double* __restrict px,
      const double* __restrict py, const double* __restrict pz, int n,
      double* __restrict state, float* __restrict ox, float* __restrict oy,
      float* __restrict oz) {
    using M = MomentRing;
    const int side = s.side;
    const double* __restrict tn = s.top[M::kN];
    const double* __restrict bn = s.bottom[M::kN];
    const double* __restrict tw = s.top[M::kW];
    const double* __restrict bw = s.bottom[M::kW];
    const double* __restrict tuw = s.top[M::kUW];
    const double* __restrict buw = s.bottom[M::kUW];
    const double* __restrict tvw = s.top[M::kVW];
    const double* __restrict bvw = s.bottom[M::kVW];
    for (int j = 0; j < n; ++j) {
      const double sum_n = bn[j + side] - bn[j] - tn[j + side] + tn[j];
      const double sum_w = bw[j + side] - bw[j] - tw[j + side] + tw[j];
      const double sum_uw = buw[j + side] - buw[j] - tuw[j + side] + tuw[j];
      const double sum_vw = bvw[j + side] - bvw[j] - tvw[j + side] + tvw[j];
      const double u = f.first_u + j, xc = u - f.u0;
      // Sums of (x - xc) w and (y - yc) w: n var times the slopes a, b.
      const double su = sum_uw - xc * sum_w, sv = sum_vw - f.yc * sum_w;
      double nx, ny, nz;
      if (kPinhole) {
        // n var (a fx, b fy, a (cx - u0) + b (cy - v0) + c), see AnyWindow.
        nx = su * f.fx;
        ny = sv * f.fy;
        nz = su * (f.cx - u) + sv * f.dy + sum_w * f.variance;
      } else {
        nx = su;
        ny = sv;
        nz = f.ortho_z;
      }
      const double length2 = nx * nx + ny * ny + nz * nz;
      state[j] = ((sum_n == f.count) & Normalisable(length2)) ? 1.0 : 0.0;
      StoreFacing<kPinhole>(nx, ny, nz, length2, px[j], py[j], pz[j], ox + j,
                            oy + j, oz + j);
    }
  }

  // Rows of FitListed's gathered values, stride apart: the nine moments,
  // then these.
  enum { kSupport = MomentRing::kChannels, kX, kY, kZ, kListed };

  // AnyWindow for listed windows (moments and points gathered in rows of m,
  // see kListed), in a loop that vectorises, with the same arithmetic:
  // state[j] 1 with the normal's components, 2 for none, or 3 where
  // AnyWindow would call Determined or the normal's length is extreme
  // (AnyWindow decides).
  template <bool kPinhole>
  RANGEBREP_SIMD_CLONES static void FitWindows(const double* __restrict m,
                                               int stride, const Constants& f,
                                               int n, double* __restrict state,
                                               float* __restrict ox,
                                               float* __restrict oy,
                                               float* __restrict oz) {
    using M = MomentRing;
    const double* __restrict m0 = m + M::kN * stride;
    const double* __restrict m1 = m + M::kU * stride;
    const double* __restrict m2 = m + M::kV * stride;
    const double* __restrict m3 = m + M::kUU * stride;
    const double* __restrict m4 = m + M::kUV * stride;
    const double* __restrict m5 = m + M::kVV * stride;
    const double* __restrict m6 = m + M::kW * stride;
    const double* __restrict m7 = m + M::kUW * stride;
    const double* __restrict m8 = m + M::kVW * stride;
    const double* __restrict support = m + kSupport * stride;
    const double* __restrict px = m + kX * stride;
    const double* __restrict py = m + kY * stride;
    const double* __restrict pz = m + kZ * stride;
    for (int j = 0; j < n; ++j) {
      const double count = m0[j];
      double nx, ny, nz, det;
      const double sq =
          Plane<kPinhole>(count, m1[j], m2[j], m3[j], m4[j], m5[j], m6[j],
                          m7[j], m8[j], f, &nx, &ny, &nz, &det);
      const double threshold = 1e-3 * sq * 0.25;
      const double q = count * (m3[j] + m5[j]);
      const double length2 = nx * nx + ny * ny + nz * nz;
      const double clear =
          ((det - threshold > 1e-14 * q * q) & Normalisable(length2)) ? 1.0
                                                                      : 3.0;
      state[j] = count < support[j] ? 2.0 : clear;
      StoreFacing<kPinhole>(nx, ny, nz, length2, px[j], py[j], pz[j], ox + j,
                            oy + j, oz + j);
    }
  }

  // AnyWindow for a run of full-radius windows inside the image, in a loop
  // that vectorises, with the same arithmetic: state[j] 1 with the normal's
  // components, 2 for none, or 3 when the determinant test is too close to
  // call here or the normal's length is extreme (AnyWindow decides).
  template <bool kPinhole>
  RANGEBREP_SIMD_CLONES static void FitRunWindows(
      const Corners& s, const Constants& f, const double* __restrict px,
      const double* __restrict py, const double* __restrict pz, int n,
      double* __restrict state, float* __restrict ox, float* __restrict oy,
      float* __restrict oz) {
    using M = MomentRing;
    const int side = s.side;
    const double* __restrict t0 = s.top[0];
    const double* __restrict t1 = s.top[1];
    const double* __restrict t2 = s.top[2];
    const double* __restrict t3 = s.top[3];
    const double* __restrict t4 = s.top[4];
    const double* __restrict t5 = s.top[5];
    const double* __restrict t6 = s.top[6];
    const double* __restrict t7 = s.top[7];
    const double* __restrict t8 = s.top[8];
    const double* __restrict b0 = s.bottom[0];
    const double* __restrict b1 = s.bottom[1];
    const double* __restrict b2 = s.bottom[2];
    const double* __restrict b3 = s.bottom[3];
    const double* __restrict b4 = s.bottom[4];
    const double* __restrict b5 = s.bottom[5];
    const double* __restrict b6 = s.bottom[6];
    const double* __restrict b7 = s.bottom[7];
    const double* __restrict b8 = s.bottom[8];
    static_assert(M::kN == 0 && M::kU == 1 && M::kV == 2 && M::kUU == 3 &&
                      M::kUV == 4 && M::kVV == 5 && M::kW == 6 && M::kUW == 7 &&
                      M::kVW == 8,
                  "channel order");
    for (int j = 0; j < n; ++j) {
      const double m = b0[j + side] - b0[j] - t0[j + side] + t0[j];
      const double su = b1[j + side] - b1[j] - t1[j + side] + t1[j];
      const double sv = b2[j + side] - b2[j] - t2[j + side] + t2[j];
      const double suu = b3[j + side] - b3[j] - t3[j + side] + t3[j];
      const double suv = b4[j + side] - b4[j] - t4[j + side] + t4[j];
      const double svv = b5[j + side] - b5[j] - t5[j + side] + t5[j];
      const double sw = b6[j + side] - b6[j] - t6[j + side] + t6[j];
      const double suw = b7[j + side] - b7[j] - t7[j + side] + t7[j];
      const double svw = b8[j + side] - b8[j] - t8[j + side] + t8[j];
      double nx, ny, nz, det;
      const double sq = Plane<kPinhole>(m, su, sv, suu, suv, svv, sw, suw, svw,
                                        f, &nx, &ny, &nz, &det);
      const double threshold = 1e-3 * sq * 0.25;
      const double q = m * (suu + svv);
      const double slack = 1e-14 * q * q;
      const double length2 = nx * nx + ny * ny + nz * nz;
      const double clear =
          ((det - threshold > slack) & Normalisable(length2)) ? 1.0 : 3.0;
      const double decided = threshold - det > slack ? 2.0 : clear;
      state[j] = m < f.min_support ? 2.0 : decided;
      StoreFacing<kPinhole>(nx, ny, nz, length2, px[j], py[j], pz[j], ox + j,
                            oy + j, oz + j);
    }
  }

  // The plane of a window's moments (n = m): the normal, scaled, in n*;
  // n^4 det in det; returns (n^2 tr)^2.
  template <bool kPinhole>
  static double Plane(double m, double su, double sv, double suu, double suv,
                      double svv, double sw, double suw, double svw,
                      const Constants& f, double* nx, double* ny, double* nz,
                      double* det) {
    // n^2 times the centred moments (exact: the geometric sums are).
    const double cuu = m * suu - su * su;
    const double cvv = m * svv - sv * sv;
    const double cuv = m * suv - su * sv;
    *det = cuu * cvv - cuv * cuv;  // n^4 det
    const double cuw = m * suw - su * sw;
    const double cvw = m * svw - sv * sw;
    // n^2 det (a, b) and n det c, where w = a x + b y + c with
    // x = u - u0, y = v - v0.
    const double a = cuw * cvv - cvw * cuv;
    const double b = cvw * cuu - cuw * cuv;
    const double c = sw * *det - a * su - b * sv;
    if (kPinhole) {
      // w_scale / Z = a (u - u0) + b (v - v0) + c, u = fx X / Z + cx.
      *nx = m * a * f.fx;
      *ny = m * b * f.fy;
      *nz = m * a * (f.cx - f.u0) + m * b * (f.cy - f.v0) + c;
    } else {
      // Z = (a (u - u0) + b (v - v0) + c) / w_scale, u = X / s + cx.
      *nx = a;
      *ny = b;
      *nz = f.ortho_scale * *det;
    }
    return (cuu + cvv) * (cuu + cvv);
  }

  // The general window: clipped by the border, with unusable pixels or a
  // smaller radius. The fit is that of the moments divided by n (the
  // thesis's form) multiplied out: the same plane, without the divisions.
  void AnyWindow(const RowInput& in, int u, int r, int stride) {
    using M = MomentRing;
    const int w = grid_.width;
    const int bu0 = std::max(0, u - r), bu1 = std::min(w - 1, u + r) + 1;
    // Table rows max(0, v - r) and min(h, v + r + 1).
    const double* top = table_rows_[r_max_ - r];
    const double* bottom = table_rows_[r_max_ + r + 1];
    double m[M::kChannels];
    for (int k = 0; k < M::kChannels; ++k) {
      const double* t = top + k * stride;
      const double* b = bottom + k * stride;
      m[k] = b[bu1] - b[bu0] - t[bu1] + t[bu0];
    }
    if (m[M::kN] < min_support_[r]) return;
    const Constants& f = any_constants_;
    double nx, ny, nz, det;
    const bool pinhole = camera_.IsPinhole();
    const double sq =
        pinhole ? Plane<true>(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7],
                              m[8], f, &nx, &ny, &nz, &det)
                : Plane<false>(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7],
                               m[8], f, &nx, &ny, &nz, &det);
    // A window whose pixels lie (nearly) on one image line fixes no plane.
    // The thesis's test, det > 1e-3 (tr / 2)^2 on the moments divided by n,
    // is clear here unless det is within the rounding of either form
    // (bounded by 1e-14 q^2, see Determined); then Determined decides.
    const double threshold = 1e-3 * sq * 0.25;
    const double q = m[M::kN] * (m[M::kUU] + m[M::kVV]);
    if (!(det - threshold > 1e-14 * q * q)) {
      const double cuu = m[M::kN] * m[M::kUU] - m[M::kU] * m[M::kU];
      const double cvv = m[M::kN] * m[M::kVV] - m[M::kV] * m[M::kV];
      const double cuv = m[M::kN] * m[M::kUV] - m[M::kU] * m[M::kV];
      if (!Determined(m, cuu, cvv, cuv, det)) return;
    }
    const double length2 = nx * nx + ny * ny + nz * nz;
    double inverse;
    if (Normalisable(length2)) {
      inverse = InverseSqrt(length2);
    } else {
      const double length = Eigen::Vector3d(nx, ny, nz).norm();
      if (!(length > 0.0) || !std::isfinite(length)) return;
      inverse = 1.0 / length;
    }
    nx *= inverse;
    ny *= inverse;
    nz *= inverse;
    // Facing the sensor: the sign of -n.X, as TowardsSensor (which sums in
    // another order: they differ only for a window seen exactly edge on).
    const double facing =
        pinhole ? -(nx * in.x[u] + ny * in.y[u] + nz * in.z[u]) : -nz;
    const double sign = facing < 0.0 ? -1.0 : 1.0;
    normal_[u] = static_cast<float>(sign * nx);
    normal_[w + u] = static_cast<float>(sign * ny);
    normal_[2 * w + u] = static_cast<float>(sign * nz);
    has_[u] = 1;
  }

  // The thesis's test det > 1e-3 (tr / 2)^2 on the moments divided by n,
  // decided on the n^4 multiples (exact but for det's last rounding) unless
  // the divided form's rounding, bounded by slack, could tip it; then in
  // that form itself. slack <= 60 eps q^2 with q = n (sum u^2 + sum v^2),
  // so det - threshold > 1e-14 q^2 needs no call.
  static bool Determined(const double m[], double cuu, double cvv, double cuv,
                         double det) {
    using M = MomentRing;
    const double n = m[M::kN];
    const double threshold = 1e-3 * (cuu + cvv) * (cuu + cvv) * 0.25;
    constexpr double kEps = 1.2e-16;
    const double su = m[M::kU], sv = m[M::kV];
    const double e_uu = 8 * kEps * (std::abs(n * m[M::kUU]) + su * su);
    const double e_vv = 8 * kEps * (std::abs(n * m[M::kVV]) + sv * sv);
    const double e_uv =
        8 * kEps * (std::abs(n * m[M::kUV]) + std::abs(su * sv));
    const double slack =
        e_uu * std::abs(cvv) + e_vv * std::abs(cuu) + 2 * e_uv * std::abs(cuv) +
        0.5e-3 * std::abs(cuu + cvv) * (e_uu + e_vv) +
        16 * kEps * (std::abs(cuu * cvv) + cuv * cuv + threshold);
    if (det - threshold > slack) return true;
    if (threshold - det > slack) return false;
    const double mu = m[M::kU] / n, mv = m[M::kV] / n;
    const double duu = m[M::kUU] / n - mu * mu;
    const double duv = m[M::kUV] / n - mu * mv;
    const double dvv = m[M::kVV] / n - mv * mv;
    const double d = duu * dvv - duv * duv;
    return d > 1e-3 * (duu + dvv) * (duu + dvv) * 0.25;
  }

  const PointGrid& grid_;
  const Camera& camera_;
  double w_scale_;
  NormalMap& map_;
  int r_max_;
  double full_count_ = 0;
  double full_variance_ = 0;
  Constants any_constants_;  // AnyWindow's (those of every row)
  // Per column of a run, see RunOfWindows (state is a double, as the loops
  // that set it vectorise only in one width).
  std::vector<double> state_;
  std::vector<uint8_t> run_, rest_, other_;  // see Row, RunOfWindows
  // The row's normals (x, y, z rows, width apart) where has_ is set.
  std::vector<uint8_t> has_;
  std::vector<float> normal_;
  // The windows FitListed fits: columns, radii, gathered values (see
  // kListed) and results.
  std::vector<int> list_u_, list_r_;
  int listed_ = 0;
  // Rows of listed_moments_, not a multiple of 4 KiB apart (stores that are
  // would be taken as overlapping later loads).
  int listed_stride_;
  std::vector<double> listed_moments_;
  std::vector<double> listed_state_;
  std::vector<float> listed_normal_;
  std::vector<const double*> table_rows_;  // see Row
  std::vector<int> min_support_;           // per radius
};

void GradientNormals(const PointGrid& grid, const std::vector<uint8_t>& usable,
                     NormalMap& map) {
  for (int v = 1; v + 1 < grid.height; ++v) {
    for (int u = 1; u + 1 < grid.width; ++u) {
      const int i = grid.Index(u, v);
      const int l = i - 1, r = i + 1, t = i - grid.width, b = i + grid.width;
      if (!usable[i] || !usable[l] || !usable[r] || !usable[t] || !usable[b]) {
        continue;
      }
      const Eigen::Vector3d normal =
          (grid.point_cam[r] - grid.point_cam[l])
              .cross(grid.point_cam[b] - grid.point_cam[t]);
      const double length = normal.norm();
      if (!(length > 0.0)) continue;
      map.normal_cam[i] =
          TowardsSensor(normal / length, grid.point_cam[i], grid.camera)
              .cast<float>();
      map.has_normal[i] = 1;
    }
  }
}

}  // namespace

void NormalOptions::Check() const {
  if (window < 3 || window % 2 == 0 || window > 101) {
    throw std::invalid_argument("normals: window must be odd, 3 to 101");
  }
  if (min_support < 0) {
    throw std::invalid_argument("normals: min_support must be >= 0");
  }
}

std::vector<NormalMap> EstimateNormals(const PointGrid& grid,
                                       const JumpEdgeMap& jumps,
                                       const NormalOptions& options,
                                       const std::vector<int>& windows) {
  options.Check();
  const size_t n = grid.valid.size();
  std::vector<NormalOptions> at(windows.size(), options);
  int r_max = 0;
  for (size_t k = 0; k < windows.size(); ++k) {
    at[k].window = windows[k];
    at[k].Check();
    r_max = std::max(r_max, windows[k] / 2);
  }
  std::vector<NormalMap> maps(windows.size());
  for (NormalMap& map : maps) {
    map.width = grid.width;
    map.height = grid.height;
    // Not zeroed: the least-squares sweep stores every row whole.
    map.normal_cam.resize(n);
    map.has_normal.resize(n);
  }
  // Zeroed as floats (a Vector3f is three packed floats): the assign loop
  // is slower than memset.
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "packed");
  auto zero_normals = [&] {
    for (NormalMap& map : maps) {
      if (n > 0)
        std::memset(map.normal_cam[0].data(), 0, 3 * n * sizeof(float));
    }
  };
  if (maps.empty() || n == 0) return maps;
  if (options.method == NormalMethod::kGradient) {
    zero_normals();
    std::vector<uint8_t> usable(n);
    for (size_t i = 0; i < n; ++i)
      usable[i] = grid.valid[i] && !jumps.is_jump[i];
    for (NormalMap& map : maps) GradientNormals(grid, usable, map);
    return maps;
  }
  const double w_scale = DepthScale(grid, jumps);
  if (!(w_scale > 0.0)) {  // no usable pixel
    zero_normals();
    return maps;
  }
  const int w = grid.width, h = grid.height;
  MomentRing ring(grid, r_max, w_scale);
  JumpDistance distance(jumps, r_max + 1);
  std::vector<WindowFit> fits;
  for (size_t k = 0; k < maps.size(); ++k) {
    fits.emplace_back(grid, at[k], w_scale, maps[k]);
  }
  // Usable pixels of a ring of rows: the table is built r_max + 1 rows
  // ahead of the row fitted.
  const int usable_rows = r_max + 2;
  std::vector<uint8_t> usable(static_cast<size_t>(usable_rows) * w);
  auto usable_row = [&](int v) {
    return &usable[static_cast<size_t>(v % usable_rows) * w];
  };
  // The points of the same ring of rows as x, y and z rows (the table
  // reads the depths, the fits all three).
  std::vector<double> points(static_cast<size_t>(usable_rows) * 3 * w);
  auto points_row = [&](int v) {
    return &points[static_cast<size_t>(v % usable_rows) * 3 * w];
  };
  int built = 0;  // table rows built (row 0 is all zero)
  for (int v = 0; v < h; ++v) {
    for (; built < std::min(h, v + r_max + 1); ++built) {
      const size_t first = static_cast<size_t>(built) * w;
      uint8_t* row = usable_row(built);
      UsableRow(&grid.valid[first], &jumps.is_jump[first], w, row);
      double* p = points_row(built);
      SplitPoints(&grid.point_cam[first], w, p);
      ring.Build(built + 1, row, p + 2 * w);
    }
    RowInput in;
    in.v = v;
    in.usable = usable_row(v);
    in.jump_distance = distance.Row(v);
    const double* px = points_row(v);
    in.x = px;
    in.y = px + w;
    in.z = px + 2 * w;
    for (WindowFit& fit : fits) fit.Row(in, ring);
  }
  return maps;
}

NormalMap EstimateNormals(const PointGrid& grid, const JumpEdgeMap& jumps,
                          const NormalOptions& options) {
  return std::move(EstimateNormals(grid, jumps, options, {options.window})[0]);
}

}  // namespace rangebrep
