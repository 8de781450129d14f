// One view's occupied-or-hidden solid (issue 5) from exact B-reps: exact
// volumes and vertices where the answer is known in closed form, and exact
// containment of the true objects where it is not.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "exact_fixture.h"
#include "grid_fixture.h"
#include "rangebrep/exact_stage.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/solid.h"
#include "solid/nef_solid.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::ExactScene;
using ::rangebrep::testing::MakeExactScene;
using ::rangebrep::testing::OrthoCamera;
using ::rangebrep::testing::PinholeCamera;

Polyhedron Moved(Polyhedron p, const Eigen::Vector3d& t) {
  for (auto& v : p.vertices) v += t;
  return p;
}

// Camera frame: x right, y down, z away from the sensor. A 40 x 25 x 30
// box standing on a floor whose top is the plane z = 130 (the box's top at
// z = 100), seen straight down by an orthographic camera (100 x 80 scene
// units): the B-rep of its top and of the floor around it, by hand.
struct BoxOnFloor {
  Camera camera = OrthoCamera(200, 160, 0.5);
  BRep brep;
  BoxOnFloor() {
    auto vertex = [&](int x, int y, int z) {
      BRepVertex v;
      v.point_cam = Eigen::Vector3d(x, y, z);
      v.exact_cam = {std::to_string(x), std::to_string(y), std::to_string(z)};
      v.uv = camera.Project(v.point_cam);
      brep.vertices.push_back(v);
      return static_cast<int>(brep.vertices.size()) - 1;
    };
    // A loop of new vertices at depth z, its edges of the given kind.
    auto loop = [&](const std::vector<std::array<int, 2>>& xy, int z,
                    EdgeKind kind, int face) {
      BRepLoop out;
      for (const auto& p : xy) out.vertices.push_back(vertex(p[0], p[1], z));
      for (size_t k = 0; k < xy.size(); ++k) {
        BRepEdge edge;
        edge.v0 = out.vertices[k];
        edge.v1 = out.vertices[(k + 1) % xy.size()];
        edge.kind = kind;
        edge.face_left = face;
        out.edges.push_back(static_cast<int>(brep.edges.size()));
        brep.edges.push_back(edge);
      }
      return out;
    };
    // CCW seen from the sensor (normals along -z); the hole CW.
    BRepFace top;
    top.normal_cam = {0, 0, -1};
    top.d = 100;
    top.pixel_count = 80 * 50;
    top.outer = loop({{-20, -10}, {-20, 15}, {20, 15}, {20, -10}}, 100,
                     EdgeKind::kJump, 0);
    BRepFace floor;
    floor.normal_cam = {0, 0, -1};
    floor.d = 130;
    floor.pixel_count = 200 * 160 - 80 * 50;
    floor.outer = loop({{-50, -40}, {-50, 40}, {50, 40}, {50, -40}}, 130,
                       EdgeKind::kBorder, 1);
    floor.holes = {loop({{-20, -10}, {20, -10}, {20, 15}, {-20, 15}}, 130,
                        EdgeKind::kJump, 1)};
    brep.faces = {top, floor};
  }
};

TEST(SceneObjects, FloorIsTheSupportAndTheBoxAnObject) {
  const BoxOnFloor scene;
  const SceneObjects objects = FindSceneObjects(scene.brep, scene.camera);
  EXPECT_EQ(objects.support_face, 1);
  EXPECT_EQ(objects.objects, 1);
  EXPECT_EQ(objects.object_of_face, (std::vector<int>{0, -1}));
  ViewSolidOptions no_support;
  no_support.find_support = false;
  EXPECT_EQ(FindSceneObjects(scene.brep, scene.camera, no_support).objects, 2);
}

