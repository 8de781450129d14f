// Shapes of the synth stage: hulls with merged faces, prisms, extrusions with
// holes, polyhedron checks and the bridged mesh.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "rangebrep/render.h"
#include "rangebrep/synth.h"

namespace rangebrep {
namespace {

std::vector<Eigen::Vector3d> CubePoints() {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 8; ++i) {
    p.emplace_back(i & 1 ? 10 : -10, i & 2 ? 10 : -10, i & 4 ? 10 : -10);
  }
  return p;
}

TEST(SynthShapes, HullOfCubeCornersHasSixQuads) {
  const Polyhedron hull = MakeConvexHull(CubePoints());
  EXPECT_EQ(hull.vertices.size(), 8u);
  ASSERT_EQ(hull.faces.size(), 6u);
  for (const PolyFace& f : hull.faces) EXPECT_EQ(f.outer.size(), 4u);
  EXPECT_NO_THROW(CheckPolyhedron(hull));
  // Outward: every face's plane has the centre on its inner side.
  for (size_t f = 0; f < hull.faces.size(); ++f) {
    EXPECT_NEAR(FacePlane(hull, static_cast<int>(f)).w(), -10.0, 1e-12);
  }
}

TEST(SynthShapes, HullDropsPointsOnFacesAndEdges) {
  std::vector<Eigen::Vector3d> p = CubePoints();
  p.emplace_back(0, 0, 10);   // inside the top face
  p.emplace_back(10, 10, 0);  // on a vertical edge
  p.emplace_back(0, 0, 0);    // inside
  p.emplace_back(3, -4, 5);   // inside
  const Polyhedron hull = MakeConvexHull(p);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(hull.faces.size(), 6u);
  EXPECT_NO_THROW(CheckPolyhedron(hull));
}

TEST(SynthShapes, HullOfAPyramidHasFourTrianglesAndASquare) {
  const Polyhedron hull = MakeConvexHull(
      {{-45, -45, 0}, {45, -45, 0}, {45, 45, 0}, {-45, 45, 0}, {0, 0, 70}});
  ASSERT_EQ(hull.faces.size(), 5u);
  std::map<size_t, int> sizes;
  for (const PolyFace& f : hull.faces) ++sizes[f.outer.size()];
  EXPECT_EQ(sizes[3], 4);
  EXPECT_EQ(sizes[4], 1);
  EXPECT_NO_THROW(CheckPolyhedron(hull));
}

TEST(SynthShapes, HullRefusesCoplanarPoints) {
  EXPECT_THROW(MakeConvexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}),
               std::invalid_argument);
  EXPECT_THROW(MakeConvexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}),
               std::invalid_argument);
}

TEST(SynthShapes, BoxMatchesTheSharedVertexOrder) {
  const Polyhedron box = MakeBox({80, 60, 50});
  ASSERT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.vertices[0], Eigen::Vector3d(-40, -30, -25));
  EXPECT_EQ(box.vertices[2], Eigen::Vector3d(40, 30, -25));
  EXPECT_EQ(box.vertices[4], Eigen::Vector3d(-40, -30, 25));
  const std::vector<std::vector<int>> faces = {{3, 2, 1, 0}, {4, 5, 6, 7},
                                               {0, 1, 5, 4}, {1, 2, 6, 5},
                                               {2, 3, 7, 6}, {3, 0, 4, 7}};
  ASSERT_EQ(box.faces.size(), 6u);
  for (size_t f = 0; f < 6; ++f) EXPECT_EQ(box.faces[f].outer, faces[f]);
  EXPECT_NO_THROW(CheckPolyhedron(box));
}

TEST(SynthShapes, PrismOfAClockwiseLShapeIsTurned) {
  std::vector<Eigen::Vector2d> l = {{0, 0},   {90, 0},  {90, 30},
                                    {30, 30}, {30, 80}, {0, 80}};
  std::reverse(l.begin(), l.end());
  const Polyhedron p = MakePrism(l, 45);
  EXPECT_EQ(p.faces.size(), 8u);
  EXPECT_NO_THROW(CheckPolyhedron(p));
}

TEST(SynthShapes, DegeneratePolygonsAreRefused) {
  EXPECT_THROW(MakePrism({{0, 0}, {1, 1}, {2, 2}}, 1), std::invalid_argument);
  EXPECT_THROW(MakePrism({{0, 0}, {1, 0}}, 1), std::invalid_argument);
  EXPECT_THROW(MakePrism({{0, 0}, {2, 2}, {2, 0}, {0, 2}}, 1),  // a bow tie
               std::invalid_argument);
  EXPECT_THROW(MakePrism({{0, 0}, {1, 0}, {0, 1}}, 0), std::invalid_argument);
  EXPECT_THROW(MakeBox({1, -1, 1}), std::invalid_argument);
  EXPECT_THROW(MakeExtrusion({{0, 0}, {10, 0}, {10, 10}, {0, 10}},
                             {{{5, 5}, {15, 5}, {15, 8}}}, 1),
               std::invalid_argument);  // hole leaves the polygon
}

