#include "segment/seeded_growth.h"

#include <algorithm>
#include <cmath>

#include "segment/pixel_bits.h"

namespace rangebrep::segment_internal {
namespace {

// 1 in each byte of the word at cell whose pixel is taken: bit 7 of
// 0x80 - cell (no byte borrows, cells are below 0x80).
uint64_t Taken8(const uint8_t* cell) {
  return ((kEachByte * 0x80 - Load8(cell)) >> 7) & kEachByte;
}

}  // namespace

SeededGrowth::SeededGrowth(const PointGrid& grid)
    : grid_(grid),
      margin_(grid.width + 8),
      cell_(grid.valid.size() + 2 * margin_, kTaken),
      queued_by_(new int[grid.valid.size()]) {
  const int n = static_cast<int>(grid.valid.size());
  const uint8_t* valid = grid.valid.data();
  uint8_t* cell = cell_.data() + margin_;
  for (int p = 0; p < n; ++p) cell[p] = valid[p] != 0 ? kFree : kTaken;
  // Room enough that the queues rarely grow (only touched memory counts).
  grown_.reserve(n);
  for (Bucket& bucket : buckets_) bucket.entries.reserve(n / 256 + 16);
}

template <typename Offer>
void SeededGrowth::ForBorders(const uint8_t* bits, Offer&& offer) const {
  static_assert(kTaken == 0 && kFree < 0x80, "Taken8 tests for zero");
  static_assert(kValid == 0x80, "the valid bit is the top one");
  const int w = grid_.width;
  const int n = static_cast<int>(grid_.valid.size());
  const uint8_t* cell = cell_.data() + margin_;
  // Eight pixels at a time: most are inside a region or outside all. The
  // test may pass at the ends of rows (where p - 1 is the row above's last
  // pixel); offer checks exactly. (Offers queue pixels as this goes: cells
  // of free pixels are then below kFree.)
  for (int p = 0; p + 8 <= n; p += 8) {
    const uint64_t seed = Taken8(cell + p) & (Load8(bits + p) >> 7) & kEachByte;
    if (seed == 0) continue;
    const uint64_t around = Taken8(cell + p - 1) & Taken8(cell + p + 1) &
                            Taken8(cell + p - w) & Taken8(cell + p + w);
    // Only the seeds with a neighbour not taken: offer does nothing for the
    // others (nor for pixels without a seed label), and these go in order.
    for (uint64_t border = seed & ~around; border != 0; border &= border - 1) {
      offer(p + LowestBit(border) / 8);
    }
  }
  for (int k = n / 8 * 8; k < n; ++k) offer(k);
}

void SeededGrowth::Run(const std::vector<uint8_t>& bits,
                       const std::vector<GrowthPlane>& planes,
                       std::vector<int>& labels) {
  const int w = grid_.width;
  const Eigen::Vector3d* points = grid_.point_cam.data();
  int* label = labels.data();
  uint8_t* cell = cell_.data() + margin_;
  grown_.clear();
  int lowest = kBuckets;
  // Queues the free neighbours of p, which has label l, that l's plane
  // takes. (The pointers are copied in, so that pushes do not reload them.)
  Bucket* buckets = buckets_;
  const GrowthPlane* plane = planes.data();
  const uint8_t* bits_of = bits.data();
  int* queued_by = queued_by_.get();
  auto offer = [cell, queued_by, points, buckets, plane, bits_of, w, &lowest](
                   int p, int l) {
    const GrowthPlane& g = plane[l - 1];
    ForNeighbours(p, w, bits_of[p], [&](int q) {
      const int c = cell[q];
      if (c == kTaken) return;
      // Queued by l already: the same key again, no nearer.
      if (c != kFree && queued_by[q] == l) return;
      const double distance = std::abs(g.plane.SignedDistance(points[q]));
      if (!(distance * g.inverse_tolerance <= 1.0)) return;
      const double rank = distance * g.inverse_rank_distance;
      const int key = std::min(kBuckets - 1, static_cast<int>(rank * kBuckets));
      // Buckets go lowest first, each in order: the entry queued before
      // takes q first.
      if (key + 1 >= c) return;
      cell[q] = static_cast<uint8_t>(key + 1);
      queued_by[q] = l;
      buckets[key].entries.push_back({q, l});
      lowest = std::min(lowest, key);
    });
  };
  ForBorders(bits.data(), [&](int p) {
    const int l = label[p];
    if (l > 0 && planes[l - 1].ok) offer(p, l);
  });
  while (lowest < kBuckets) {
    Bucket& bucket = buckets_[lowest];
    const size_t end = bucket.entries.size();
    if (bucket.head == end) {
      bucket.entries.clear();
      bucket.head = 0;
      ++lowest;
      continue;
    }
    // Take the bucket whole (FIFO), then look again from the lowest.
    const int level = lowest;
    for (size_t k = bucket.head; k < end; ++k) {
      const Entry e = bucket.entries[k];  // a copy: offer may reallocate
      if (cell[e.pixel] == kTaken) continue;
      cell[e.pixel] = kTaken;
      label[e.pixel] = e.label;
      grown_.push_back(e.pixel);
      offer(e.pixel, e.label);
    }
    bucket.head = end;
    if (lowest == level && bucket.head == bucket.entries.size()) {
      bucket.entries.clear();
      bucket.head = 0;
      ++lowest;
    }
  }
  // Back to the seeds: every queued pixel was taken.
  for (int p : grown_) cell[p] = kFree;
}

}  // namespace rangebrep::segment_internal