TEST(SceneObjects, ABoxAloneHasNoSupportPlane) {
  // Three faces seen, each with the others' corners behind its plane.
  const Camera camera = PinholeCamera(320, 240, 500.0);
  const ExactScene exact =
      MakeExactScene({Moved(MakeBox({30, 30, 30}), {30, 20, 220})}, camera);
  const BRep brep = BuildBRep(exact.input).brep;
  ASSERT_EQ(brep.faces.size(), 3u);
  const SceneObjects objects = FindSceneObjects(brep, camera);
  EXPECT_EQ(objects.support_face, -1);
  EXPECT_EQ(objects.objects, 1);
}

TEST(ViewSolid, BoxSeenStraightDownIsExactlyTheBox) {
  const BoxOnFloor scene;
  ViewSolidOptions options;
  options.jump_margin_px = 0.0;
  options.keep_nef = true;
  const ViewSolid solid =
      BuildViewSolid(scene.brep, scene.camera, 130.0, options);
  // The top swept down the rays and cut by the floor: the box itself.
  EXPECT_EQ(solid.volume, 40.0 * 25.0 * 30.0);
  EXPECT_EQ(solid.swept_faces, 1);
  EXPECT_GT(solid.far_z, 130.0);
  std::set<std::array<double, 3>> corners;
  for (const Eigen::Vector3d& p : solid.mesh.vertices) {
    corners.insert({p.x(), p.y(), p.z()});
  }
  std::set<std::array<double, 3>> expected;
  for (double x : {-20, 20}) {
    for (double y : {-10, 15}) {
      for (double z : {100, 130}) expected.insert({x, y, z});
    }
  }
  EXPECT_EQ(corners, expected);
  EXPECT_EQ(solid.mesh.faces.size(), 6u);  // coplanar pieces merged
  EXPECT_NE(solid.nef.find("Selective Nef Complex"), std::string::npos);
  // With no support plane the top is swept to the far bound.
  options.find_support = false;
  options.keep_nef = false;
  options.far_z = 160.0;
  const ViewSolid swept =
      BuildViewSolid(scene.brep, scene.camera, 130.0, options);
  EXPECT_EQ(swept.volume,
            40.0 * 25.0 * 60.0 + (100.0 * 80.0 - 40.0 * 25.0) * 30.0);
  EXPECT_TRUE(swept.nef.empty());  // not asked for
}

TEST(ViewSolid, JumpMarginWidensTheTopByHalfAPixelEachSide) {
  const BoxOnFloor scene;
  ViewSolidOptions options;
  options.jump_margin_px = 0.5;  // 0.25 units
  const ViewSolid solid =
      BuildViewSolid(scene.brep, scene.camera, 130.0, options);
  EXPECT_EQ(solid.jump_strips, 4);
  // A strip 0.25 wide along each of the four sides, 30 deep (the corners'
  // squares are not swept).
  EXPECT_EQ(solid.volume, 40.0 * 25.0 * 30.0 + 2 * (40.0 + 25.0) * 0.25 * 30.0);
}

// Exact inputs with a pinhole camera: objects seen obliquely, one hiding
// part of the other, one hiding part of itself (the L). The solid must be
// closed and outward and hold every true object whole.
TEST(ViewSolid, PinholeSolidHoldsEveryObject) {
  const Camera camera = PinholeCamera(320, 240, 500.0);
  const Polyhedron back = Moved(MakeBox({60, 40, 30}), {10, 5, 260});
  const Polyhedron front = Moved(MakeBox({20, 20, 20}), {-5, 0, 200});
  const Polyhedron l = Moved(
      MakePrism({{0, 0}, {30, 0}, {30, 10}, {10, 10}, {10, 30}, {0, 30}}, 20),
      {-60, -45, 215});
  const ExactScene exact = MakeExactScene({back, front, l}, camera);
  const BRep brep = BuildBRep(exact.input).brep;
  ViewSolidOptions options;
  options.jump_margin_px = 0.5;
  // The back box shows one face only, behind everything: by the support
  // rule it would be a wall the others stand against.
  options.find_support = false;
  const ViewSolid solid = BuildViewSolid(brep, camera, 300.0, options);
  EXPECT_EQ(solid.objects.support_face, -1);
  EXPECT_EQ(solid.objects.objects, 3);
  EXPECT_GT(solid.volume, 0.0);
  const SolidScore score =
      ScoreSolid(solid.mesh, PolyhedraToMesh({back, front, l}));
  EXPECT_TRUE(score.closed);
  EXPECT_NEAR(score.volume, solid.volume, 1e-9 * solid.volume);
  // Not exactly 1: the strips leave the corners' squares beyond two jump
  // edges out.
  EXPECT_GT(score.contained, 1.0 - 1e-5);
}

