// Seeded region growing (Adams and Bischof 1994) by distance to the planes:
// from the seed pixels, every valid pixel next to a region is queued with its
// distance to that region's plane, relative to the region's tolerance, and
// pixels are taken nearest first. So where two regions meet each pixel goes
// to the plane it lies on, whichever seed is nearer in the image, and no
// pixel joins a plane farther than tolerated.
#ifndef RANGEBREP_SEGMENT_SEEDED_GROWTH_H_
#define RANGEBREP_SEGMENT_SEEDED_GROWTH_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "rangebrep/point_grid.h"
#include "rangebrep/segment.h"

namespace rangebrep::segment_internal {

// What the growth needs of one region.
struct GrowthPlane {
  Plane plane;
  double inverse_tolerance = 0.0;  // 1 / the largest distance that joins
  // 1 / the distance that ranks like the tolerance does (pixels nearest
  // their plane relative to it join first); at most the tolerance.
  double inverse_rank_distance = 0.0;
  bool ok = false;  // false: the seeds stay but do not grow
};

// Runs on one image again and again as the seeds change, keeping its queues
// and its map of the pixels between runs, so that no run allocates or scans
// the whole label image.
class SeededGrowth {
 public:
  explicit SeededGrowth(const PointGrid& grid);  // with no seeds

  // The seeds change only through these: p gets a seed label, or loses it.
  void Seed(int p) { cell_[margin_ + p] = kTaken; }
  void Unseed(int p) { cell_[margin_ + p] = kFree; }
  // Whether p is a seed or invalid (between runs).
  bool Seeded(int p) const { return cell_[margin_ + p] == kTaken; }

  // labels holds the seeds on entry (0 = free; label l has planes[l - 1]) and
  // the grown regions on return. bits: PixelBits of the grid.
  void Run(const std::vector<uint8_t>& bits,
           const std::vector<GrowthPlane>& planes, std::vector<int>& labels);
  // The pixels the last run labelled, in the order it labelled them.
  const std::vector<int>& grown() const { return grown_; }

 private:
  static constexpr int kBuckets = 64;
  // A pixel's cell: kTaken (labelled, invalid or beyond the image), kFree
  // (nothing queued for it) or 1 + the lowest key queued for it. A pixel is
  // queued again only nearer: an entry no nearer would find it taken.
  enum : uint8_t { kTaken = 0, kFree = kBuckets + 1 };
  struct Entry {
    int pixel;
    int label;
  };
  // FIFO: entries before head are taken.
  struct Bucket {
    std::vector<Entry> entries;
    size_t head = 0;
  };
  // Calls offer(p) for each seed pixel p with a free neighbour, in scan
  // order (and some others).
  template <typename Offer>
  void ForBorders(const uint8_t* bits, Offer&& offer) const;

  const PointGrid& grid_;
  const int margin_;  // of cell_: a row and a word
  Bucket buckets_[kBuckets];
  std::vector<int> grown_;
  std::vector<uint8_t> cell_;  // one per pixel, after a margin
  // The label of the entry with the lowest key queued for each pixel, read
  // only where its cell holds that key (so never zeroed).
  std::unique_ptr<int[]> queued_by_;
};

}  // namespace rangebrep::segment_internal

#endif  // RANGEBREP_SEGMENT_SEEDED_GROWTH_H_
