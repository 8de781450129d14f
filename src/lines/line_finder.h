// The line finder of DetectJumpLines (thesis 3.2.2): for one accepted
// Hough cell, the jump pixels near its line split at gaps into runs (the
// thesis's start and end points), each refit by total least squares; an
// accepted line's pixels stop voting and can join no other line (Herman,
// thesis 2.1.2).
#ifndef RANGEBREP_LINES_LINE_FINDER_H_
#define RANGEBREP_LINES_LINE_FINDER_H_

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "lines/hough_space.h"
#include "lines/line_fit.h"
#include "rangebrep/lines.h"

namespace rangebrep::lines_internal {

// A jump pixel near a line; t is its coordinate along (-b, a).
struct Hit {
  float t;
  int16_t u, v;
  int index;
  bool compatible;  // its direction is within the window of the line's
  bool own;         // compatible and not claimed by a stronger line
  bool akin;        // within two windows: a stray direction of the band
};

// A growable array of hits that keeps its storage between uses.
class HitList {
 public:
  int size() const { return size_; }
  void clear() {
    size_ = 0;
    origin_ = 0.0f;
  }
  // SortAlong's bucket origin: the least t.
  float origin() const { return origin_; }
  void set_origin(float origin) { origin_ = origin; }
  Hit& operator[](int i) { return data_[i]; }
  const Hit& operator[](int i) const { return data_[i]; }
  const Hit* begin() const { return data_.data(); }
  const Hit* end() const { return data_.data() + size_; }
  Hit* begin() { return data_.data(); }
  Hit* end() { return data_.data() + size_; }
  // Room for extra more; write them from the pointer, then Commit.
  Hit* Reserve(int extra) {
    if (size_ + extra > static_cast<int>(data_.size())) {
      data_.resize(std::max<size_t>(size_ + extra, 2 * data_.size()));
    }
    return data_.data() + size_;
  }
  void Commit(const Hit* end) { size_ = static_cast<int>(end - data_.data()); }
  void Assign(const Hit* from, const Hit* to) {
    clear();
    Hit* out = Reserve(static_cast<int>(to - from));
    Commit(std::copy(from, to, out));
  }
  void Swap(HitList& other) {
    data_.swap(other.data_);
    std::swap(size_, other.size_);
    std::swap(origin_, other.origin_);
  }

 private:
  std::vector<Hit> data_;
  int size_ = 0;
  float origin_ = 0.0f;
};

// Hits [begin, end) with no gap along the line over max_gap_pixels. Hits
// are sorted by whole pixels of t only (see SortAlong).
struct Run {
  int begin = 0, end = 0;
  float t_lo = 0.0f, t_hi = 0.0f;
  // The compatible hits of least and greatest t: the run's ends.
  int first_compatible = -1, last_compatible = -1;
  int own = 0;
};

struct Buffers {
  HitList cell_hits, run_hits, best_hits, best_band, sorted;
  std::vector<Run> runs, cell_runs;
  std::vector<float> voters;
  std::vector<int> bucket_start;
  std::vector<std::pair<float, int>> ordered;
  std::vector<std::pair<int, int>> tried;
};

class LineFinder {
 public:
  LineFinder(const JumpEdgeMap& jumps, const HoughOptions& options,
             HoughSpace* space, Buffers* buffers)
      : jumps_(jumps), options_(options), s_(*space), b_(*buffers) {}

  // The lines of one candidate cell, if it still has the votes (stronger
  // lines may have taken them).
  void Extract(int cell, std::vector<JumpLine>* lines);

 private:
  void Collect(const Eigen::Vector3d& line, int line_k, int lo, int hi,
               HitList* hits, HitList* band);
  void SortAlong(HitList* hits);
  // Into b_.runs.
  const std::vector<Run>& Split(const HitList& hits);
  bool Choose(const LineMoments::Fit& fit, const HitList& hits, Run* chosen);
  bool Refine(const Run& run, int cell, JumpLine* out);
  void Claim(const JumpLine& line);

  const JumpEdgeMap& jumps_;
  const HoughOptions& options_;
  HoughSpace& s_;
  Buffers& b_;
};

}  // namespace rangebrep::lines_internal

#endif  // RANGEBREP_LINES_LINE_FINDER_H_
