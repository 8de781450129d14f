// Regions, plane fits and adjacency on point grids made by hand.
#include "rangebrep/segment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <random>
#include <set>

#include "grid_fixture.h"
#include "segment/plane_fit.h"

namespace rangebrep {
namespace {

using segment_internal::PointMoments;

Camera Ortho(int w, int h) {
  return ::rangebrep::testing::OrthoCamera(w, h, 1.0, 0.01);
}

using ::rangebrep::testing::Grid;

Segmentation Segment(const PointGrid& g, std::vector<int> windows = {9, 5},
                     const RegionOptions& options = {}) {
  const JumpEdgeMap jumps = DetectJumpEdges(g);
  std::vector<SurfaceScale> scales;
  for (int window : windows) {
    SurfaceScale scale;
    scale.window = window;
    NormalOptions options;
    options.window = window;
    scale.normals = EstimateNormals(g, jumps, options);
    scale.roofs = DetectRoofEdges(scale.normals, jumps, window);
    scales.push_back(std::move(scale));
  }
  return SegmentRegions(g, jumps, EstimateNoiseModel(g), scales, options);
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) *
         180.0 / M_PI;
}

TEST(PointMoments, MergeAndDistancesAgreeWithDirectSums) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 50; ++i) {
    points.emplace_back(i % 7, i / 7, 100.0 + 0.25 * (i % 7) + 0.01 * (i % 3));
  }
  PointMoments all(points[0]), first(points[0]), second(points[30]);
  for (int i = 0; i < 50; ++i) {
    all.Add(points[i]);
    (i < 30 ? first : second).Add(points[i]);
  }
  first.Merge(second);
  Plane a, b;
  double rms_a, rms_b;
  ASSERT_TRUE(all.Fit(Ortho(8, 8), &a, &rms_a));
  ASSERT_TRUE(first.Fit(Ortho(8, 8), &b, &rms_b));
  EXPECT_LT(AngleDeg(a.normal_cam, b.normal_cam), 1e-9);
  EXPECT_NEAR(rms_a, rms_b, 1e-9);
  EXPECT_LT(a.normal_cam.z(), 0.0);  // faces the orthographic sensor
  double sum = 0.0;
  for (const auto& p : points) sum += std::pow(a.SignedDistance(p), 2);
  EXPECT_NEAR(all.MeanSquaredDistance(a), sum / 50, 1e-9);
  EXPECT_NEAR(all.MeanSquaredDistance(a), rms_a * rms_a, 1e-9);
}

TEST(Regions, TentGivesTwoExactPlanesCoveringEveryPixel) {
  // Z = 100 + |u - 30| * 0.8 over 60 x 40 pixels: two faces, crease at 30.
  const PointGrid g = Grid(Ortho(60, 40), [](int u, int) {
    return 100.0 + 0.8 * std::abs(u - 30.0);
  });
  const Segmentation seg = Segment(g);
  ASSERT_EQ(seg.regions.size(), 2u);
  const Eigen::Vector3d left(-0.8, 0, -1), right(0.8, 0, -1);
  for (const Region& r : seg.regions) {
    const bool is_left = r.centroid_cam.x() < 0;
    EXPECT_LT(AngleDeg(r.plane.normal_cam, is_left ? left : right), 1e-6);
    EXPECT_LT(r.rms_residual, 1e-5);  // moments in double: ~sqrt(eps)
  }
  for (int v = 0; v < 40; ++v) {
    for (int u = 0; u < 60; ++u) {
      const int label = seg.labels[v * 60 + u];
      ASSERT_GT(label, 0) << u << "," << v;
      if (u == 30) continue;  // on both planes
      const bool is_left = seg.regions[label - 1].centroid_cam.x() < 0;
      EXPECT_EQ(is_left, u < 30) << u << "," << v;
    }
  }
}

