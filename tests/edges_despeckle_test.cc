// Speckle: depths that fit none of their neighbours, on grids made by hand.
#include <gtest/gtest.h>

#include <stdexcept>

#include "grid_fixture.h"
#include "rangebrep/despeckle.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::Grid;

// Orthographic, one depth unit per pixel footprint: the limit is 16 units.
Camera Ortho(int w, int h) { return ::rangebrep::testing::OrthoCamera(w, h); }

int Count(const std::vector<uint8_t>& mask) {
  int n = 0;
  for (uint8_t m : mask) n += m;
  return n;
}

TEST(Despeckle, APlaneHasNoneHoweverSteep) {
  // 40 units per pixel, more than twice the limit: the median of a plane's
  // 3x3 window is its centre.
  const PointGrid grid = Grid(
      Ortho(20, 16), [](int u, int v) { return 1000.0 + 40.0 * u - 3.0 * v; });
  EXPECT_EQ(Count(FindSpeckle(grid)), 0);
}

TEST(Despeckle, AStepEdgeHasNone) {
  const PointGrid grid =
      Grid(Ortho(20, 16), [](int u, int) { return u < 9 ? 500.0 : 900.0; });
  EXPECT_EQ(Count(FindSpeckle(grid)), 0);
}

TEST(Despeckle, FindsASpikeAndARunOfThree) {
  const PointGrid grid = Grid(Ortho(20, 16), [](int u, int v) {
    const double plane = 700.0 + 2.0 * u + v;
    if (u == 4 && v == 4) return plane + 30.0;             // a spike
    if (v == 10 && u >= 10 && u <= 12) return plane - 25;  // a run of three
    if (u == 15 && v == 3) return plane + 15.0;  // within the limit: kept
    return plane;
  });
  const std::vector<uint8_t> speckle = FindSpeckle(grid);
  EXPECT_EQ(Count(speckle), 4);
  EXPECT_TRUE(speckle[grid.Index(4, 4)]);
  for (int u = 10; u <= 12; ++u) EXPECT_TRUE(speckle[grid.Index(u, 10)]);

  const PointGrid clean = WithoutSpeckle(grid, speckle);
  EXPECT_EQ(clean.CountValid(), grid.CountValid() - 4);
  EXPECT_FALSE(clean.valid[grid.Index(4, 4)]);
}

TEST(Despeckle, NeedsEnoughValidNeighbours) {
  // A spike whose neighbourhood is mostly missing is not judged.
  const PointGrid grid = Grid(Ortho(12, 12), [](int u, int v) {
    if (v == 5 && u == 5) return 900.0;
    if (v >= 4 && v <= 6 && u >= 4 && u <= 6 && u != 6) return 500.0;
    return std::nan("");
  });
  // 6 valid of 9 (the column u = 6 is missing): judged, and a spike.
  EXPECT_EQ(Count(FindSpeckle(grid)), 1);
  DespeckleOptions strict;
  strict.min_valid = 7;
  EXPECT_EQ(Count(FindSpeckle(grid, strict)), 0);
}

TEST(Despeckle, OffAndOptionChecks) {
  const PointGrid grid = Grid(Ortho(8, 8), [](int u, int v) {
    return u == 3 && v == 3 ? 900.0 : 500.0;
  });
  DespeckleOptions off;
  off.enabled = false;
  EXPECT_EQ(Count(FindSpeckle(grid, off)), 0);
  DespeckleOptions bad;
  bad.footprint_factor = 0.0;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
  bad = DespeckleOptions();
  bad.min_valid = 4;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
  EXPECT_NO_THROW(DespeckleOptions().Check());
}

}  // namespace
}  // namespace rangebrep
