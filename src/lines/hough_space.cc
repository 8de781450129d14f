#include "lines/hough_space.h"

#include <algorithm>
#include <cstring>

namespace rangebrep::lines_internal {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

void HoughSpace::Configure(const JumpEdgeMap& jumps,
                           const HoughOptions& options) {
  // The two thresholds of thesis table 3.3 (0 = from min_pixels: a pixel
  // votes once per theta, so the neighbourhood counts it 2n + 1 times).
  neighbourhood_ = options.neighbourhood;
  votes_threshold_ = options.votes_threshold > 0
                         ? options.votes_threshold
                         : std::max(1, options.min_pixels / 2 - 1);
  sum_threshold_ = options.sum_threshold > 0
                       ? options.sum_threshold
                       : std::max(votes_threshold_, (2 * neighbourhood_ + 1) *
                                                        options.min_pixels / 2);
  const int n_theta = std::max(
      4, static_cast<int>(std::lround(180.0 / options.theta_step_deg)));
  const double diagonal = std::hypot(jumps.width - 1.0, jumps.height - 1.0);
  const int rho_half =
      static_cast<int>(std::ceil(diagonal / options.rho_step)) + 1;
  const bool same = clean_ && !votes_.empty() && width_ == jumps.width &&
                    height_ == jumps.height && n_theta_ == n_theta &&
                    rho_half_ == rho_half && rho_step_ == options.rho_step;
  width_ = jumps.width;
  height_ = jumps.height;
  n_theta_ = n_theta;
  theta_step_ = kPi / n_theta;
  guided_ = !jumps.direction.empty() && options.direction_window_deg < 90.0;
  // < 90 degrees, so 2 * window + 1 <= n_theta.
  window_ = static_cast<int>(std::floor(
      options.direction_window_deg * kPi / 180.0 / theta_step_ + 1e-9));
  rho_step_ = options.rho_step;
  rho_half_ = rho_half;
  n_rho_ = 2 * rho_half + 1;
  clean_ = false;
  if (same) return;
  cos_.resize(3 * n_theta_);
  sin_.resize(3 * n_theta_);
  row_base_.resize(3 * n_theta_);
  for (int k = 0; k < 3 * n_theta_; ++k) {
    const int row = k % n_theta_;
    row_base_[k] = row * n_rho_;
    cos_[k] = static_cast<float>(std::cos(row * theta_step_) / rho_step_);
    sin_[k] = static_cast<float>(std::sin(row * theta_step_) / rho_step_);
  }
  const size_t cells = static_cast<size_t>(n_theta_) * n_rho_;
  const size_t pixels = static_cast<size_t>(width_) * height_;
  votes_.assign(cells, 0);
  sums_.assign(cells, 0);
  row_span_.assign(n_theta_, {0, -1});
  row_buffers_.assign(4 * static_cast<size_t>(n_rho_), 0);
  pixel_theta_.assign(pixels, kNotJump);
  claimed_.assign(pixels, 0);
  blocks_wide_ = (width_ >> kBlockShift) + 1;
  blocks_.assign(
      static_cast<size_t>(blocks_wide_) * ((height_ >> kBlockShift) + 1), 0);
  jump_pixels_.clear();
  strong_.clear();
  touched_sums_.clear();
  pending_.clear();
}

void HoughSpace::Release() {
  for (int k = 0; k < n_theta_; ++k) {
    int32_t* row = votes_.data() + static_cast<size_t>(k) * n_rho_;
    std::fill(row + row_span_[k].first, row + row_span_[k].second + 1, 0);
    row_span_[k] = {0, -1};
  }
  for (const Pixel& p : jump_pixels_) {
    pixel_theta_[p.index] = kNotJump;
    claimed_[p.index] = 0;
    blocks_[(p.v >> kBlockShift) * blocks_wide_ + (p.u >> kBlockShift)] = 0;
  }
  for (int c : touched_sums_) sums_[c] = 0;
  jump_pixels_.clear();
  strong_.clear();
  touched_sums_.clear();
  pending_.clear();
  clean_ = true;
}

int HoughSpace::Neighbour(int k, int r, int dk, int dr) const {
  int kk = k + dk, rr = r + dr;
  if (kk < 0 || kk >= n_theta_) {
    kk = kk < 0 ? kk + n_theta_ : kk - n_theta_;
    rr = 2 * rho_half_ - rr;
  }
  if (rr < 0 || rr >= n_rho_) return -1;
  return kk * n_rho_ + rr;
}

int HoughSpace::NeighbourhoodSum(int cell) const {
  const int n = neighbourhood_;
  const int k = cell / n_rho_, r = cell % n_rho_;
  int sum = 0;
  if (k >= n && k + n < n_theta_ && r >= n && r + n < n_rho_) {
    for (int dk = -n; dk <= n; ++dk) {  // no wrap, no edge
      const int32_t* row = votes_.data() + cell + dk * n_rho_;
      for (int dr = -n; dr <= n; ++dr) sum += row[dr];
    }
    return sum;
  }
  for (int dk = -n; dk <= n; ++dk) {
    for (int dr = -n; dr <= n; ++dr) {
      const int q = Neighbour(k, r, dk, dr);
      if (q >= 0) sum += votes_[q];
    }
  }
  return sum;
}

bool HoughSpace::Passes(int cell) const {
  return votes_[cell] > votes_threshold_ &&
         NeighbourhoodSum(cell) > sum_threshold_;
}

void HoughSpace::Bucket(const std::vector<Pixel>& pixels,
                        std::vector<int>* start, std::vector<float>* u,
                        std::vector<float>* v, std::vector<int>* index) {
  start->assign(n_theta_ + 1, 0);
  for (const Pixel& p : pixels) ++(*start)[pixel_theta_[p.index] + 1];
  for (int k = 0; k < n_theta_; ++k) (*start)[k + 1] += (*start)[k];
  u->resize(pixels.size());
  v->resize(pixels.size());
  index->resize(pixels.size());
  next_.assign(start->begin(), start->end() - 1);
  for (const Pixel& p : pixels) {
    const int slot = next_[pixel_theta_[p.index]]++;
    (*u)[slot] = static_cast<float>(p.u);
    (*v)[slot] = static_cast<float>(p.v);
    (*index)[slot] = p.index;
  }
}

void HoughSpace::VoterPositions(int cell, std::vector<float>* t) const {
  t->clear();
  const int k = cell / n_rho_, r = cell % n_rho_;
  const float c = cos_[k], s = sin_[k], offset = RhoOffset();
  // Along (-sin, cos), in pixels (cos_ and sin_ are over rho_step).
  const float tu = static_cast<float>(-s * rho_step_);
  const float tv = static_cast<float>(c * rho_step_);
  int ranges[2][2];
  const int n_ranges = WindowRanges(k, start_, ranges);
  for (int q = 0; q < n_ranges; ++q) {
    for (int p = ranges[q][0]; p < ranges[q][1]; ++p) {
      const float u = bucket_u_[p], v = bucket_v_[p];
      if (RhoCell(u, v, c, s, offset) == r && !claimed_[bucket_index_[p]]) {
        t->push_back(u * tu + v * tv);
      }
    }
  }
}

int HoughSpace::WindowRanges(int k, const std::vector<int>& start,
                             int ranges[2][2]) const {
  const int count = start[n_theta_];
  if (!guided_) {
    ranges[0][0] = 0;
    ranges[0][1] = count;
    return 1;
  }
  const int lo = k - window_, hi = k + window_ + 1;  // cells [lo, hi)
  if (lo < 0 || hi > n_theta_) {
    ranges[0][0] = start[lo < 0 ? lo + n_theta_ : lo];
    ranges[0][1] = count;
    ranges[1][0] = 0;
    ranges[1][1] = start[hi > n_theta_ ? hi - n_theta_ : hi];
    return 2;
  }
  ranges[0][0] = start[lo];
  ranges[0][1] = start[hi];
  return 1;
}

// Voting goes theta row by theta row over the pixels bucketed by direction,
// so a row stays in cache.
void HoughSpace::Vote(const JumpEdgeMap& jumps) {
  for (int v = 0; v < height_; ++v) {
    const uint8_t* is_jump =
        jumps.is_jump.data() + static_cast<size_t>(v) * width_;
    for (int u = 0; u < width_; ++u) {
      if ((u & 7) == 0 && u + 8 <= width_) {  // eight non-jump pixels at once
        uint64_t word;
        std::memcpy(&word, is_jump + u, 8);
        if (word == 0) {
          u += 7;
          continue;
        }
      }
      if (is_jump[u] != 1) continue;
      const int i = v * width_ + u;
      int k = 0;
      if (guided_) {
        const double direction = jumps.direction[i];
        if (!std::isfinite(direction)) continue;
        k = ThetaCell(direction);
      }
      pixel_theta_[i] = static_cast<uint16_t>(k);
      jump_pixels_.push_back({i, u, v});
      blocks_[(v >> kBlockShift) * blocks_wide_ + (u >> kBlockShift)] = 1;
    }
  }
  Bucket(jump_pixels_, &start_, &bucket_u_, &bucket_v_, &bucket_index_);
  const int count = start_[n_theta_];
  const float* bu = bucket_u_.data();
  const float* bv = bucket_v_.data();
  const float offset = RhoOffset();
  // The pixels' bounding box: rows are voted (and later cleaned) only over
  // the rho cells it reaches.
  float box[4][2] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
  if (count > 0) {
    float u0 = bu[0], u1 = bu[0], v0 = bv[0], v1 = bv[0];
    for (int p = 1; p < count; ++p) {
      u0 = std::min(u0, bu[p]);
      u1 = std::max(u1, bu[p]);
      v0 = std::min(v0, bv[p]);
      v1 = std::max(v1, bv[p]);
    }
    const float corners[4][2] = {{u0, v0}, {u1, v0}, {u0, v1}, {u1, v1}};
    std::memcpy(box, corners, sizeof(box));
  }
  int32_t* acc[4];
  for (int j = 0; j < 4; ++j) acc[j] = row_buffers_.data() + j * n_rho_;
  for (int k = 0; k < n_theta_; ++k) {
    const float c = cos_[k], s = sin_[k];
    int ranges[2][2];
    const int n_ranges = WindowRanges(k, start_, ranges);
    // Neighbouring pixels often share a cell: four interleaved rows avoid a
    // store-to-load dependency per vote.
    for (int q = 0; q < n_ranges; ++q) {
      int p = ranges[q][0];
      const int end = ranges[q][1];
      for (; p + 3 < end; p += 4) {
        ++acc[0][RhoCell(bu[p], bv[p], c, s, offset)];
        ++acc[1][RhoCell(bu[p + 1], bv[p + 1], c, s, offset)];
        ++acc[2][RhoCell(bu[p + 2], bv[p + 2], c, s, offset)];
        ++acc[3][RhoCell(bu[p + 3], bv[p + 3], c, s, offset)];
      }
      for (; p < end; ++p) ++acc[0][RhoCell(bu[p], bv[p], c, s, offset)];
    }
    int r_lo = n_rho_, r_hi = -1;
    for (const float* corner : box) {
      const int r = RhoCell(corner[0], corner[1], c, s, offset);
      r_lo = std::min(r_lo, r - 1);
      r_hi = std::max(r_hi, r + 1);
    }
    r_lo = std::max(r_lo, 0);
    r_hi = std::min(r_hi, n_rho_ - 1);
    row_span_[k] = {r_lo, r_hi};
    int32_t* __restrict row = votes_.data() + static_cast<size_t>(k) * n_rho_;
    int32_t* __restrict a0 = acc[0];
    int32_t* __restrict a1 = acc[1];
    int32_t* __restrict a2 = acc[2];
    int32_t* __restrict a3 = acc[3];
    for (int r = r_lo; r <= r_hi; ++r) {
      row[r] = a0[r] + a1[r] + a2[r] + a3[r];
      a0[r] = a1[r] = a2[r] = a3[r] = 0;
    }
    const int base = k * n_rho_, threshold = votes_threshold_;
    for (int r = r_lo; r <= r_hi; ++r) {
      if (row[r] > threshold) strong_.push_back(base + r);
    }
  }
}

// Un-voting goes theta row by theta row too.
void HoughSpace::UnvotePending() {
  if (pending_.empty()) return;
  Bucket(pending_, &pending_start_, &pending_u_, &pending_v_, &pending_index_);
  const float offset = RhoOffset();
  const float* pu = pending_u_.data();
  const float* pv = pending_v_.data();
  for (int k = 0; k < n_theta_; ++k) {
    int ranges[2][2];
    const int n_ranges = WindowRanges(k, pending_start_, ranges);
    const float c = cos_[k], s = sin_[k];
    int32_t* row = votes_.data() + static_cast<size_t>(k) * n_rho_;
    for (int q = 0; q < n_ranges; ++q) {
      for (int p = ranges[q][0]; p < ranges[q][1]; ++p) {
        int32_t& cell = row[RhoCell(pu[p], pv[p], c, s, offset)];
        cell -= cell > 0;
      }
    }
  }
  pending_.clear();
}

std::vector<int> HoughSpace::Candidates() {
  const int n = neighbourhood_;
  strong_.erase(
      std::remove_if(strong_.begin(), strong_.end(),
                     [this](int c) { return votes_[c] <= votes_threshold_; }),
      strong_.end());
  for (int c : strong_) {
    sums_[c] = NeighbourhoodSum(c);
    touched_sums_.push_back(c);
  }
  std::vector<std::pair<int, int>> peaks;  // (sum, cell)
  for (int c : strong_) {
    const int sum = sums_[c];
    if (sum <= sum_threshold_) continue;
    const int k = c / n_rho_, r = c % n_rho_;
    bool peak = true;
    for (int dk = -n; dk <= n && peak; ++dk) {
      for (int dr = -n; dr <= n; ++dr) {
        const int q = Neighbour(k, r, dk, dr);
        if (q < 0 || q == c) continue;
        if (sums_[q] > sum || (sums_[q] == sum && q < c)) {
          peak = false;
          break;
        }
      }
    }
    if (peak) peaks.emplace_back(sum, c);
  }
  // Strongest first; ties: more votes, then the lower cell index.
  std::sort(peaks.begin(), peaks.end(), [this](const auto& x, const auto& y) {
    if (x.first != y.first) return x.first > y.first;
    const int vx = votes_[x.second], vy = votes_[y.second];
    if (vx != vy) return vx > vy;
    return x.second < y.second;
  });
  // Each peak's line is its neighbourhood's cell with the most votes (the
  // box sum of a thin ridge can peak beside it); one line per such cell.
  std::vector<int> candidates;
  candidates.reserve(peaks.size());
  for (const auto& peak : peaks) {
    const int c = peak.second, k = c / n_rho_, r = c % n_rho_;
    int seed = c;
    for (int dk = -n; dk <= n; ++dk) {
      for (int dr = -n; dr <= n; ++dr) {
        const int q = Neighbour(k, r, dk, dr);
        if (q < 0) continue;
        if (votes_[q] > votes_[seed] ||
            (votes_[q] == votes_[seed] && q < seed)) {
          seed = q;
        }
      }
    }
    if (sums_[seed] >= 0) candidates.push_back(seed);
    sums_[seed] = -1;  // the sums are no longer needed: mark it taken
    touched_sums_.push_back(seed);
  }
  for (int c : touched_sums_) sums_[c] = 0;
  touched_sums_.clear();
  return candidates;
}

}  // namespace rangebrep::lines_internal