TEST(Regions, NarrowFaceIsFoundAtTheFineScale) {
  // A face 6 pixels wide in front of a plane (which it cuts in two): too
  // narrow for the 15-pixel window, found by the 5-pixel one.
  const PointGrid g = Grid(Ortho(60, 40), [](int u, int) {
    return u >= 28 && u < 34 ? 100.0 : 200.0 + 0.3 * u;
  });
  RegionOptions no_leftovers;
  no_leftovers.leftover_rms_sigmas = 0.0;
  const Segmentation only_coarse = Segment(g, {15}, no_leftovers);
  const Segmentation both = Segment(g, {15, 5}, no_leftovers);
  EXPECT_EQ(only_coarse.regions.size(), 2u);
  EXPECT_EQ(only_coarse.labels[20 * 60 + 30], 0);
  ASSERT_EQ(both.regions.size(), 3u);
  const int narrow = both.labels[20 * 60 + 30];
  ASSERT_GT(narrow, 0);
  EXPECT_EQ(both.regions[narrow - 1].pixel_count, 6 * 40);
}

TEST(Regions, LeftoversThatOnePlaneFitsBecomeARegion) {
  // The same narrow face, with only the coarse scale: no seed, but the
  // leftover pixels lie on one plane.
  const PointGrid g = Grid(Ortho(60, 40), [](int u, int) {
    return u >= 28 && u < 34 ? 100.0 : 200.0 + 0.3 * u;
  });
  const Segmentation seg = Segment(g, {15});
  ASSERT_EQ(seg.regions.size(), 3u);
  const int narrow = seg.labels[20 * 60 + 30];
  ASSERT_GT(narrow, 0);
  EXPECT_EQ(seg.regions[narrow - 1].pixel_count, 6 * 40);
  EXPECT_NEAR(seg.regions[narrow - 1].plane.d, 100.0, 1e-6);
}

TEST(Regions, OnePlaneCutByNoDataBecomesOneRegionPerPiece) {
  // A plane with a no-data column through it: two pieces, not adjacent.
  const PointGrid g = Grid(Ortho(60, 30), [](int u, int v) {
    return u >= 29 && u <= 31 ? NAN : 300.0 + 0.2 * u - 0.1 * v;
  });
  const Segmentation seg = Segment(g);
  EXPECT_EQ(seg.regions.size(), 2u);
}

TEST(Regions, SmallRegionsAreDropped) {
  RegionOptions options;
  options.min_region_pixels = 1000;  // more than the narrow face has
  const PointGrid g = Grid(Ortho(60, 40), [](int u, int) {
    return u >= 28 && u < 34 ? 100.0 : 200.0 + 0.3 * u;
  });
  const JumpEdgeMap jumps = DetectJumpEdges(g);
  SurfaceScale scale;
  scale.window = 5;
  NormalOptions normal_options;
  normal_options.window = 5;
  scale.normals = EstimateNormals(g, jumps, normal_options);
  scale.roofs = DetectRoofEdges(scale.normals, jumps, 5);
  const Segmentation seg =
      SegmentRegions(g, jumps, EstimateNoiseModel(g), {scale}, options);
  ASSERT_EQ(seg.regions.size(), 2u);  // the far plane's two sides
  EXPECT_EQ(seg.labels[20 * 60 + 30], 0);
}

TEST(Adjacency, RoofAndJumpBordersAreTold) {
  // Tent faces meet at a roof; a far plane beyond column 50 is behind a jump.
  const PointGrid g = Grid(Ortho(70, 30), [](int u, int) {
    return u >= 50 ? 400.0 : 100.0 + 0.8 * std::abs(u - 25.0);
  });
  const Segmentation seg = Segment(g);
  ASSERT_EQ(seg.regions.size(), 3u);
  const std::vector<RegionAdjacency> adjacency =
      FindAdjacency(g, DetectJumpEdges(g), seg);
  const int a = seg.labels[15 * 70 + 5], b = seg.labels[15 * 70 + 40],
            c = seg.labels[15 * 70 + 60];
  std::set<std::pair<int, int>> roofs, jumps;
  for (const RegionAdjacency& adj : adjacency) {
    (adj.kind == BorderKind::kRoof ? roofs : jumps)
        .insert({adj.label_a, adj.label_b});
    if (adj.kind == BorderKind::kRoof) EXPECT_GE(adj.border_pixels, 30);
  }
  EXPECT_EQ(roofs,
            (std::set<std::pair<int, int>>{{std::min(a, b), std::max(a, b)}}));
  EXPECT_EQ(jumps,
            (std::set<std::pair<int, int>>{{std::min(b, c), std::max(b, c)}}));
}

