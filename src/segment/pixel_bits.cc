#include "segment/pixel_bits.h"

namespace rangebrep::segment_internal {
namespace {

uint8_t BitsAt(const uint8_t* row, const uint8_t* up, const uint8_t* down,
               const uint8_t* jump, int u, int w) {
  uint8_t bits = 0;
  if (u > 0 && row[u - 1]) bits |= kLeft;
  if (u + 1 < w && row[u + 1]) bits |= kRight;
  if (up[u]) bits |= kUp;
  if (down[u]) bits |= kDown;
  if (row[u] && !jump[u]) bits |= kUsable;
  const int valid_neighbours = ((bits & kLeft) != 0) + ((bits & kRight) != 0) +
                               ((bits & kUp) != 0) + ((bits & kDown) != 0);
  if (!row[u] && valid_neighbours >= 3) bits |= kHole;
  if (row[u]) bits |= kValid;
  return bits;
}

}  // namespace

std::vector<uint8_t> PixelBits(const PointGrid& grid,
                               const std::vector<uint8_t>& is_jump) {
  const int w = grid.width, h = grid.height;
  std::vector<uint8_t> bits(static_cast<size_t>(w) * h);
  if (w <= 0) return bits;
  const std::vector<uint8_t> none(w, 0);  // the rows beyond the image
  for (int v = 0; v < h; ++v) {
    const size_t start = static_cast<size_t>(v) * w;
    const uint8_t* row = grid.valid.data() + start;
    const uint8_t* up = v > 0 ? row - w : none.data();
    const uint8_t* down = v + 1 < h ? row + w : none.data();
    const uint8_t* jump = is_jump.data() + start;
    uint8_t* out = bits.data() + start;
    out[0] = BitsAt(row, up, down, jump, 0, w);
    // Branch-free in the interior, so that the compiler vectorises it.
    for (int u = 1; u + 1 < w; ++u) {
      const int left = row[u - 1] != 0, right = row[u + 1] != 0;
      const int above = up[u] != 0, below = down[u] != 0;
      const int hole = (row[u] == 0) & (left + right + above + below >= 3);
      out[u] = static_cast<uint8_t>(left * kLeft | right * kRight |
                                    above * kUp | below * kDown |
                                    ((row[u] != 0) & (jump[u] == 0)) * kUsable |
                                    hole * kHole | (row[u] != 0) * kValid);
    }
    if (w > 1) out[w - 1] = BitsAt(row, up, down, jump, w - 1, w);
  }
  return bits;
}

}  // namespace rangebrep::segment_internal
