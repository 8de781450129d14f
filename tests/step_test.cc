// STEP output (issue 7), read back with OpenCASCADE: faces, shared edges
// and vertices counted, BRepCheck_Analyzer, closed shells and volumes; and
// coordinates that read back as the doubles they were.
#include "rangebrep/step.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "rangebrep/errors.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::Has;
using ::rangebrep::testing::TempDir;
using ::rangebrep::testing::WriteText;

// Skips the test, saying why, in a build without OpenCASCADE (after
// checking that STEP then says it is not available).
#define REQUIRE_STEP()                                                    \
  do {                                                                    \
    if (!StepAvailable()) {                                               \
      EXPECT_THROW(MeshToStep(Cube(1.0), "cube"), Failure);               \
      GTEST_SKIP() << "built without OpenCASCADE: STEP is not available"; \
    }                                                                     \
  } while (false)

// An axis-aligned cube [0, s]^3, faces CCW seen from outside.
PolygonMesh Cube(double s) {
  PolygonMesh mesh;
  for (int k = 0; k < 8; ++k) {
    mesh.vertices.emplace_back(s * (k & 1), s * ((k >> 1) & 1),
                               s * ((k >> 2) & 1));
  }
  mesh.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return mesh;
}

StepContents RoundTrip(const TempDir& dir, const std::string& step) {
  WriteText(dir / "out.step", step);
  return ReadStepContents(dir / "out.step");
}

TEST(Step, ClosedMeshIsOneValidSolid) {
  REQUIRE_STEP();
  TempDir dir;
  const StepContents step = RoundTrip(dir, MeshToStep(Cube(10.0), "cube"));
  EXPECT_EQ(step.faces, 6);
  EXPECT_EQ(step.edges, 12);  // each shared by its two faces
  EXPECT_EQ(step.vertices, 8);
  EXPECT_EQ(step.solids, 1);
  EXPECT_EQ(step.shells, 1);
  EXPECT_EQ(step.closed_shells, 1);
  EXPECT_TRUE(step.valid);
  EXPECT_NEAR(step.volume, 1000.0, 1e-9);
  EXPECT_NEAR(step.area, 600.0, 1e-9);
}

TEST(Step, OpenFacesAreAnOpenShell) {
  REQUIRE_STEP();
  TempDir dir;
  PolygonMesh box = Cube(10.0);
  box.faces.pop_back();
  const StepContents step = RoundTrip(dir, MeshToStep(box, "open"));
  EXPECT_EQ(step.faces, 5);
  EXPECT_EQ(step.edges, 12);
  EXPECT_EQ(step.solids, 0);
  EXPECT_EQ(step.shells, 1);
  EXPECT_EQ(step.closed_shells, 0);
  EXPECT_TRUE(step.valid);
  EXPECT_NEAR(step.area, 500.0, 1e-9);
}

// A B-rep face with a hole: one face of two loops.
TEST(Step, BRepFaceKeepsItsHole) {
  REQUIRE_STEP();
  BRep brep;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{{0, 0},
                                                                   {10, 0},
                                                                   {10, 10},
                                                                   {0, 10},
                                                                   {3, 3},
                                                                   {7, 3},
                                                                   {7, 7},
                                                                   {3, 7}}) {
    BRepVertex vertex;
    vertex.point_cam = Eigen::Vector3d(x, y, 5);
    brep.vertices.push_back(vertex);
  }
  BRepFace face;
  face.normal_cam = Eigen::Vector3d(0, 0, 1);
  face.d = -5;
  face.outer.vertices = {0, 1, 2, 3};        // CCW seen from +z
  face.holes.push_back({{4, 7, 6, 5}, {}});  // CW
  brep.faces.push_back(face);
  TempDir dir;
  const StepContents step = RoundTrip(dir, BRepToStep(brep, "plate"));
  EXPECT_EQ(step.faces, 1);
  EXPECT_EQ(step.edges, 8);
  EXPECT_EQ(step.vertices, 8);
  EXPECT_EQ(step.solids, 0);
  EXPECT_TRUE(step.valid);
  EXPECT_NEAR(step.area, 100.0 - 16.0, 1e-9);
}

// 17 significant digits: every coordinate reads back as its double.
TEST(Step, CoordinatesKeepEveryDigitAndOutputIsRepeatable) {
  REQUIRE_STEP();
  PolygonMesh cube = Cube(1.0 / 3.0);
  const std::string step = MeshToStep(cube, "third");
  EXPECT_TRUE(Has(step, "3.3333333333333331E-01"));
  EXPECT_TRUE(Has(step, "FILE_NAME('third','2000-01-01T00:00:00'"));
  EXPECT_TRUE(Has(step, "PRODUCT('third','third'"));
  EXPECT_TRUE(step == MeshToStep(cube, "third"));  // (too long to print)
}

TEST(Step, BadFacesAndFilesAreRefused) {
  REQUIRE_STEP();
  PolygonMesh flat = Cube(1.0);
  flat.faces.push_back({0, 1, 0});
  EXPECT_THROW(MeshToStep(flat, "bad"), Failure);
  PolygonMesh outside = Cube(1.0);
  outside.faces[0][0] = 99;
  EXPECT_THROW(MeshToStep(outside, "bad"), Failure);
  TempDir dir;
  WriteText(dir / "junk.step", "ISO-10303-21;\nnot really\n");
  EXPECT_THROW(ReadStepContents(dir / "junk.step"), InputError);
  EXPECT_THROW(ReadStepContents(dir / "missing.step"), InputError);
}

}  // namespace
}  // namespace rangebrep