TEST(FillSpeckle, RunsInsideARegionJoinIt) {
  // Two regions side by side on 12 x 6; speckle: a run of three inside
  // region 1, a pixel on the border (3 of region 1, 5 of region 2 around
  // it), and one in a corner of no data that stays out (a labelled
  // neighbour: fewer than half).
  Segmentation seg;
  seg.width = 12;
  seg.height = 6;
  seg.labels.assign(12 * 6, 0);
  for (int v = 0; v < 6; ++v) {
    for (int u = 0; u < 12; ++u) seg.labels[v * 12 + u] = u < 6 ? 1 : 2;
  }
  seg.regions.resize(2);
  std::vector<uint8_t> speckle(12 * 6, 0);
  for (int u = 1; u <= 3; ++u) {
    speckle[2 * 12 + u] = 1;
    seg.labels[2 * 12 + u] = 0;
  }
  speckle[4 * 12 + 6] = 1;
  seg.labels[4 * 12 + 6] = 0;
  for (int i : {0, 1, 12, 13}) {  // the corner: no data but the speckle
    seg.labels[i] = 0;
  }
  speckle[0] = 1;
  FillSpeckle(speckle, 3, &seg);
  for (int u = 1; u <= 3; ++u) EXPECT_EQ(seg.labels[2 * 12 + u], 1) << u;
  EXPECT_EQ(seg.labels[4 * 12 + 6], 2);
  EXPECT_EQ(seg.labels[0], 0);  // only 1 labelled neighbour of 3
  EXPECT_EQ(seg.regions[0].pixel_count, 3);
  EXPECT_EQ(seg.regions[1].pixel_count, 1);
  // No passes, no change.
  Segmentation none = seg;
  none.labels[2 * 12 + 1] = 0;
  FillSpeckle(speckle, 0, &none);
  EXPECT_EQ(none.labels[2 * 12 + 1], 0);
}

TEST(RefitRegionPlanes, FitsTheWholeRegionAndLeavesOutFarPoints) {
  // A 20 x 4 strip on the plane z = 2 + 0.1 u, its region's plane tilted
  // (as a fit to a few pixels of a thin face's core can be), with one pixel
  // far off the plane: the refit takes the strip's plane and leaves the far
  // pixel out.
  const PointGrid g = Grid(Ortho(20, 4), [](int u, int v) {
    return u == 7 && v == 2 ? 50.0 : 2.0 + 0.1 * u;
  });
  Segmentation seg;
  seg.width = 20;
  seg.height = 4;
  seg.labels.assign(20 * 4, 1);
  Region region;
  region.label = 1;
  region.pixel_count = 80;
  region.centroid_cam = g.point_cam[g.Index(10, 1)];
  region.plane.normal_cam = Eigen::Vector3d(-0.1, 0.01, 1.0).normalized();
  region.plane.d = -region.plane.normal_cam.dot(region.centroid_cam);
  region.rms_residual = 0.05;
  seg.regions = {region};
  RefitRegionPlanes(g, 2.0, 0.01, &seg);
  const Region& refit = seg.regions[0];
  EXPECT_EQ(refit.fit_count, 79);
  // Facing the sensor: the normal points along -z.
  EXPECT_LT(AngleDeg(refit.plane.normal_cam, Eigen::Vector3d(0.1, 0.0, -1.0)),
            1e-6);
  EXPECT_LT(refit.rms_residual, 1e-6);  // the square root of a rounding
  EXPECT_LT(std::abs(refit.plane.SignedDistance(g.point_cam[g.Index(3, 3)])),
            1e-9);
  EXPECT_THROW(RefitRegionPlanes(g, 0.0, 0.01, &seg), std::invalid_argument);
}