// The measured points of BoxOnFloor's view: the box's top at z = 100, the
// floor at 130, and a small object the B-rep lost (pixels u 10..15, v
// 10..13: x in [-45, -42], y in [-35, -33]) at z = 115. Each face's noise
// is rms; the points are off their planes by up to 0.8 rms.
PointGrid MeasuredBoxOnFloor(const BoxOnFloor& scene, double rms) {
  PointGrid grid;
  grid.camera = scene.camera;
  grid.width = scene.camera.width;
  grid.height = scene.camera.height;
  for (int v = 0; v < grid.height; ++v) {
    for (int u = 0; u < grid.width; ++u) {
      const double x = (u - scene.camera.cx) * scene.camera.pixel_size;
      const double y = (v - scene.camera.cy) * scene.camera.pixel_size;
      double z = std::abs(x) < 20 && y > -10 && y < 15 ? 100 : 130;
      if (u >= 10 && u <= 15 && v >= 10 && v <= 13) z = 115;
      z += 0.8 * rms * ((u + v) % 3 - 1);
      grid.point_cam.push_back({x, y, z});
      grid.valid.push_back(1);
    }
  }
  return grid;
}

TEST(ViewSolid, MeasuredPointsNoFaceExplainsAreSweptToo) {
  BoxOnFloor scene;
  for (BRepFace& face : scene.brep.faces) face.rms_residual = 0.5;
  const PointGrid measured = MeasuredBoxOnFloor(scene, 0.5);
  const ViewSolid solid = BuildViewSolid(scene.brep, measured);
  // The lost object is one patch: its pixels' squares widened by an eighth
  // of a pixel, from 3 rms before its nearest point (115 - 0.4, on a 1/1024
  // grid towards the sensor) down to the floor. Noise within 3 rms of the
  // faces is not a patch.
  EXPECT_EQ(solid.unexplained_patches, 1);
  EXPECT_EQ(solid.unexplained_pixels, 24);
  const double front_z = std::floor(113.1 * 1024) / 1024;
  EXPECT_EQ(solid.volume,
            30000.0 + (6.25 * 0.5) * (4.25 * 0.5) * (130 - front_z));
  const Polyhedron lost = Moved(MakeBox({3, 2, 15}), {-43.5, -34, 122.5});
  const SolidScore score = ScoreSolid(solid.mesh, PolyhedraToMesh({lost}));
  EXPECT_TRUE(score.closed);
  EXPECT_EQ(score.contained, 1.0);
  // Off, or from the B-rep alone: the box only.
  ViewSolidOptions off;
  off.sweep_unexplained = false;
  EXPECT_EQ(BuildViewSolid(scene.brep, measured, off).volume, 30000.0);
  EXPECT_EQ(BuildViewSolid(scene.brep, scene.camera, 130.0).volume, 30000.0);
  // Groups smaller than unexplained_min_pixels are left.
  ViewSolidOptions larger;
  larger.unexplained_min_pixels = 25;
  EXPECT_EQ(BuildViewSolid(scene.brep, measured, larger).unexplained_patches,
            0);
  larger.unexplained_min_pixels = 0;
  EXPECT_THROW(larger.Check(), std::invalid_argument);
}

TEST(ViewSolid, FarBoundBeforeAVertexIsRefused) {
  const BoxOnFloor scene;
  ViewSolidOptions options;
  options.far_z = 90.0;  // the box's top is at 100
  EXPECT_THROW(BuildViewSolid(scene.brep, scene.camera, 130.0, options),
               std::invalid_argument);
  options.far_z = -1.0;
  EXPECT_THROW(options.Check(), std::invalid_argument);
}

