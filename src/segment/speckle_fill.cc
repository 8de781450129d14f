// Speckle pixels (FindSpeckle) back into the regions around them.
#include <array>
#include <cstdint>
#include <cstring>
#include <utility>

#include "rangebrep/segment.h"

namespace rangebrep {

void FillSpeckle(const std::vector<uint8_t>& speckle, int passes,
                 Segmentation* segmentation) {
  const int w = segmentation->width, h = segmentation->height;
  std::vector<int>& labels = segmentation->labels;
  std::vector<int> open;  // speckle pixels still unlabelled
  const int n = w * h;
  for (int i = 0; i < n; ++i) {
    // Eight at a time: speckle is rare.
    if ((i & 7) == 0 && i + 8 <= n) {
      uint64_t word;
      std::memcpy(&word, &speckle[i], sizeof word);
      if (word == 0) {
        i += 7;
        continue;
      }
    }
    if (speckle[i] && labels[i] == 0) open.push_back(i);
  }
  std::vector<std::pair<int, int>> joins;
  for (int pass = 0; pass < passes && !open.empty(); ++pass) {
    joins.clear();
    size_t kept = 0;
    for (int i : open) {
      const int u = i % w, v = i / w;
      // The labels among the 8 neighbours, with how many carry each.
      std::array<std::pair<int, int>, 8> votes{};
      int distinct = 0;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          if ((du == 0 && dv == 0) || u + du < 0 || u + du >= w || v + dv < 0 ||
              v + dv >= h) {
            continue;
          }
          const int l = labels[i + dv * w + du];
          if (l == 0) continue;
          int k = 0;
          while (k < distinct && votes[k].first != l) ++k;
          if (k == distinct) votes[distinct++] = {l, 0};
          ++votes[k].second;
        }
      }
      // At least half the neighbourhood agrees: a mixed pixel at a jump,
      // between two faces, has fewer of either and stays out.
      int best = 0, best_votes = 3;
      for (int k = 0; k < distinct; ++k) {
        if (votes[k].second > best_votes) {
          best = votes[k].first, best_votes = votes[k].second;
        }
      }
      if (best > 0) {
        joins.push_back({i, best});
      } else {
        open[kept++] = i;
      }
    }
    open.resize(kept);
    // A pass's joins all at once: the result does not depend on the order
    // the pixels are visited in.
    for (const auto& [i, l] : joins) {
      labels[i] = l;
      ++segmentation->regions[l - 1].pixel_count;
    }
  }
}

}  // namespace rangebrep