// One region over the whole grid, with the given plane normal through the
// point at (40, 30).
Segmentation OneRegion(const PointGrid& g, const Eigen::Vector3d& normal) {
  Segmentation seg;
  seg.width = g.width;
  seg.height = g.height;
  seg.labels.assign(g.width * g.height, 1);
  Region region;
  region.label = 1;
  region.pixel_count = g.width * g.height;
  region.centroid_cam = g.point_cam[g.Index(40, 30)];
  region.plane.normal_cam = normal.normalized();
  region.plane.d = -region.plane.normal_cam.dot(region.centroid_cam);
  seg.regions = {region};
  return seg;
}

// The pixels not labelled 1 left of column split_u and 2 from it on.
int OffTheirSide(const Segmentation& seg, const PointGrid& g, int split_u) {
  int wrong = 0;
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      wrong += seg.labels[g.Index(u, v)] != (u < split_u ? 1 : 2);
    }
  }
  return wrong;
}

// A region over two faces 6 degrees apart (a crease no roof edge finds
// under noise): split in two along the crease, each part with its face's
// plane. One noisy plane alone stays whole.
TEST(SplitCreasedRegions, SplitsAShallowCreaseAndNotNoise) {
  const double slope_a = 0.2;
  const double slope_b = std::tan(std::atan(slope_a) + 6.0 * M_PI / 180.0);
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 0.15);
  auto make = [&](bool creased) {
    return Grid(Ortho(80, 60), [&](int u, int) {
      const double z = creased && u >= 50
                           ? 100.0 + 50 * slope_a + (u - 50) * slope_b
                           : 100.0 + u * slope_a;
      return z + noise(random);
    });
  };
  NormalOptions normal_options;
  normal_options.window = 7;
  for (bool creased : {true, false}) {
    const PointGrid g = make(creased);
    SurfaceScale scale;
    scale.window = normal_options.window;
    scale.normals = EstimateNormals(g, DetectJumpEdges(g), normal_options);
    Segmentation seg = OneRegion(g, Eigen::Vector3d(-0.2, 0, 1));
    const int splits = SplitCreasedRegions(g, {scale}, EstimateNoiseModel(g),
                                           CreaseSplitOptions(), &seg);
    if (!creased) {
      EXPECT_EQ(splits, 0);
      EXPECT_EQ(seg.regions.size(), 1u);
      continue;
    }
    ASSERT_EQ(splits, 1);
    ASSERT_EQ(seg.regions.size(), 2u);
    // Numbered in scan order: the left face first; nearly every pixel on
    // its own face's side of the crease.
    const int wrong = OffTheirSide(seg, g, 50);
    EXPECT_LT(wrong, g.height * 3) << wrong;
    EXPECT_EQ(seg.regions[0].pixel_count + seg.regions[1].pixel_count,
              g.width * g.height);
    EXPECT_LT(AngleDeg(seg.regions[0].plane.normal_cam,
                       Eigen::Vector3d(slope_a, 0, -1).normalized()),
              0.5);
    EXPECT_LT(AngleDeg(seg.regions[1].plane.normal_cam,
                       Eigen::Vector3d(slope_b, 0, -1).normalized()),
              0.5);
  }
  CreaseSplitOptions bad;
  bad.max_outlier_share = 2;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
  bad = CreaseSplitOptions();
  bad.max_parts = 5;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
}

