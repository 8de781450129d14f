// The rho-theta accumulator of the jump-line Hough transform (thesis 3.2.2,
// tables 3.1-3.3) and the per-pixel state of one DetectJumpLines call.
#ifndef RANGEBREP_LINES_HOUGH_SPACE_H_
#define RANGEBREP_LINES_HOUGH_SPACE_H_

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "rangebrep/edges.h"
#include "rangebrep/lines.h"

namespace rangebrep::lines_internal {

constexpr uint16_t kNotJump = 0xFFFF;  // in HoughSpace::pixel_theta

// Theta cells k * theta_step, k in [0, n_theta), theta in [0, pi); rho cells
// r for rho = (r - rho_half) * rho_step. Meant to be kept per thread and
// reused: fresh multi-megabyte arrays cost more in page faults than the
// whole transform. Between calls (after Release) every array is clean:
// votes and sums 0, pixel_theta kNotJump, claimed 0.
class HoughSpace {
 public:
  // Sizes the space for the map (reusing the arrays when they fit) and marks
  // it in use; an interrupted call leaves it unclean and the next Configure
  // starts afresh.
  void Configure(const JumpEdgeMap& jumps, const HoughOptions& options);
  // Thesis 3.2.2: each jump pixel (is_jump == 1, finite direction) votes for
  // the thetas within the window of its gradient direction (mod 180
  // degrees); unguided, for all.
  void Vote(const JumpEdgeMap& jumps);
  // Thesis table 3.3: the cells with more than the votes threshold whose
  // neighbourhood sums to more than the sum threshold and is a local maximum
  // of that sum, strongest first; each as the cell of its neighbourhood with
  // the most votes. Reflects un-voting so far.
  std::vector<int> Candidates();
  // The table 3.3 test on one cell's current votes.
  bool Passes(int cell) const;
  int votes_threshold() const { return votes_threshold_; }
  // The coordinates along the cell's line (along (-sin, cos) of its theta)
  // of the unclaimed pixels voting for it, unsorted.
  void VoterPositions(int cell, std::vector<float>* t) const;

  // Herman (thesis 2.1.2): a pixel a line takes stops voting, once
  // UnvotePending() runs.
  void Claim(int i, int u, int v) {
    if (claimed_[i]) return;
    claimed_[i] = 1;
    pending_.push_back({i, u, v});
  }
  void UnvotePending();
  void Release();

  int width() const { return width_; }
  int height() const { return height_; }
  int n_rho() const { return n_rho_; }
  double theta_step() const { return theta_step_; }
  double CellTheta(int cell) const { return (cell / n_rho_) * theta_step_; }
  double CellRho(int cell) const {
    return (cell % n_rho_ - rho_half_) * rho_step_;
  }
  int CellThetaIndex(int cell) const { return cell / n_rho_; }
  int votes(int cell) const { return votes_[cell]; }
  // The theta cell of a line normal's angle (any, radians).
  int ThetaCell(double angle) const {
    int k = static_cast<int>(std::floor(angle / theta_step_ + 0.5)) % n_theta_;
    return k < 0 ? k + n_theta_ : k;
  }
  // Whether the 8x8 block of pixel (u, v) holds a jump pixel.
  static constexpr int kBlockShift = 3;
  const uint8_t* blocks() const { return blocks_.data(); }
  int blocks_wide() const { return blocks_wide_; }
  // Pixel i's theta cell, or kNotJump.
  const uint16_t* pixel_theta() const { return pixel_theta_.data(); }
  const uint8_t* claimed() const { return claimed_.data(); }
  bool claimed(int i) const { return claimed_[i] != 0; }
  // How many direction windows theta cell k is from line_k: 0 if a pixel
  // of cell k votes for (and may belong to) a line in cell line_k, 1 if
  // within two windows, else 2. Unguided: 0.
  int WindowsApart(int k, int line_k) const {
    if (!guided_) return 0;
    int d = k > line_k ? k - line_k : line_k - k;
    d = d < n_theta_ - d ? d : n_theta_ - d;
    return (d > window_) + (d > 2 * window_);
  }
  bool Compatible(int k, int line_k) const {
    return WindowsApart(k, line_k) == 0;
  }

 private:
  // Cell (k + dk, r + dr), or -1; crossing theta = 0 or 180 degrees
  // mirrors rho.
  int Neighbour(int k, int r, int dk, int dr) const;
  int NeighbourhoodSum(int cell) const;
  // The rho cell of (u, v) for cos_[k], sin_[k]: voting and un-voting must
  // agree.
  static int RhoCell(float u, float v, float c, float s, float offset) {
    return static_cast<int>(u * c + v * s + offset);
  }
  float RhoOffset() const { return static_cast<float>(rho_half_) + 0.5f; }
  struct Pixel {
    int index, u, v;
  };
  // Buckets pixels by theta cell: (*start)[k] is the first slot of cell k
  // (n_theta + 1 entries); their coordinates in slot order.
  void Bucket(const std::vector<Pixel>& pixels, std::vector<int>* start,
              std::vector<float>* u, std::vector<float>* v,
              std::vector<int>* index);
  // The slots of the pixels that vote in theta row k, as at most two ranges.
  int WindowRanges(int k, const std::vector<int>& start,
                   int ranges[2][2]) const;

  int width_ = 0, height_ = 0;
  int n_theta_ = 0;
  double theta_step_ = 0.0;  // radians
  bool guided_ = true;
  int window_ = 0;  // theta cells either side of a pixel's direction
  double rho_step_ = 1.0;
  int rho_half_ = 0, n_rho_ = 0;
  int votes_threshold_ = 0, sum_threshold_ = 0, neighbourhood_ = 1;
  // cos and sin of theta over rho_step for k in [0, 3 n_theta) (k and
  // k + n_theta are the same cell), so a window never wraps; row offsets.
  std::vector<float> cos_, sin_;
  std::vector<int> row_base_;
  std::vector<int32_t> votes_, sums_;          // n_theta rows of n_rho cells
  std::vector<std::pair<int, int>> row_span_;  // rho cells voted per row
  std::vector<int32_t> row_buffers_;           // 4 rows, 0 between uses
  std::vector<uint16_t> pixel_theta_;
  std::vector<uint8_t> claimed_;
  std::vector<uint8_t> blocks_;  // per 8x8 block: 1 if it has jump pixels
  int blocks_wide_ = 0;
  std::vector<Pixel> jump_pixels_;  // those with a pixel_theta
  std::vector<int> strong_;         // cells over the votes threshold
  std::vector<int> touched_sums_;
  std::vector<Pixel> pending_;  // claimed, still voting
  std::vector<int> next_;
  // The jump pixels bucketed by theta cell (for voting), and the pending.
  std::vector<int> start_, bucket_index_;
  std::vector<float> bucket_u_, bucket_v_;
  std::vector<int> pending_start_, pending_index_;
  std::vector<float> pending_u_, pending_v_;
  bool clean_ = true;
};

}  // namespace rangebrep::lines_internal

#endif  // RANGEBREP_LINES_HOUGH_SPACE_H_