TEST(SynthShapes, ExtrusionWithTwoHoles) {
  const Polyhedron p = MakeExtrusion(
      {{0, 0}, {100, 0}, {100, 50}, {0, 50}},
      {{{10, 10}, {40, 10}, {40, 40}, {10, 40}},
       {{60, 40}, {90, 40}, {90, 10}, {60, 10}}},  // clockwise is fine too
      20);
  EXPECT_NO_THROW(CheckPolyhedron(p));
  EXPECT_EQ(p.faces.size(), 2u + 4u + 8u);
  EXPECT_EQ(p.CountHoles(), 4);
  EXPECT_EQ(p.faces[1].holes.size(), 2u);
  // Volume by the renderer's area: cap area = 5000 - 2 * 900.
  std::vector<Eigen::Vector3d> outer;
  for (int i : p.faces[1].outer) outer.push_back(p.vertices[i]);
  double area = NewellNormal(outer).z() / 2;
  for (const auto& h : p.faces[1].holes) {
    std::vector<Eigen::Vector3d> loop;
    for (int i : h) loop.push_back(p.vertices[i]);
    area += NewellNormal(loop).z() / 2;
  }
  EXPECT_NEAR(area, 3200, 1e-9);
}

TEST(SynthShapes, CheckPolyhedronFindsBrokenSolids) {
  Polyhedron box = MakeBox({1, 2, 3});
  Polyhedron open = box;
  open.faces.pop_back();
  EXPECT_THROW(CheckPolyhedron(open), std::invalid_argument);
  Polyhedron flipped = box;
  std::reverse(flipped.faces[0].outer.begin(), flipped.faces[0].outer.end());
  EXPECT_THROW(CheckPolyhedron(flipped), std::invalid_argument);
  Polyhedron inward = box;
  for (auto& f : inward.faces) std::reverse(f.outer.begin(), f.outer.end());
  EXPECT_THROW(CheckPolyhedron(inward), std::invalid_argument);
  Polyhedron bent = box;
  bent.vertices[0].z() -= 0.5;
  EXPECT_THROW(CheckPolyhedron(bent), std::invalid_argument);
  Polyhedron bad_index = box;
  bad_index.faces[0].outer[0] = 99;
  EXPECT_THROW(CheckPolyhedron(bad_index), std::invalid_argument);
}

TEST(SynthShapes, MeshBridgesHolesIntoOneLoop) {
  const Polyhedron frame =
      MakeExtrusion({{-50, -50}, {50, -50}, {50, 50}, {-50, 50}},
                    {{{-20, -20}, {20, -20}, {20, 20}, {-20, 20}}}, 10);
  const PolygonMesh mesh = PolyhedraToMesh({frame, MakeBox({1, 1, 1})});
  EXPECT_EQ(mesh.vertices.size(), 16u + 8u);
  ASSERT_EQ(mesh.faces.size(), 10u + 6u);
  // Each cap: 4 outer + 4 hole + 2 repeated bridge ends.
  EXPECT_EQ(mesh.faces[0].size(), 10u);
  EXPECT_EQ(mesh.faces[1].size(), 10u);
  EXPECT_EQ(mesh.faces[10], (std::vector<int>{19, 18, 17, 16}));
  // The bridged loop keeps the cap's area (the cut adds none) and normal.
  for (int f = 0; f < 2; ++f) {
    std::vector<Eigen::Vector3d> loop;
    for (int i : mesh.faces[f]) loop.push_back(mesh.vertices[i]);
    EXPECT_NEAR(std::abs(NewellNormal(loop).z()) / 2, 100 * 100 - 40 * 40,
                1e-9);
  }
  // Every directed edge is matched by its reverse.
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : mesh.faces) {
    for (size_t i = 0; i < f.size(); ++i)
      ++edges[{f[i], f[(i + 1) % f.size()]}];
  }
  for (const auto& [e, n] : edges) {
    const auto back = edges.find({e.second, e.first});
    ASSERT_NE(back, edges.end()) << e.first << "-" << e.second;
    EXPECT_EQ(back->second, n) << e.first << "-" << e.second;
  }
}

}  // namespace
}  // namespace rangebrep