// Two faces 20 degrees apart in one region, with a few stray normals (as
// along an edge) turned 60 degrees the other way: the split is seeded from
// the normals' principal axis, not from the farthest normal (which seeded
// a part with the strays alone and left the region whole).
TEST(SplitCreasedRegions, StrayNormalsDoNotSeedAPart) {
  const double slope_a = 0.2;
  const double slope_b = std::tan(std::atan(slope_a) + 20.0 * M_PI / 180.0);
  std::mt19937 random(11);
  std::normal_distribution<double> noise(0.0, 0.15);
  const PointGrid g = Grid(Ortho(80, 60), [&](int u, int) {
    const double z = u >= 40 ? 100.0 + 40 * slope_a + (u - 40) * slope_b
                             : 100.0 + u * slope_a;
    return z + noise(random);
  });
  NormalOptions normal_options;
  normal_options.window = 7;
  SurfaceScale scale;
  scale.window = normal_options.window;
  scale.normals = EstimateNormals(g, DetectJumpEdges(g), normal_options);
  NormalMap& normals = scale.normals;
  const Eigen::Vector3f face_a = Eigen::Vector3f(slope_a, 0, -1).normalized();
  const Eigen::Vector3f stray =
      Eigen::AngleAxisf(60.0f * static_cast<float>(M_PI) / 180.0f,
                        Eigen::Vector3f::UnitX()) *
      face_a;
  for (int v = 28; v < 30; ++v) {
    for (int u = 10; u < 15; ++u) {
      normals.normal_cam[g.Index(u, v)] = stray;
      normals.has_normal[g.Index(u, v)] = 1;
    }
  }
  Segmentation seg = OneRegion(g, Eigen::Vector3d(-0.3, 0, 1));
  ASSERT_EQ(SplitCreasedRegions(g, {scale}, EstimateNoiseModel(g),
                                CreaseSplitOptions(), &seg),
            1);
  ASSERT_EQ(seg.regions.size(), 2u);
  const int wrong = OffTheirSide(seg, g, 40);
  EXPECT_LT(wrong, g.height * 2) << wrong;
  EXPECT_LT(AngleDeg(seg.regions[1].plane.normal_cam,
                     Eigen::Vector3d(slope_b, 0, -1).normalized()),
            0.5);
}

// Two faces 20 degrees apart in one region, with a patch of scanner
// garbage (depths 3 units off at random, 6 % of the pixels) on one of them:
// no plane explains the patch, so it is no hidden face and does not stop
// the split into the two faces.
TEST(SplitCreasedRegions, OutliersNoPlaneExplainsDoNotBlockASplit) {
  const double slope_a = 0.2;
  const double slope_b = std::tan(std::atan(slope_a) + 20.0 * M_PI / 180.0);
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0.0, 0.15);
  std::uniform_real_distribution<double> garbage(-3.0, 3.0);
  const PointGrid g = Grid(Ortho(80, 60), [&](int u, int v) {
    const double z = u >= 40 ? 100.0 + 40 * slope_a + (u - 40) * slope_b
                             : 100.0 + u * slope_a;
    const bool patch = u >= 50 && u < 67 && v >= 20 && v < 37;
    return z + (patch ? garbage(random) : noise(random));
  });
  NormalOptions normal_options;
  normal_options.window = 7;
  SurfaceScale scale;
  scale.window = normal_options.window;
  scale.normals = EstimateNormals(g, DetectJumpEdges(g), normal_options);
  Segmentation seg = OneRegion(g, Eigen::Vector3d(-0.3, 0, 1));
  ASSERT_EQ(SplitCreasedRegions(g, {scale}, EstimateNoiseModel(g),
                                CreaseSplitOptions(), &seg),
            1);
  ASSERT_EQ(seg.regions.size(), 2u);
  EXPECT_LT(OffTheirSide(seg, g, 40), g.height * 2 + 17 * 17);
  EXPECT_LT(AngleDeg(seg.regions[0].plane.normal_cam,
                     Eigen::Vector3d(slope_a, 0, -1).normalized()),
            0.5);
  EXPECT_LT(AngleDeg(seg.regions[1].plane.normal_cam,
                     Eigen::Vector3d(slope_b, 0, -1).normalized()),
            1.0);
}

