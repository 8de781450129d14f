// The merge of adjacent regions one plane explains (thesis 3.2.5: regions
// whose planes agree become one), agglomerative over the region adjacency
// graph.
#ifndef RANGEBREP_SEGMENT_REGION_MERGE_H_
#define RANGEBREP_SEGMENT_REGION_MERGE_H_

#include <numeric>
#include <utility>
#include <vector>

#include "rangebrep/noise_model.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/segment.h"
#include "segment/plane_fit.h"

namespace rangebrep::segment_internal {

// A region's plane: the moments of the points it was fitted to, the plane
// and their rms distance from it (ok: the fit exists).
struct RegionFit {
  PointMoments moments;
  Plane plane;
  double rms = 0.0;
  bool ok = false;
};

// Which regions have merged into which.
class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int Find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  // The smaller index stays the root, so results do not depend on order.
  int Union(int a, int b) {
    a = Find(a), b = Find(b);
    if (a > b) std::swap(a, b);
    parent_[b] = a;
    return a;
  }

 private:
  std::vector<int> parent_;
};

// Agglomerative merging over the region adjacency graph: the pair with the
// lowest cost merges first, costs of pairs touching a merged region are
// recomputed, until no pair has cost <= 1.
void MergeCoplanarRegions(const PointGrid& grid, const std::vector<int>& labels,
                          const NoiseModel& noise, const RegionOptions& options,
                          std::vector<RegionFit>& fits, UnionFind& sets);

}  // namespace rangebrep::segment_internal

#endif  // RANGEBREP_SEGMENT_REGION_MERGE_H_
