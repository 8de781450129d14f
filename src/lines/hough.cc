// Jump lines from the Hough accumulator (thesis 3.2.2): votes guided by
// the gradient direction, the two thresholds of table 3.3, then, per
// accepted cell, the lines the LineFinder extracts.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lines/hough_space.h"
#include "lines/line_finder.h"
#include "rangebrep/lines.h"

namespace rangebrep {
namespace {

using lines_internal::Buffers;
using lines_internal::HoughSpace;
using lines_internal::LineFinder;

// Rounds of extraction: a line whose peak a stronger one hid shows once
// that one's pixels stop voting.
constexpr int kMaxRounds = 3;

void Require(bool ok, const char* field, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument(std::string("HoughOptions field '") + field +
                                "' " + what);
  }
}

}  // namespace

void HoughOptions::Check() const {
  Require(std::isfinite(theta_step_deg) && theta_step_deg > 0.0 &&
              theta_step_deg <= 45.0,
          "theta_step_deg", "must be in (0, 45]");
  Require(180.0 / theta_step_deg < 65000.0, "theta_step_deg", "is too small");
  Require(std::isfinite(rho_step) && rho_step > 0.0, "rho_step",
          "must be positive");
  Require(std::isfinite(direction_window_deg) && direction_window_deg >= 0.0,
          "direction_window_deg", "must be >= 0");
  Require(votes_threshold >= 0, "votes_threshold", "must be >= 0");
  Require(neighbourhood >= 0 && neighbourhood <= 16, "neighbourhood",
          "must be in [0, 16]");
  Require(2 * neighbourhood + 1 <= std::lround(180.0 / theta_step_deg),
          "neighbourhood", "spans more than 180 degrees of theta");
  Require(sum_threshold >= 0, "sum_threshold", "must be >= 0");
  Require(min_pixels >= 2, "min_pixels", "must be >= 2");
  Require(std::isfinite(max_gap_pixels) && max_gap_pixels >= 1.0,
          "max_gap_pixels", "must be >= 1");
  Require(std::isfinite(max_distance_px) && max_distance_px >= 0.5,
          "max_distance_px", "must be >= 0.5");
  Require(std::isfinite(suppress_distance_px) && suppress_distance_px >= 0.0,
          "suppress_distance_px", "must be >= 0");
  Require(std::isfinite(min_length_px) && min_length_px >= 0.0, "min_length_px",
          "must be >= 0");
}

std::vector<JumpLine> DetectJumpLines(const JumpEdgeMap& jumps,
                                      const HoughOptions& options) {
  options.Check();
  if (jumps.width < 0 || jumps.height < 0 || jumps.width > 32767 ||
      jumps.height > 32767) {
    throw std::invalid_argument(
        "JumpEdgeMap size " + std::to_string(jumps.width) + "x" +
        std::to_string(jumps.height) + " is out of range");
  }
  const size_t pixels = static_cast<size_t>(jumps.width) * jumps.height;
  if (jumps.is_jump.size() != pixels) {
    throw std::invalid_argument(
        "JumpEdgeMap::is_jump has " + std::to_string(jumps.is_jump.size()) +
        " entries, not width * height = " + std::to_string(pixels));
  }
  if (!jumps.direction.empty() && jumps.direction.size() != pixels) {
    throw std::invalid_argument(
        "JumpEdgeMap::direction has " + std::to_string(jumps.direction.size()) +
        " entries, not width * height = " + std::to_string(pixels));
  }
  std::vector<JumpLine> lines;
  if (pixels == 0) return lines;

  thread_local HoughSpace space;
  thread_local Buffers buffers;
  space.Configure(jumps, options);
  space.Vote(jumps);
  LineFinder finder(jumps, options, &space, &buffers);
  // Rounds: a line whose peak a stronger one hid shows once that one's
  // pixels stop voting. A cell tried before with the same votes (the same
  // voters) would give nothing again.
  std::vector<std::pair<int, int>>& tried = buffers.tried;  // (cell, votes)
  tried.clear();
  for (int round = 0; round < kMaxRounds; ++round) {
    const size_t before = lines.size();
    const size_t tried_before = tried.size();
    for (int cell : space.Candidates()) {
      const std::pair<int, int> key(cell, space.votes(cell));
      if (std::binary_search(tried.begin(), tried.begin() + tried_before,
                             key)) {
        continue;
      }
      tried.push_back(key);
      finder.Extract(cell, &lines);
    }
    if (lines.size() == before) break;
    std::sort(tried.begin(), tried.end());
  }
  space.Release();
  return lines;
}

}  // namespace rangebrep