// Two faces a few degrees apart, their border a straight line: the smaller
// region's plane, moved so that the planes meet 3 pixels off the border, is
// turned back onto the plane its points lie on, through the larger's line
// under the border. Planes 30 degrees apart are left as they are.
TEST(AlignCreasePlanes, TurnsTheSmallerPlaneToMeetOnTheBorder) {
  for (const double crease_deg : {5.0, 30.0}) {
    const double slope_a = 0.2;
    const double slope_b =
        std::tan(std::atan(slope_a) + crease_deg * M_PI / 180.0);
    const double border_u = 49.5;  // between the columns 49 and 50
    const PointGrid g = Grid(Ortho(80, 60), [&](int u, int) {
      return u < 50 ? 100.0 + u * slope_a
                    : 100.0 + border_u * slope_a + (u - border_u) * slope_b;
    });
    Segmentation seg;
    seg.width = g.width;
    seg.height = g.height;
    seg.labels.resize(g.width * g.height);
    for (int v = 0; v < g.height; ++v) {
      for (int u = 0; u < g.width; ++u)
        seg.labels[g.Index(u, v)] = u < 50 ? 1 : 2;
    }
    auto plane_of = [&](double slope, int u0) {
      Region r;
      const Eigen::Vector3d on = g.point_cam[g.Index(u0, 30)];
      r.plane.normal_cam = Eigen::Vector3d(slope, 0, -1).normalized();
      r.plane.d = -r.plane.normal_cam.dot(on);
      r.centroid_cam = on;
      return r;
    };
    Region a = plane_of(slope_a, 20), b = plane_of(slope_b, 65);
    a.label = 1, a.pixel_count = 50 * 60;
    b.label = 2, b.pixel_count = 30 * 60;
    const Plane true_b = b.plane;
    // Shifted so far along its normal that the planes meet 3 px off.
    const double shift =
        3.0 * (slope_b - slope_a) / Eigen::Vector2d(slope_b, 1).norm();
    b.plane.d += shift;
    seg.regions = {a, b};
    const std::vector<RegionAdjacency> adjacency = {
        {1, 2, BorderKind::kRoof, 60}};
    CreasePlaneOptions options;
    const int moved = AlignCreasePlanes(g, adjacency, 0.05, options, &seg);
    if (crease_deg > options.max_angle_deg) {
      EXPECT_EQ(moved, 0);
      EXPECT_EQ(seg.regions[1].plane.d, true_b.d + shift);
      continue;
    }
    ASSERT_EQ(moved, 1);
    EXPECT_EQ(seg.regions[0].plane.d, a.plane.d);  // the larger stays
    EXPECT_LT((seg.regions[1].plane.normal_cam - true_b.normal_cam).norm(),
              1e-9);
    EXPECT_NEAR(seg.regions[1].plane.d, true_b.d, 1e-9);
  }
  CreasePlaneOptions bad;
  bad.max_angle_deg = 0;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
}

TEST(RegionOptions, CheckRefusesNonsense) {
  RegionOptions options;
  options.merge_rms_factor = 0.5;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = RegionOptions();
  options.angle_deg = 95;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = RegionOptions();
  options.merge_peer_share = -1;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = RegionOptions();
  options.fill_passes = -1;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = RegionOptions();
  options.leftover_rms_sigmas = std::nan("");
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = RegionOptions();
  options.border_passes = -1;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = RegionOptions();
  options.grow_max_rough_sigmas = 0.5;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  EXPECT_NO_THROW(RegionOptions().Check());
}

}  // namespace
}  // namespace rangebrep

