// A byte of bits per pixel (which 4-neighbours exist and are valid, and what
// the pixel is), computed once per image so that loops over neighbours need
// no bounds checks and no division of the pixel index by the width, and
// helpers to test eight pixel bytes at a time.
#ifndef RANGEBREP_SEGMENT_PIXEL_BITS_H_
#define RANGEBREP_SEGMENT_PIXEL_BITS_H_

#include <cstdint>
#include <cstring>
#include <vector>

#include "rangebrep/point_grid.h"

namespace rangebrep::segment_internal {

enum PixelBit : uint8_t {
  kLeft = 1,  // the neighbour at u - 1 exists and is valid
  kRight = 2,
  kUp = 4,  // at v - 1
  kDown = 8,
  kNeighbourBits = 15,
  kUsable = 16,  // the pixel itself is valid and no jump edge
  kHole = 32,    // invalid, with at least 3 valid neighbours
  kOpen = 64,    // not set by PixelBits: free for the seeding under way
  kValid = 128,  // the pixel itself is valid
};

std::vector<uint8_t> PixelBits(const PointGrid& grid,
                               const std::vector<uint8_t>& is_jump);

// Calls visit(q) for the neighbours set in bits, in the order left, right,
// up, down (the order the growth loops have always used).
template <typename Visit>
inline void ForNeighbours(int p, int width, uint8_t bits, Visit&& visit) {
  if (bits & kLeft) visit(p - 1);
  if (bits & kRight) visit(p + 1);
  if (bits & kUp) visit(p - width);
  if (bits & kDown) visit(p + width);
}

// Each byte of a word.
constexpr uint64_t kEachByte = 0x0101010101010101;

// The eight bytes from bytes on as one word (any alignment).
inline uint64_t Load8(const uint8_t* bytes) {
  uint64_t word;
  std::memcpy(&word, bytes, sizeof(word));
  return word;
}

// The index of the lowest set bit of bits (not 0).
inline int LowestBit(uint64_t bits) {
#if defined(__GNUC__)
  return __builtin_ctzll(bits);
#else
  int bit = 0;
  while (!(bits >> bit & 1)) ++bit;
  return bit;
#endif
}

}  // namespace rangebrep::segment_internal

#endif  // RANGEBREP_SEGMENT_PIXEL_BITS_H_
