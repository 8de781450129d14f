// Faces of one plane merged (issue 5): the convex cells of an arrangement
// of planes, and a solid's facets a fraction of a degree apart made one
// face, all exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "solid/face_merge.h"
#include "solid/nef_solid.h"
#include "solid/plane_cells.h"

namespace rangebrep::solid {
namespace {

// The volume of the union of the cells chosen.
FT VolumeOf(const std::vector<PlaneCell>& cells,
            const std::vector<bool>& chosen,
            const std::vector<Plane3>& planes) {
  return SoupVolume(
      UnionOfCells(FacetsOfCells(cells, planes), chosen, nullptr));
}

TEST(PlaneCells, CellsOfPlanesFillTheBoxExactly) {
  const std::array<int, 3> lo = {0, 0, 0}, hi = {4, 4, 4};
  std::vector<Plane3> planes = BoxPlanes(lo, hi);
  planes.emplace_back(1, 0, 0, -1);  // x = 1
  planes.emplace_back(0, 1, 0, -2);  // y = 2
  planes.emplace_back(1, 1, 0, -4);  // x + y = 4, through two box edges
  planes.emplace_back(1, 1, 1, -FT(13) / 3);  // cuts corners off
  const std::vector<PlaneCell> cells = CutBox(planes, lo, hi);
  FT sum = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    std::vector<bool> one(cells.size(), false);
    one[i] = true;
    const FT volume = VolumeOf(cells, one, planes);
    EXPECT_GT(volume, 0) << i;
    sum += volume;
  }
  EXPECT_EQ(sum, FT(64));
  // All of them: the box again, its faces only (each in pieces).
  std::vector<int> polygon_plane;
  const CellComplex complex = FacetsOfCells(cells, planes);
  double volumes = 0.0;
  for (double v : complex.volumes) volumes += v;
  EXPECT_NEAR(volumes, 64.0, 1e-12);
  const Soup all = UnionOfCells(complex, std::vector<bool>(cells.size(), true),
                                &polygon_plane);
  EXPECT_EQ(SoupVolume(all), FT(64));
  for (int plane : polygon_plane) EXPECT_LT(plane, 6);
  EXPECT_EQ(NefSolid::FromClosedSoup(all).Volume(), FT(64));
  // The cells with x < 1: the slab 1 x 4 x 4.
  std::vector<bool> slab;
  for (const PlaneCell& cell : cells) {
    slab.push_back(planes[6].oriented_side(InsidePoint(cell)) ==
                   CGAL::ON_NEGATIVE_SIDE);
  }
  EXPECT_EQ(VolumeOf(cells, slab, planes), FT(16));
}

// The box [0, 10]^3 with a roof for its top: two planes meeting in a ridge
// along x = 5 at height 10 + rise.
Soup BoxWithRoof(const FT& rise) {
  Soup soup;
  for (int z : {0, 10}) {
    soup.points.emplace_back(0, 0, z);
    soup.points.emplace_back(10, 0, z);
    soup.points.emplace_back(10, 10, z);
    soup.points.emplace_back(0, 10, z);
  }
  soup.points.emplace_back(5, 0, 10 + rise);   // 8
  soup.points.emplace_back(5, 10, 10 + rise);  // 9
  soup.polygons = {{0, 3, 2, 1}, {0, 1, 5, 8, 4}, {3, 7, 9, 6, 2}, {0, 4, 7, 3},
                   {1, 2, 6, 5}, {4, 8, 9, 7},    {8, 5, 6, 9}};
  return soup;
}

FaceMerge Merged(const NefSolid& solid, const FaceMergeOptions& options = {}) {
  const Soup boundary = solid.Boundary();
  return MergeFacesOnOnePlane(solid, boundary,
                              std::vector<bool>(boundary.polygons.size(), true),
                              options);
}

TEST(FaceMerge, RoofHalfADegreeFromFlatIsOneFace) {
  // Each half of the roof 0.57 degree from flat: one face seen by two views.
  const NefSolid solid = NefSolid::FromClosedSoup(BoxWithRoof(FT(1) / 20));
  const FaceMerge merge = Merged(solid);
  EXPECT_EQ(merge.parts, 1);
  EXPECT_EQ(merge.parts_kept, 0);
  ASSERT_EQ(merge.planes.size(), 1u);
  EXPECT_EQ(merge.planes[0].polygons.size(), 2u);
  // The consensus plane: level, through the roof's area centroid (z =
  // 10.025), on the 2^-20 grid of its rounded coefficients.
  const double scale = 1 << 20;
  const FT top = FT(std::round(10.025 * scale)) / FT(scale);
  EXPECT_EQ(merge.planes[0].plane, Plane3(0, 0, scale, -top * scale));
  EXPECT_EQ(merge.solid.Volume(), 100 * top);
  const Soup boundary = merge.solid.Boundary();
  EXPECT_EQ(boundary.points.size(), 8u);
  ASSERT_EQ(boundary.polygons.size(), 6u);
  for (const auto& polygon : boundary.polygons) {
    EXPECT_EQ(polygon.size(), 4u);
  }
}

TEST(FaceMerge, RoofElevenDegreesFromFlatIsTwoFaces) {
  const NefSolid solid = NefSolid::FromClosedSoup(BoxWithRoof(1));
  const FaceMerge merge = Merged(solid);
  EXPECT_EQ(merge.parts_kept, 0);
  EXPECT_TRUE(merge.planes.empty());
  EXPECT_EQ(merge.solid.Volume(), FT(1050));  // exactly the solid
  EXPECT_EQ(merge.solid.Boundary().polygons.size(), 7u);
}

TEST(FaceMerge, PartThatWouldChangeMoreThanAllowedIsLeftAsItWas) {
  const NefSolid solid = NefSolid::FromClosedSoup(BoxWithRoof(FT(1) / 20));
  FaceMergeOptions strict;
  strict.max_volume_change = 0.0;
  const FaceMerge merge = Merged(solid, strict);
  EXPECT_EQ(merge.parts_kept, 1);
  EXPECT_TRUE(merge.planes.empty());
  EXPECT_EQ(merge.solid.Volume(), solid.Volume());
  EXPECT_EQ(merge.solid.Boundary().polygons.size(), 7u);
}

// The box [0, 10]^3 with its edge at x = z = 10 cut off 0.1 deep.
Soup ChamferedBox() {
  const FT in = FT(99) / 10;
  Soup soup;
  soup.points = {{0, 0, 0},   {10, 0, 0},  {10, 10, 0},  {0, 10, 0},
                 {0, 0, 10},  {in, 0, 10}, {in, 10, 10}, {0, 10, 10},
                 {10, 0, in}, {10, 10, in}};
  soup.polygons = {{0, 3, 2, 1}, {0, 1, 8, 5, 4}, {3, 7, 6, 9, 2}, {0, 4, 7, 3},
                   {1, 2, 9, 8}, {4, 5, 6, 7},    {5, 8, 9, 6}};
  return soup;
}

// A facet no view measured (a side of a sweep) with little area is a
// sliver: its plane cuts no cells. Measured, it is a face.
TEST(FaceMerge, SmallFacetNoViewMeasuredIsLeftOut) {
  const NefSolid solid = NefSolid::FromClosedSoup(ChamferedBox());
  const Soup boundary = solid.Boundary();
  std::vector<bool> on_seen;
  for (const auto& polygon : boundary.polygons) {
    std::vector<Point3> corners;
    for (std::size_t v : polygon) corners.push_back(boundary.points[v]);
    Plane3 plane;
    ASSERT_TRUE(LoopPlane(corners, &plane));
    const auto n = plane.orthogonal_vector();
    on_seen.push_back(!(n.x() > 0 && n.z() > 0));  // not the chamfer
  }
  const FaceMerge unseen = MergeFacesOnOnePlane(solid, boundary, on_seen);
  EXPECT_EQ(unseen.parts_kept, 0);
  EXPECT_EQ(unseen.solid.Volume(), FT(1000));  // the box, corner and all
  const FaceMerge seen = MergeFacesOnOnePlane(
      solid, boundary, std::vector<bool>(boundary.polygons.size(), true));
  EXPECT_EQ(seen.solid.Volume(), solid.Volume());
  EXPECT_EQ(seen.solid.Volume(), FT(1000) - FT(1) / 20);
}

}  // namespace
}  // namespace rangebrep::solid