namespace rangebrep {
namespace {

// Three regions on one noisy plane: a large one, a 4 x 4 speck and a strip
// a pixel wide. The speck's and the strip's normals the noise leaves
// uncertain (the strip's across it): they are left unlabelled, the large
// one kept and numbered 1.
TEST(DropMeaninglessRegions, LeavesFragmentsUnlabelled) {
  std::mt19937 random(13);
  std::normal_distribution<double> noise(0.0, 0.3);
  const PointGrid g = Grid(Ortho(80, 60), [&](int u, int v) {
    return 100.0 + 0.1 * u + 0.05 * v + noise(random);
  });
  Segmentation seg;
  seg.width = g.width;
  seg.height = g.height;
  seg.labels.assign(g.width * g.height, 0);
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      int& l = seg.labels[g.Index(u, v)];
      if (u >= 70 && v < 4 && u < 74) {
        l = 1;  // the speck
      } else if (u == 78) {
        l = 3;  // the strip
      } else if (u < 60) {
        l = 2;
      }
    }
  }
  for (int l = 1; l <= 3; ++l) {
    Region region;
    region.label = l;
    region.plane.normal_cam = Eigen::Vector3d(-0.1, -0.05, 1).normalized();
    region.centroid_cam = g.point_cam[g.Index(l == 2 ? 30 : 72, 2)];
    region.plane.d = -region.plane.normal_cam.dot(region.centroid_cam);
    seg.regions.push_back(region);
  }
  NoiseModel model;
  model.sigma_depth = 0.3;
  EXPECT_EQ(DropMeaninglessRegions(g, model, 0.0, &seg), 0);
  EXPECT_EQ(DropMeaninglessRegions(g, model, 1.2, &seg), 2);
  ASSERT_EQ(seg.regions.size(), 1u);
  EXPECT_EQ(seg.regions[0].label, 1);
  int labelled = 0;
  for (int l : seg.labels) {
    EXPECT_TRUE(l == 0 || l == 1);
    labelled += l == 1;
  }
  EXPECT_EQ(labelled, 60 * 60);
  EXPECT_THROW(DropMeaninglessRegions(g, model, -1.0, &seg),
               std::invalid_argument);
}

// Two 24 x 24 patches at the same noise, one planar and one a bump a few
// noise sigmas high (clutter, a curved object): the white-noise error of
// their normals is the same, but the bump's own scatter about its plane
// leaves its normal uncertain, so it goes and the planar patch stays.
TEST(DropMeaninglessRegions, DropsWhatNoPlaneExplains) {
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 0.25);
  const PointGrid g = Grid(Ortho(60, 30), [&](int u, int v) {
    double z = 100.0 + noise(random);
    if (u >= 30) {
      const double x = (u - 42) / 12.0, y = (v - 15) / 12.0;
      z += 30.0 * std::cos(1.5 * x) * std::cos(1.5 * y);
    }
    return z;
  });
  Segmentation seg;
  seg.width = g.width;
  seg.height = g.height;
  seg.labels.assign(g.width * g.height, 0);
  for (int v = 3; v < 27; ++v) {
    for (int u = 3; u < 27; ++u) seg.labels[g.Index(u, v)] = 1;
    for (int u = 30; u < 54; ++u) seg.labels[g.Index(u, v)] = 2;
  }
  for (int l = 1; l <= 2; ++l) {
    // Each its best plane (z = its mean depth, by symmetry).
    Region region;
    region.label = l;
    for (size_t i = 0; i < seg.labels.size(); ++i) {
      if (seg.labels[i] == l) region.centroid_cam += g.point_cam[i] / 576.0;
    }
    region.plane.d = -region.plane.normal_cam.dot(region.centroid_cam);
    seg.regions.push_back(region);
  }
  NoiseModel model;
  model.sigma_depth = 0.25;
  EXPECT_EQ(DropMeaninglessRegions(g, model, 1.2, &seg), 1);
  ASSERT_EQ(seg.regions.size(), 1u);
  EXPECT_EQ(seg.labels[g.Index(10, 10)], 1);
  EXPECT_EQ(seg.labels[g.Index(42, 15)], 0);
}

}  // namespace
}  // namespace rangebrep
