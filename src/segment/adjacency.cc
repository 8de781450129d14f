// Region adjacency: which regions touch, across a roof or a jump, and how
// long their shared border is.
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "rangebrep/segment.h"

namespace rangebrep {
namespace {

constexpr int kBlock = 16;

// Whether the kBlock pixels from row[0], the one after them and the kBlock
// below carry one label. Not inlined: alone, the compiler vectorises it.
[[gnu::noinline]] bool OneLabel(const int* row, const int* below) {
  int differ = 0;
  for (int k = 0; k < kBlock; ++k) {
    differ |= (row[k] ^ row[k + 1]) | (row[k] ^ below[k]);
  }
  return differ == 0;
}

}  // namespace

void AdjacencyOptions::Check() const {
  if (gap_pixels < 0 || gap_pixels > 50) {
    throw std::invalid_argument("adjacency: gap_pixels must be 0 to 50");
  }
}

std::vector<RegionAdjacency> FindAdjacency(const PointGrid& grid,
                                           const JumpEdgeMap& jumps,
                                           const Segmentation& segmentation,
                                           const AdjacencyOptions& options) {
  options.Check();
  const int w = segmentation.width, h = segmentation.height;
  const std::vector<int>& labels = segmentation.labels;
  struct Tally {
    int roof = 0, jump = 0;
  };
  std::map<std::pair<int, int>, Tally> tallies;
  // Walk right and down from each labelled pixel across at most gap_pixels
  // unlabelled ones; the first labelled pixel met is the neighbour.
  const int steps[2] = {1, w};
  auto pixel = [&](int u, int v) {
    const int i = v * w + u;
    const int a = labels[i];
    if (a <= 0) return;
    for (int s = 0; s < 2; ++s) {
      int j = i;
      int uu = u, vv = v;
      for (int k = 0; k <= options.gap_pixels; ++k) {
        (s == 0 ? uu : vv) += 1;
        if (uu >= w || vv >= h) break;
        j += steps[s];
        if (labels[j] == 0) continue;
        const int b = labels[j];
        if (b == a) break;
        // Across a jump when a jump pixel (or a pixel with no data) lies
        // on the way from one to the other.
        bool is_jump = false;
        for (int m = i; m <= j && !is_jump; m += steps[s]) {
          is_jump = jumps.is_jump[m] || !grid.valid[m];
        }
        Tally& t = tallies[{std::min(a, b), std::max(a, b)}];
        (is_jump ? t.jump : t.roof) += 1;
        break;
      }
    }
  };
  for (int v = 0; v < h; ++v) {
    const int* row = labels.data() + static_cast<size_t>(v) * w;
    int u = 0;
    // Most blocks lie inside one region (or outside all), where every walk
    // stops at its first step: skipped whole.
    if (v + 1 < h) {
      for (; u + kBlock < w; u += kBlock) {
        if (OneLabel(row + u, row + u + w)) continue;
        for (int k = u; k < u + kBlock; ++k) {
          // Unlabelled, or inside a region: no walk finds anything.
          const int a = row[k];
          if (a <= 0 || (row[k + 1] == a && row[k + w] == a)) continue;
          pixel(k, v);
        }
      }
    }
    for (; u < w; ++u) pixel(u, v);
  }
  std::vector<RegionAdjacency> out;
  for (const auto& [key, t] : tallies) {
    RegionAdjacency adj;
    adj.label_a = key.first;
    adj.label_b = key.second;
    adj.border_pixels = t.roof + t.jump;
    adj.kind = t.jump == 0   ? BorderKind::kRoof
               : t.roof == 0 ? BorderKind::kJump
                             : BorderKind::kBoth;
    out.push_back(adj);
  }
  return out;
}

}  // namespace rangebrep
