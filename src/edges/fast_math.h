// Arithmetic and scans the edge stage's hot loops share: plain operations
// only, so rows of it vectorise and give the same bits on every machine.
#ifndef RANGEBREP_EDGES_FAST_MATH_H_
#define RANGEBREP_EDGES_FAST_MATH_H_

#include <cstdint>
#include <cstring>

namespace rangebrep::edges_internal {

// 1 / sqrt(x) for a normal x > 0 (and x * InverseSqrt(x) = 0 for x = 0) to a
// few ulps: a bit-pattern estimate and three Newton steps. Plain arithmetic, so
// loops of it vectorise (sqrt and division do not, and are slow) and it is the
// same on every machine.
inline double InverseSqrt(double x) {
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  bits = 0x5fe6eb50c7b537a9ull - (bits >> 1);
  double y;
  std::memcpy(&y, &bits, sizeof y);
  const double half = 0.5 * x;
  y *= 1.5 - half * y * y;
  y *= 1.5 - half * y * y;
  y *= 1.5 - half * y * y;
  return y;
}

// The first u in [from, to) with flag[u] != 0, else to; eight at a time
// over runs of 0.
inline int NextSet(const uint8_t* flag, int from, int to) {
  int u = from;
  for (; u < to && (u & 7) != 0; ++u) {
    if (flag[u]) return u;
  }
  for (; u + 8 <= to; u += 8) {
    uint64_t word;
    std::memcpy(&word, flag + u, sizeof word);
    if (word != 0) break;
  }
  for (; u < to; ++u) {
    if (flag[u]) return u;
  }
  return to;
}

}  // namespace rangebrep::edges_internal

#endif  // RANGEBREP_EDGES_FAST_MATH_H_
