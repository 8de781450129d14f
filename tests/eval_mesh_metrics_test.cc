// Mesh structure metrics on hand-made meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "rangebrep/eval.h"

namespace rangebrep {
namespace {

// The unit cube, every face CCW seen from outside.
PolygonMesh Cube() {
  PolygonMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                   {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  mesh.faces = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  return mesh;
}

TEST(MeshMetricsTest, ClosedCubeIsClean) {
  const MeshStructure s = MeasureMeshStructure(Cube());
  EXPECT_EQ(s.vertices, 8);
  EXPECT_EQ(s.faces, 6);
  EXPECT_EQ(s.edges, 12);
  EXPECT_EQ(s.boundary_edges, 0);
  EXPECT_EQ(s.nonmanifold_edges, 0);
  EXPECT_EQ(s.misoriented_edges, 0);
  EXPECT_EQ(s.degenerate_faces, 0);
  EXPECT_EQ(s.max_nonplanarity, 0.0);
}

TEST(MeshMetricsTest, FlippedFaceMisorientsItsFourEdges) {
  PolygonMesh mesh = Cube();
  std::reverse(mesh.faces[1].begin(), mesh.faces[1].end());
  // Each edge of the flipped top face now runs the same way as in its
  // neighbour: 4 misoriented edges, still 2 faces per edge.
  const MeshStructure s = MeasureMeshStructure(mesh);
  EXPECT_EQ(s.misoriented_edges, 4);
  EXPECT_EQ(s.nonmanifold_edges, 0);
  EXPECT_EQ(s.boundary_edges, 0);
}

TEST(MeshMetricsTest, OpenBoxHasBoundaryEdges) {
  PolygonMesh mesh = Cube();
  mesh.faces.pop_back();  // drop the x = 1 face
  const MeshStructure s = MeasureMeshStructure(mesh);
  EXPECT_EQ(s.edges, 12);
  EXPECT_EQ(s.boundary_edges, 4);
  EXPECT_EQ(s.misoriented_edges, 0);
}

TEST(MeshMetricsTest, PolygonSoupIsWeldedByPosition) {
  // The cube with its own 4 vertex copies per face: same structure.
  const PolygonMesh cube = Cube();
  PolygonMesh soup;
  for (const auto& face : cube.faces) {
    std::vector<int> loop;
    for (int v : face) {
      loop.push_back(static_cast<int>(soup.vertices.size()));
      soup.vertices.push_back(cube.vertices[v]);
    }
    soup.faces.push_back(loop);
  }
  const MeshStructure s = MeasureMeshStructure(soup);
  EXPECT_EQ(s.vertices, 24);
  EXPECT_EQ(s.edges, 12);
  EXPECT_EQ(s.boundary_edges, 0);
  EXPECT_EQ(s.misoriented_edges, 0);
}

TEST(MeshMetricsTest, ThreeFacesOnAnEdgeAreNonManifold) {
  // Edge (0, 1) is used by three triangles, two of them as 0 -> 1: one
  // non-manifold edge, and that edge is also misoriented.
  PolygonMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  mesh.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshStructure s = MeasureMeshStructure(mesh);
  EXPECT_EQ(s.nonmanifold_edges, 1);
  EXPECT_EQ(s.misoriented_edges, 1);
  EXPECT_EQ(s.edges, 7);  // (0,1) + 2 more per triangle
}

TEST(MeshMetricsTest, NonPlanarQuadHasItsExactDistance) {
  // A saddle: corners of the unit square at z = +h, -h, +h, -h. Its scatter
  // matrix is diag(1, 1, 4 h^2) (x, y spread 1/4 each about the centre), so
  // for h < 1/2 the best plane is z = 0 and every vertex is h from it.
  const double h = 0.1;
  PolygonMesh mesh;
  mesh.vertices = {{0, 0, h}, {1, 0, -h}, {1, 1, h}, {0, 1, -h}};
  mesh.faces = {{0, 1, 2, 3}};
  const MeshStructure s = MeasureMeshStructure(mesh);
  EXPECT_NEAR(s.max_nonplanarity, h, 1e-12);
  EXPECT_EQ(s.degenerate_faces, 0);
  EXPECT_EQ(s.boundary_edges, 4);
}

TEST(MeshMetricsTest, DegenerateFaces) {
  PolygonMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  mesh.faces = {{0, 1, 2},  // collinear: zero area
                {0, 1, 1},  // two distinct vertices
                {0, 1, 4},  // vertices 1 and 4 coincide: two distinct positions
                {0, 1},     // two vertices
                {0, 1, 3}};  // a proper triangle
  const MeshStructure s = MeasureMeshStructure(mesh);
  EXPECT_EQ(s.degenerate_faces, 4);
  EXPECT_EQ(s.max_nonplanarity, 0.0);
}

TEST(MeshMetricsTest, SliverBelowTheAreaRatioIsDegenerate) {
  PolygonMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0.5, 1e-6, 0}};
  mesh.faces = {{0, 1, 2}};
  // Area 5e-7 against diameter^2 = 1: degenerate below a ratio of 1e-6.
  MeshStructureOptions options;
  EXPECT_EQ(MeasureMeshStructure(mesh, options).degenerate_faces, 0);
  options.degenerate_area_ratio = 1e-6;
  EXPECT_EQ(MeasureMeshStructure(mesh, options).degenerate_faces, 1);
}

TEST(MeshMetricsTest, RefusesBadInput) {
  PolygonMesh mesh = Cube();
  mesh.faces[0][0] = 8;
  EXPECT_THROW(MeasureMeshStructure(mesh), std::invalid_argument);
  MeshStructureOptions options;
  options.degenerate_area_ratio = -1;
  EXPECT_THROW(options.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace rangebrep
