// Where a surface ends at missing data (background, shadow): jump pixels
// for the Hough transform, so a face seen against nothing gets boundary
// lines as one seen against a far surface does (thesis 3.2.1 has a
// background everywhere; a scanner's "no data" is the far side of a jump).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "edges/fast_math.h"
#include "rangebrep/edges.h"

namespace rangebrep {

void DataBorderOptions::Check() const {
  if (min_gap_pixels < 1) {
    throw std::invalid_argument("data border: min_gap_pixels must be >= 1");
  }
}

namespace {

// The first u in [from, to) with row[u] == 0, else to; eight at a time over
// runs with none (a word has a zero byte where (x - 1s) & ~x & 0x80s != 0).
int NextZero(const uint8_t* row, int from, int to) {
  constexpr uint64_t kOnes = 0x0101010101010101ull;
  int u = from;
  for (; u + 8 <= to; u += 8) {
    uint64_t x;
    std::memcpy(&x, row + u, sizeof x);
    if ((x - kOnes) & ~x & (kOnes * 0x80)) break;
  }
  while (u < to && row[u] != 0) ++u;
  return u;
}

}  // namespace

std::vector<uint8_t> FindDataBorder(const PointGrid& grid,
                                    const DataBorderOptions& options) {
  options.Check();
  const int w = grid.width, h = grid.height;
  const uint8_t* valid = grid.valid.data();
  // Gaps: 4-connected sets of missing pixels at least min_gap_pixels large
  // (dropped pixels and speckle are smaller), as runs along the rows joined
  // by union-find where they overlap the row above: a few operations per
  // run instead of a queue push per pixel.
  struct Run {
    int start, end;  // [start, end) in the row's pixels
    int row;
  };
  std::vector<Run> runs;
  std::vector<int> parent;
  auto find = [&](int r) {
    while (parent[r] != r) r = parent[r] = parent[parent[r]];
    return r;
  };
  int above_begin = 0, above_end = 0;  // the previous row's runs
  for (int v = 0; v < h; ++v) {
    const uint8_t* row = valid + static_cast<size_t>(v) * w;
    const int row_begin = static_cast<int>(runs.size());
    int a = above_begin;
    for (int u = NextZero(row, 0, w); u < w; u = NextZero(row, u, w)) {
      const int start = u;
      u = edges_internal::NextSet(row, u, w);
      const int r = static_cast<int>(runs.size());
      runs.push_back({start, u, v});
      parent.push_back(r);
      // Runs of the row above that share a column with [start, u).
      while (a < above_end && runs[a].end <= start) ++a;
      for (int b = a; b < above_end && runs[b].start < u; ++b) {
        const int x = find(b), y = find(r);
        if (x != y) parent[std::max(x, y)] = std::min(x, y);
      }
    }
    above_begin = row_begin;
    above_end = static_cast<int>(runs.size());
  }
  std::vector<int> size(runs.size(), 0);
  for (size_t r = 0; r < runs.size(); ++r) {
    size[find(static_cast<int>(r))] += runs[r].end - runs[r].start;
  }
  // The gap mask with a margin of one pixel of no gap all round, so the
  // neighbour test below needs no bounds checks.
  const int gw = w + 2;
  std::vector<uint8_t> gap(static_cast<size_t>(gw) * (h + 2), 0);
  for (size_t r = 0; r < runs.size(); ++r) {
    if (size[find(static_cast<int>(r))] < options.min_gap_pixels) continue;
    uint8_t* g = gap.data() + static_cast<size_t>(runs[r].row + 1) * gw + 1;
    std::fill(g + runs[r].start, g + runs[r].end, uint8_t{1});
  }
  std::vector<uint8_t> border(static_cast<size_t>(w) * h, 0);
  for (int v = 0; v < h; ++v) {
    const uint8_t* g = gap.data() + static_cast<size_t>(v + 1) * gw + 1;
    const uint8_t* ok = valid + static_cast<size_t>(v) * w;
    uint8_t* out = border.data() + static_cast<size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      out[u] =
          (ok[u] != 0) & ((g[u - 1] | g[u + 1] | g[u - gw] | g[u + gw]) != 0);
    }
  }
  return border;
}

JumpEdgeMap WithDataBorder(const JumpEdgeMap& jumps, const PointGrid& grid,
                           const std::vector<uint8_t>& border) {
  if (jumps.width != grid.width || jumps.height != grid.height ||
      border.size() != grid.valid.size()) {
    throw std::invalid_argument("data border: map and grid sizes differ");
  }
  const int w = grid.width, h = grid.height;
  if (w == 0 || h == 0) return jumps;
  // The direction across the border from a 5x5 box sum of the missing-data
  // mask, then Sobel: a 3x3 Sobel of a binary mask gives few directions,
  // and the Hough voting trusts them to 10 degrees. The mask is read with
  // coordinates clamped to the image: padded here by the 3 pixels the
  // Sobel of the box reaches, edge pixels repeated.
  constexpr int kPad = 3;
  const int mw = w + 2 * kPad;
  std::vector<uint8_t> missing(static_cast<size_t>(mw) * (h + 2 * kPad));
  for (int v = -kPad; v < h + kPad; ++v) {
    const int sv = std::min(std::max(v, 0), h - 1);
    const uint8_t* in = grid.valid.data() + static_cast<size_t>(sv) * w;
    uint8_t* m = missing.data() + static_cast<size_t>(v + kPad) * mw + kPad;
    for (int u = -kPad; u < 0; ++u) m[u] = in[0] ? 0 : 1;
    for (int u = 0; u < w; ++u) m[u] = in[u] ? 0 : 1;
    for (int u = w; u < w + kPad; ++u) m[u] = in[w - 1] ? 0 : 1;
  }
  JumpEdgeMap out = jumps;
  for (int v = 0; v < h; ++v) {
    const uint8_t* border_row = border.data() + static_cast<size_t>(v) * w;
    for (int u = edges_internal::NextSet(border_row, 0, w); u < w;
         u = edges_internal::NextSet(border_row, u + 1, w)) {
      const int i = v * w + u;
      if (out.is_jump[i]) continue;
      // row[r][c]: the 5-wide sum of row v - 3 + r centred at u - 1 + c;
      // box(u - 1 + c, v - 1 + k) = rows k to k + 4 of column c.
      int row[7][3];
      for (int r = 0; r < 7; ++r) {
        const uint8_t* m =
            missing.data() + static_cast<size_t>(v + r) * mw + u;  // u - 3
        const int mid = m[2] + m[3] + m[4];
        row[r][0] = m[0] + m[1] + mid;
        row[r][1] = m[1] + mid + m[5];
        row[r][2] = mid + m[5] + m[6];
      }
      int box[3][3];  // [k][c]: at (u - 1 + c, v - 1 + k)
      for (int c = 0; c < 3; ++c) {
        const int mid = row[2][c] + row[3][c] + row[4][c];
        box[0][c] = row[0][c] + row[1][c] + mid;
        box[1][c] = row[1][c] + mid + row[5][c];
        box[2][c] = mid + row[5][c] + row[6][c];
      }
      const double gu = (box[0][2] + 2 * box[1][2] + box[2][2]) -
                        (box[0][0] + 2 * box[1][0] + box[2][0]);
      const double gv = (box[2][0] + 2 * box[2][1] + box[2][2]) -
                        (box[0][0] + 2 * box[0][1] + box[0][2]);
      if (gu == 0 && gv == 0) continue;
      out.is_jump[i] = 1;
      out.direction[i] = static_cast<float>(std::atan2(gv, gu));  // to the gap
    }
  }
  return out;
}

}  // namespace rangebrep