// A frame (a face with a hole, bridged into one loop by PolyhedraToMesh)
// scored exactly: its faces are triangulated with the hole left open.
TEST(ScoreSolid, FaceWithAHoleIsScoredWithItsHole) {
  const Polyhedron frame = MakeExtrusion({{0, 0}, {10, 0}, {10, 8}, {0, 8}},
                                         {{{2, 2}, {2, 6}, {8, 6}, {8, 2}}}, 3);
  const PolygonMesh mesh = PolyhedraToMesh({frame});
  const SolidScore self = ScoreSolid(mesh, mesh);
  EXPECT_TRUE(self.closed);
  EXPECT_EQ(self.volume, (80.0 - 24.0) * 3.0);
  EXPECT_EQ(self.iou, 1.0);
  // The hole's block is outside it.
  const PolygonMesh block =
      PolyhedraToMesh({Moved(MakeBox({6, 4, 3}), {5, 4, 1.5})});
  EXPECT_EQ(ScoreSolid(mesh, block).common_volume, 0.0);
}

// Two boxes sharing an edge: the solid's boundary has a copy of that
// edge's two points per box, so every edge is run once each way (a
// manifold mesh), and its volume is both boxes'.
TEST(NefSolid, BoundaryOfASolidTouchingItselfIsManifold) {
  const Polyhedron box = MakeBox({2, 2, 2});
  const solid::NefSolid both = solid::NefSolid::FromClosedSoup(
      solid::TriangleSoup(PolyhedraToMesh({box, Moved(box, {2, 2, 0})})));
  const solid::Soup boundary = both.Boundary();
  EXPECT_EQ(boundary.points.size(), 16u);
  std::map<std::pair<std::size_t, std::size_t>, int> runs;
  for (const auto& loop : boundary.polygons) {
    for (size_t k = 0; k < loop.size(); ++k) {
      ++runs[{loop[k], loop[(k + 1) % loop.size()]}];
    }
  }
  for (const auto& [edge, count] : runs) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(runs.count({edge.second, edge.first}), 1u);
  }
  EXPECT_EQ(solid::SoupVolume(boundary), 16);
}

TEST(ScoreSolid, BoxAgainstItselfAndAgainstAHalf) {
  const Polyhedron box = MakeBox({2, 2, 2});
  const PolygonMesh mesh = PolyhedraToMesh({box});
  SolidScore score = ScoreSolid(mesh, mesh);
  EXPECT_TRUE(score.closed);
  EXPECT_EQ(score.volume, 8.0);
  EXPECT_EQ(score.iou, 1.0);
  const PolygonMesh half = PolyhedraToMesh({Moved(box, {1, 0, 0})});
  score = ScoreSolid(mesh, half);
  EXPECT_EQ(score.common_volume, 4.0);
  EXPECT_EQ(score.contained, 0.5);
  EXPECT_DOUBLE_EQ(score.iou, 4.0 / 12.0);
  PolygonMesh open = mesh;
  open.faces.pop_back();
  EXPECT_FALSE(ScoreSolid(open, mesh).closed);
  // Two boxes that touch at a corner (its vertex given twice) are scored
  // as two solids; two that share an edge (no mesh takes the surface) by
  // the parity of the tetrahedra on its triangles.
  const PolygonMesh corner = PolyhedraToMesh({box, Moved(box, {2, 2, 2})});
  EXPECT_EQ(ScoreSolid(corner, corner).volume, 16.0);
  const PolygonMesh edge = PolyhedraToMesh({box, Moved(box, {2, 2, 0})});
  score = ScoreSolid(edge, mesh);
  EXPECT_EQ(score.volume, 16.0);
  EXPECT_EQ(score.common_volume, 8.0);
  // A truth that does not close up bounds nothing: refused.
  EXPECT_THROW(ScoreSolid(mesh, open), std::invalid_argument);
}

}  // namespace
}  // namespace rangebrep
