// rangebrep reconstruct from the command line: the main job's outputs, read
// back, and its refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>

#include "rangebrep/eval.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/render.h"
#include "rangebrep/synth.h"
#include "test_util.h"

namespace rangebrep {
namespace {

using ::rangebrep::testing::DataDir;
using ::rangebrep::testing::Quote;
using ::rangebrep::testing::ReadText;
using ::rangebrep::testing::RunCli;
using ::rangebrep::testing::TempDir;

std::string SynthBox(const TempDir& dir) {
  const std::string prefix = dir / "box";
  EXPECT_EQ(RunCli("synth " + Quote(DataDir() + "/box_noisy.scene.json") +
                   " -o " + Quote(prefix))
                .status,
            0);
  return prefix;
}

TEST(ReconstructCli, WritesOffPlyJsonAndLabels) {
  TempDir dir;
  const std::string prefix = SynthBox(dir);
  auto result =
      RunCli("reconstruct " + Quote(prefix + ".depth.png") + " -o " +
             Quote(dir / "box.off") + " --json " + Quote(dir / "box.json") +
             " --thesis-table " + Quote(dir / "box.txt") + " --labels " +
             Quote(dir / "labels.png") + " --debug " + Quote(dir / "debug"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_TRUE(std::regex_search(
      result.output, std::regex(R"(: 3 faces, 9 edges, 7 vertices;)")))
      << result.output;
  // The mesh, read back and scored: the box's three faces and seven
  // corners.
  const EvalReport report =
      EvaluateMesh(ReadMesh(dir / "box.off"), LoadEvalScene(prefix));
  EXPECT_EQ(report.hoover.correct, 3);
  EXPECT_EQ(report.corners_found, 7);
  ASSERT_TRUE(report.mesh.has_value());
  EXPECT_EQ(report.mesh->boundary_edges, 6);  // the outline
  EXPECT_EQ(report.mesh->edges, 9);
  // The JSON B-rep: every edge typed, the three roof edges convex with a
  // face on each side, exact coordinates beside the rounded ones.
  const auto brep = nlohmann::json::parse(ReadText(dir / "box.json"));
  EXPECT_EQ(brep["frame"], "camera");
  ASSERT_EQ(brep["vertices"].size(), 7u);
  EXPECT_EQ(brep["vertices"][0]["exact"].size(), 3u);
  int convex = 0, jump = 0;
  for (const auto& edge : brep["edges"]) {
    if (edge["kind"] == "convex") {
      ++convex;
      EXPECT_GE(edge["face_right"].get<int>(), 0);
    }
    jump += edge["kind"] == "jump";
  }
  EXPECT_EQ(convex, 3);
  EXPECT_EQ(jump, 6);
  // The label image is the B-rep's faces rendered back: face index + 1.
  const LabelImage labels = ReadLabelImage(dir / "labels.png");
  EXPECT_EQ(*std::max_element(labels.labels.begin(), labels.labels.end()), 3);
  EXPECT_EQ(Evaluate(dir / "labels.png", prefix).hoover.correct, 3);
  for (const char* name : {"regions.png", "brep_edges.png", "vertices.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "debug" / name)) << name;
  }
  // The thesis's Table 1.1: three surfaces of four vertices each.
  const std::string table = ReadText(dir / "box.txt");
  EXPECT_EQ(table.rfind("3 surfaces\n", 0), 0u) << table;
  EXPECT_NE(table.find("on surface 2, there are altogether 4 vertices."),
            std::string::npos)
      << table;

  // PLY: the same mesh, with face and edge elements.
  result = RunCli("reconstruct " + Quote(prefix + ".depth.png") + " -o " +
                  Quote(dir / "box.ply"));
  ASSERT_EQ(result.status, 0) << result.output;
  const PolygonMesh ply = ReadMesh(dir / "box.ply");
  EXPECT_EQ(ply.faces.size(), 3u);
  EXPECT_EQ(ply.vertices.size(), 7u);
  const std::string text = ReadText(dir / "box.ply");
  EXPECT_NE(text.find("element edge 9"), std::string::npos);
  EXPECT_NE(text.find("property int region"), std::string::npos);
}

// Total area of a mesh's polygons (Newell: right for non-convex ones).
double MeshArea(const PolygonMesh& mesh) {
  double area = 0;
  for (const auto& face : mesh.faces) {
    std::vector<Eigen::Vector3d> loop;
    for (int v : face) loop.push_back(mesh.vertices[v]);
    area += 0.5 * NewellNormal(loop).norm();
  }
  return area;
}

// --triangulate is for readers that take triangles or fan-triangulate
// polygons (wrong for the L's non-convex face): Debian's meshio reads the
// triangles, and they cover exactly the faces' area.
TEST(ReconstructCli, TriangulatedMeshReadsRightInMeshio) {
  if (std::system("/usr/bin/python3 -c 'import meshio' 2>/dev/null") != 0) {
    GTEST_SKIP() << "Debian's python3-meshio is not installed "
                    "(scripts/install-deps installs it)";
  }
  TempDir dir;
  const std::string prefix = dir / "L";
  ASSERT_EQ(RunCli("synth " + Quote(DataDir() + "/L_prism.scene.json") +
                   " -o " + Quote(prefix))
                .status,
            0);
  for (const char* flag : {"", " --triangulate"}) {
    const std::string out = dir / (std::string(*flag ? "t" : "p") + ".off");
    const auto result = RunCli("reconstruct " + Quote(prefix + ".depth.png") +
                               " -o " + Quote(out) + flag);
    ASSERT_EQ(result.status, 0) << result.output;
  }
  const PolygonMesh polygons = ReadMesh(dir / "p.off");
  const PolygonMesh triangles = ReadMesh(dir / "t.off");
  for (const auto& face : triangles.faces) ASSERT_EQ(face.size(), 3u);
  EXPECT_GT(triangles.faces.size(), polygons.faces.size());
  const std::string script = dir / "area.py";
  ::rangebrep::testing::WriteText(
      script,
      "import sys, meshio, numpy as np\n"
      "m = meshio.read(sys.argv[1])\n"
      "area = 0.0\n"
      "for block in m.cells:\n"
      "    assert block.type == 'triangle', block.type\n"
      "    p = m.points[block.data]\n"
      "    area += 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], "
      "p[:, 2] - p[:, 0]), axis=1).sum()\n"
      "print('%.12g' % area)\n");
  FILE* pipe = popen(("/usr/bin/python3 " + Quote(script) + " " +
                      Quote(dir / "t.off") + " 2>&1")
                         .c_str(),
                     "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[256] = {0};
  const size_t n = fread(buffer, 1, sizeof buffer - 1, pipe);
  pclose(pipe);
  const double area = std::atof(std::string(buffer, n).c_str());
  EXPECT_NEAR(area, MeshArea(polygons), 1e-9 * MeshArea(polygons)) << buffer;
}

TEST(ReconstructCli, BadInputExitsTwoAndWritesNothing) {
  TempDir dir;
  auto result = RunCli("reconstruct " + Quote(dir / "missing.depth.png") +
                       " -o " + Quote(dir / "out.off"));
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("missing.depth.png"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.off"));
  const std::string prefix = SynthBox(dir);
  result = RunCli("reconstruct " + Quote(prefix + ".depth.png") + " -o " +
                  Quote(dir / "out.stl"));
  EXPECT_EQ(result.status, 2) << result.output;
  result = RunCli("reconstruct " + Quote(prefix + ".depth.png"));
  EXPECT_EQ(result.status, 2) << result.output;  // no output asked for
  // The JSON cannot be written: no mesh may be left either.
  result = RunCli("reconstruct " + Quote(prefix + ".depth.png") + " -o " +
                  Quote(dir / "out.off") + " --json " +
                  Quote(dir / "no/such/b.json"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("b.json"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.off"));
}

TEST(ReconstructCli, SolidOfTheViewIsClosedAndHoldsTheBox) {
  TempDir dir;
  const std::string prefix = SynthBox(dir);
  auto result =
      RunCli("reconstruct " + Quote(prefix + ".depth.png") + " --solid " +
             Quote(dir / "solid.ply") + " --nef " + Quote(dir / "solid.nef3"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("solid of 1 object(s), 3 faces and "),
            std::string::npos)
      << result.output;
  EXPECT_NE(ReadText(dir / "solid.nef3").find("Selective Nef Complex"),
            std::string::npos);
  // Scored from the command line against the scene's true box.
  result =
      RunCli("eval --solid " + Quote(dir / "solid.ply") + " " + Quote(prefix));
  ASSERT_EQ(result.status, 0) << result.output;
  const nlohmann::json score = nlohmann::json::parse(result.output);
  EXPECT_TRUE(score["closed"].get<bool>());
  EXPECT_GT(score["contained"].get<double>(), 0.99);
  EXPECT_GT(score["volume"].get<double>(), score["true_volume"].get<double>());
}

TEST(ReconstructCli, BadSolidOptionsExitTwoAndWriteNothing) {
  TempDir dir;
  const std::string prefix = SynthBox(dir);
  const std::string input = "reconstruct " + Quote(prefix + ".depth.png");
  auto result = RunCli(input + " -o " + Quote(dir / "out.off") + " --nef " +
                       Quote(dir / "out.nef3"));
  EXPECT_EQ(result.status, 2) << result.output;  // --nef needs --solid
  result = RunCli(input + " --solid " + Quote(dir / "out.stl"));
  EXPECT_EQ(result.status, 2) << result.output;
  // A far bound in front of the box: refused, naming the input, and the
  // B-rep's mesh is not written either.
  result = RunCli(input + " -o " + Quote(dir / "out.off") + " --solid " +
                  Quote(dir / "solid.off") + " --far 1");
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("far bound"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("box.depth.png"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.off"));
  EXPECT_FALSE(std::filesystem::exists(dir / "solid.off"));
  result = RunCli(input + " --solid " + Quote(dir / "solid.off") +
                  " --jump-margin -1");
  EXPECT_EQ(result.status, 2) << result.output;
  result = RunCli(input + " --solid " + Quote(dir / "solid.off") +
                  " --unexplained-min-pixels -3");
  EXPECT_EQ(result.status, 2) << result.output;
  result = RunCli(input + " -o " + Quote(dir / "out.off") +
                  " --unexplained-min-pixels 3");  // needs --solid
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "solid.off"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out.off"));
}

TEST(EvalSolidCli, ASurfaceThatBoundsNoSolidIsRefusedNamingTheFiles) {
  TempDir dir;
  Polyhedron box = MakeBox({2, 2, 2}), beside = box;
  for (auto& v : beside.vertices) v += Eigen::Vector3d(2, 2, 0);
  WriteOff(dir / "edge.off", PolyhedraToMesh({box, beside}));  // one edge
  PolygonMesh open = PolyhedraToMesh({box});
  open.faces.pop_back();
  WriteOff(dir / "open.off", open);
  // Two boxes sharing an edge are a solid (no mesh takes its surface).
  auto result = RunCli("eval --solid " + Quote(dir / "edge.off") + " " +
                       Quote(dir / "edge.off"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_EQ(nlohmann::json::parse(result.output)["volume"].get<double>(), 16.0);
  // A truth that does not close up bounds none.
  result = RunCli("eval --solid " + Quote(dir / "edge.off") + " " +
                  Quote(dir / "open.off"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("open.off"), std::string::npos) << result.output;
}

TEST(FuseCli, FusesTheSharedViewsAndRefusesBadPoses) {
  TempDir dir;
  auto result = RunCli("fuse " + Quote(dir / "missing.poses.json") + " -o " +
                       Quote(dir / "out.off"));
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("missing.poses.json"), std::string::npos);
  // A pose that is not a rotation (a scale), and a depth file that is not
  // there: refused, naming the file, nothing written.
  ::rangebrep::testing::WriteText(
      dir / "bad.poses.json",
      R"({"views": [{"depth": "v0.depth.png", "R": [[2, 0, 0], [0, 1, 0],)"
      R"( [0, 0, 1]], "t": [0, 0, 0]}]})");
  result = RunCli("fuse " + Quote(dir / "bad.poses.json") + " -o " +
                  Quote(dir / "out.off"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("not a rotation"), std::string::npos)
      << result.output;
  ::rangebrep::testing::WriteText(
      dir / "gone.poses.json",
      R"({"views": [{"depth": "v0.depth.png", "R": [[1, 0, 0], [0, 1, 0],)"
      R"( [0, 0, 1]], "t": [0, 0, 0]}]})");
  result = RunCli("fuse " + Quote(dir / "gone.poses.json") + " -o " +
                  Quote(dir / "out.off"));
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("v0.depth.png"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.off"));
  const std::string shared = ::rangebrep::testing::SharedDir();
  if (shared.empty()) GTEST_SKIP() << "../shared is absent: fusing skipped";
  result =
      RunCli("fuse " + Quote(shared + "/multiview/mv_box.poses.json") + " -o " +
             Quote(dir / "box.ply") + " --json " + Quote(dir / "box.json") +
             " --nef " + Quote(dir / "box.nef3"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("6 views fused"), std::string::npos);
  const nlohmann::json json = nlohmann::json::parse(ReadText(dir / "box.json"));
  EXPECT_EQ(json["views"].size(), 6u);
  // The box's B-rep: its six faces (each view's planes of a face merged),
  // twelve edges with a face on each side, eight corners. Every view saw
  // some face, and the top is seen by all (they look down on it); the
  // bottom is the floor's.
  EXPECT_NE(result.output.find("6 faces, 12 edges, 8 vertices"),
            std::string::npos)
      << result.output;
  EXPECT_EQ(json["merged_planes"], 6);
  EXPECT_EQ(json["unmerged_parts"], 0);
  ASSERT_EQ(json["faces"].size(), 6u);
  for (const auto& edge : json["edges"]) {
    EXPECT_EQ(edge["faces_left"].size(), 1u);
    EXPECT_EQ(edge["faces_right"].size(), 1u);
  }
  std::set<int> seeing;
  int seen_by_all = 0, floor = 0;
  for (const auto& face : json["faces"]) {
    for (const auto& view : face["seen_by"]) seeing.insert(view.get<int>());
    seen_by_all += face["seen_by"].size() == 6u;
    floor += face["support_of"].size() == 6u && face["seen_by"].empty();
  }
  EXPECT_EQ(seeing, (std::set<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(seen_by_all, 1);
  EXPECT_EQ(floor, 1);
  result = RunCli("eval --solid " + Quote(dir / "box.ply") + " " +
                  Quote(shared + "/multiview/mv_box.object.off"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_GE(nlohmann::json::parse(result.output)["iou"].get<double>(), 0.95);
  // One pose tilted by half a degree (about the world's x axis through the
  // camera): its floor and box lie off the others' planes, and that view is
  // reported and left out. (A turn about the vertical would move its faces
  // within their planes: plane agreement cannot see that.)
  nlohmann::json poses =
      nlohmann::json::parse(ReadText(shared + "/multiview/mv_box.poses.json"));
  const double c = std::cos(0.5 * M_PI / 180), s = std::sin(0.5 * M_PI / 180);
  for (auto& view : poses["views"]) {
    view["depth"] = shared + "/multiview/" + view["depth"].get<std::string>();
  }
  auto& r = poses["views"][3]["R"];
  for (int col = 0; col < 3; ++col) {
    const double y = r[1][col].get<double>(), z = r[2][col].get<double>();
    r[1][col] = c * y - s * z;
    r[2][col] = s * y + c * z;
  }
  ::rangebrep::testing::WriteText(dir / "off.poses.json", poses.dump());
  result = RunCli("fuse " + Quote(dir / "off.poses.json") + " --json " +
                  Quote(dir / "off.json"));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("mv_box.v3.depth.png disagrees"),
            std::string::npos)
      << result.output;
  const nlohmann::json off = nlohmann::json::parse(ReadText(dir / "off.json"));
  for (int v = 0; v < 6; ++v) {
    EXPECT_EQ(off["views"][v]["disagrees"].get<bool>(), v == 3) << v;
    EXPECT_EQ(off["views"][v]["used"].get<bool>(), v != 3) << v;
  }
}

}  // namespace
}  // namespace rangebrep
