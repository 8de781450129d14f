// The exact stage fed exact planes, true labels and exact jump lines of
// known polyhedra: the B-rep must be the true visible B-rep, as exact
// rationals (issue 4, "Exact regression tests").
#include "rangebrep/exact_stage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <thread>

#include "exact_fixture.h"
#include "grid_fixture.h"
#include "rangebrep/brep.h"
#include "rangebrep/errors.h"
#include "rangebrep/render.h"
#include "rangebrep/synth.h"

namespace rangebrep::testing {
namespace {

Polyhedron Moved(Polyhedron p, const Eigen::Vector3d& t) {
  for (auto& v : p.vertices) v += t;
  return p;
}

Camera TestPinhole() {
  Camera camera = PinholeCamera(320, 240, 500.0);  // cx 159.5, cy 119.5
  return camera;
}

using ExactXyz = std::array<mpq_class, 3>;

std::set<std::array<std::string, 3>> VertexStrings(const BRep& brep) {
  std::set<std::array<std::string, 3>> out;
  for (const BRepVertex& v : brep.vertices) out.insert(v.exact_cam);
  return out;
}

std::set<std::array<std::string, 3>> IntegerStrings(
    const std::vector<Eigen::Vector3d>& points) {
  std::set<std::array<std::string, 3>> out;
  for (const Eigen::Vector3d& p : points) {
    out.insert({std::to_string(static_cast<long>(p.x())),
                std::to_string(static_cast<long>(p.y())),
                std::to_string(static_cast<long>(p.z()))});
  }
  return out;
}

int CountKind(const BRep& brep, EdgeKind kind) {
  int n = 0;
  for (const BRepEdge& e : brep.edges) n += e.kind == kind;
  return n;
}

// What every B-rep must satisfy: each face's vertices exactly on its input
// plane, outer loops CCW seen from the sensor, holes CW, every edge used by
// its faces as recorded, roof edges with a face on each side, and the mesh
// rendered back into the image seeing the true face at almost every pixel.
void ExpectValid(const ExactScene& scene, const ExactStageResult& result) {
  const BRep& brep = result.brep;
  std::vector<int> face_of_polygon;
  const PolygonMesh mesh = BRepToMesh(brep, &face_of_polygon);
  EXPECT_EQ(CheckBRepMesh(brep, mesh, face_of_polygon), "");
  const ExactStageInput& in = scene.input;
  std::map<int, const ExactStageInput::Face*> face_of;
  for (const auto& f : in.faces) face_of[f.label] = &f;
  for (size_t f = 0; f < brep.faces.size(); ++f) {
    const BRepFace& face = brep.faces[f];
    const ExactStageInput::Face& plane = *face_of.at(face.region_label);
    std::vector<const BRepLoop*> loops = {&face.outer};
    for (const BRepLoop& hole : face.holes) loops.push_back(&hole);
    for (size_t l = 0; l < loops.size(); ++l) {
      const BRepLoop& loop = *loops[l];
      ASSERT_GE(loop.vertices.size(), 3u);
      ASSERT_EQ(loop.vertices.size(), loop.edges.size());
      std::vector<Eigen::Vector3d> points;
      for (size_t k = 0; k < loop.vertices.size(); ++k) {
        const BRepVertex& v = brep.vertices[loop.vertices[k]];
        const ExactXyz x = ExactPoint(v);
        const mpq_class side = mpq_class(plane.normal_cam.x()) * x[0] +
                               mpq_class(plane.normal_cam.y()) * x[1] +
                               mpq_class(plane.normal_cam.z()) * x[2] +
                               mpq_class(plane.d);
        EXPECT_EQ(side, 0) << "face " << face.region_label << " vertex "
                           << loop.vertices[k] << " is off its plane";
        points.push_back(v.point_cam);
        const BRepEdge& e = brep.edges[loop.edges[k]];
        const int a = loop.vertices[k];
        const int b = loop.vertices[(k + 1) % loop.vertices.size()];
        const bool forward = e.v0 == a && e.v1 == b;
        const bool backward = e.v0 == b && e.v1 == a;
        ASSERT_TRUE(forward || backward);
        EXPECT_EQ(forward ? e.face_left : e.face_right, static_cast<int>(f));
      }
      // Towards the sensor: the normal against the ray to the loop.
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (const auto& p : points) centroid += p / points.size();
      const Eigen::Vector3d towards_sensor = in.camera.IsPinhole()
                                                 ? Eigen::Vector3d(-centroid)
                                                 : Eigen::Vector3d(0, 0, -1);
      const double facing = NewellNormal(points).dot(towards_sensor);
      if (l == 0) {
        EXPECT_GT(facing, 0) << "outer loop of face " << face.region_label;
      } else {
        EXPECT_LT(facing, 0) << "hole of face " << face.region_label;
      }
    }
  }
  for (const BRepEdge& e : brep.edges) {
    if (e.kind == EdgeKind::kConvexRoof || e.kind == EdgeKind::kConcaveRoof) {
      EXPECT_GE(e.face_left, 0);
      EXPECT_GE(e.face_right, 0);
    } else {
      EXPECT_EQ(e.face_right, -1);
    }
  }
  // Rendered back, the B-rep's faces are the true faces.
  const std::vector<int> back = RenderBRepLabels(brep, in.camera);
  int same = 0, total = 0;
  for (size_t i = 0; i < in.labels.size(); ++i) {
    const int label = back[i] == 0 ? 0 : brep.faces[back[i] - 1].region_label;
    if (in.labels[i] == 0 && label == 0) continue;
    ++total;
    same += label == in.labels[i];
  }
  EXPECT_GE(same, total - total / 200) << same << " of " << total;
}

TEST(ExactStage, BoxGivesItsSevenVisibleCornersExactly) {
  const Polyhedron box = Moved(MakeBox({30, 30, 30}), {30, 20, 220});
  const ExactScene scene = MakeExactScene({box}, TestPinhole());
  ASSERT_EQ(scene.input.faces.size(), 3u);
  const ExactStageResult result = BuildBRep(scene.input);
  ExpectValid(scene, result);
  const BRep& brep = result.brep;
  EXPECT_EQ(brep.faces.size(), 3u);
  std::vector<Eigen::Vector3d> corners;
  for (const Eigen::Vector3d& v : box.vertices) {
    if (v != Eigen::Vector3d(45, 35, 235)) corners.push_back(v);  // hidden
  }
  EXPECT_EQ(VertexStrings(brep), IntegerStrings(corners));
  EXPECT_EQ(brep.edges.size(), 9u);
  EXPECT_EQ(CountKind(brep, EdgeKind::kConvexRoof), 3);
  EXPECT_EQ(CountKind(brep, EdgeKind::kJump), 6);
  for (const BRepFace& face : brep.faces) {
    EXPECT_EQ(face.outer.vertices.size(), 4u);
    EXPECT_TRUE(face.holes.empty());
  }
  // The thesis's vertex classes: each face's four corners are valid, I
  // where its pixels reach them (not at the acute far corners of the
  // narrow left face); the other candidates are dropped as outside, inside
  // or on an edge.
  int valid_one = 0, valid_two = 0;
  for (const auto& face : result.faces) {
    for (const CandidateVertex& c : face.vertices) {
      valid_one += c.kind == VertexClass::kValidI;
      valid_two += c.kind == VertexClass::kValidII;
    }
  }
  EXPECT_EQ(valid_one + valid_two, 12);
  EXPECT_GE(valid_one, 10);
  // Each of the three roof lines passed "compare"; its supported extent
  // lies on its edge and, for the long edges, covers most of it (the border
  // samples stop a few pixels short where a face narrows).
  ASSERT_EQ(result.roof_lines.size(), 3u);
  for (const auto& roof : result.roof_lines) {
    int on_an_edge = 0;
    for (const BRepEdge& e : brep.edges) {
      if (e.kind != EdgeKind::kConvexRoof) continue;
      const Eigen::Vector2d p = brep.vertices[e.v0].uv;
      const Eigen::Vector2d q = brep.vertices[e.v1].uv;
      const Eigen::Vector2d along = (q - p).normalized();
      auto off = [&](const Eigen::Vector2d& x) {
        const Eigen::Vector2d d = x - p;
        return std::abs(d.x() * along.y() - d.y() * along.x());
      };
      const double t0 = (roof.start_uv - p).dot(along);
      const double t1 = (roof.end_uv - p).dot(along);
      const double length = (q - p).norm();
      if (off(roof.start_uv) > 1.0 || off(roof.end_uv) > 1.0 ||
          std::min(t0, t1) < -1.0 || std::max(t0, t1) > length + 1.0) {
        continue;
      }
      ++on_an_edge;
      if (length > 20) EXPECT_GT(std::abs(t1 - t0), 0.8 * length);
    }
    EXPECT_EQ(on_an_edge, 1) << roof.label_a << "-" << roof.label_b;
  }
}

// CGAL is built single-threaded and the exact stage's entry points hold one
// lock: calls from several threads give what one thread gives.
// More planes or jump lines than the exact stage takes: refused before
// anything is built, saying how many.
TEST(ExactStage, MorePlanesOrLinesThanAllowedAreRefused) {
  const Polyhedron box = Moved(MakeBox({30, 30, 30}), {30, 20, 220});
  const ExactScene scene = MakeExactScene({box}, TestPinhole());
  ExactStageOptions options;
  options.max_faces = 2;
  try {
    BuildBRep(scene.input, options);
    ADD_FAILURE() << "3 planes taken with max_faces = 2";
  } catch (const Failure& e) {
    EXPECT_NE(std::string(e.what()).find("3 planes"), std::string::npos)
        << e.what();
  }
  options.max_faces = 3;
  EXPECT_EQ(BuildBRep(scene.input, options).brep.faces.size(), 3u);
  ExactStageInput with_lines = scene.input;
  with_lines.jump_lines.resize(5);
  options.max_jump_lines = 4;
  EXPECT_THROW(BuildBRep(with_lines, options), Failure);
}

TEST(ExactStage, CallsFromSeveralThreadsAgreeWithOne) {
  const Polyhedron box = Moved(MakeBox({30, 30, 30}), {30, 20, 220});
  const ExactScene scene = MakeExactScene({box}, TestPinhole());
  using Strings = std::set<std::array<std::string, 3>>;
  const Strings alone = VertexStrings(BuildBRep(scene.input).brep);
  std::vector<Strings> got(4);
  std::vector<std::string> checks(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < 3; ++k) {
        const ExactStageResult result = BuildBRep(scene.input);
        std::vector<int> face_of;
        const PolygonMesh mesh = BRepToMesh(result.brep, &face_of);
        checks[t] += CheckBRepMesh(result.brep, mesh, face_of);
        got[t] = VertexStrings(result.brep);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(got[t], alone) << t;
    EXPECT_EQ(checks[t], "") << t;
  }
}

TEST(ExactStage, OrthographicBoxToo) {
  Camera camera = OrthoCamera(200, 160, 0.5);  // cx 99.5, cy 79.5
  // Edges along the columns of a rational rotation (quaternion (2,1,1,1)),
  // times 3: integer corners, three faces seen.
  const Eigen::Vector3d e1(9, 18, -6), e2(-6, 9, 18), e3(18, -6, 9);
  std::vector<Eigen::Vector3d> corners;
  for (int k = 0; k < 8; ++k) {
    corners.push_back(Eigen::Vector3d(-10, -10, 100) + (k & 1) * e1 +
                      ((k >> 1) & 1) * e2 + ((k >> 2) & 1) * e3);
  }
  const Polyhedron tilted = MakeConvexHull(corners);
  const ExactScene scene = MakeExactScene({tilted}, camera);
  const ExactStageResult result = BuildBRep(scene.input);
  ExpectValid(scene, result);
  EXPECT_EQ(result.brep.faces.size(), 3u);
  std::vector<Eigen::Vector3d> seen;
  for (const auto& [o, v, unused] : scene.visible_vertices) {
    seen.push_back(tilted.vertices[v]);
  }
  EXPECT_EQ(VertexStrings(result.brep), IntegerStrings(seen));
}

TEST(ExactStage, LPrismHasANonConvexFaceAndAConcaveEdge) {
  const Polyhedron l = Moved(
      MakePrism({{0, 0}, {30, 0}, {30, 10}, {10, 10}, {10, 30}, {0, 30}}, 20),
      {-45, -40, 210});
  const ExactScene scene = MakeExactScene({l}, TestPinhole());
  ASSERT_EQ(scene.input.faces.size(), 5u);  // the front and four walls
  const ExactStageResult result = BuildBRep(scene.input);
  ExpectValid(scene, result);
  const BRep& brep = result.brep;
  ASSERT_EQ(brep.faces.size(), 5u);
  int six = 0;
  for (const BRepFace& face : brep.faces)
    six += face.outer.vertices.size() == 6;
  EXPECT_EQ(six, 1);  // the L
  EXPECT_EQ(CountKind(brep, EdgeKind::kConcaveRoof), 1);
  EXPECT_EQ(CountKind(brep, EdgeKind::kConvexRoof), 6);
  std::vector<Eigen::Vector3d> seen;
  for (const auto& [o, v, unused] : scene.visible_vertices) {
    seen.push_back(l.vertices[v]);
  }
  EXPECT_EQ(VertexStrings(brep), IntegerStrings(seen));
}

TEST(ExactStage, PyramidApexIsOneVertexOfFourFaces) {
  const Polyhedron pyramid = MakeConvexHull({{-30, -30, 230},
                                             {30, -30, 230},
                                             {30, 30, 230},
                                             {-30, 30, 230},
                                             {0, 0, 190}});
  const ExactScene scene = MakeExactScene({pyramid}, TestPinhole());
  ASSERT_EQ(scene.input.faces.size(), 4u);
  const ExactStageResult result = BuildBRep(scene.input);
  ExpectValid(scene, result);
  const BRep& brep = result.brep;
  EXPECT_EQ(VertexStrings(brep), IntegerStrings(pyramid.vertices));
  EXPECT_EQ(CountKind(brep, EdgeKind::kConvexRoof), 4);
  EXPECT_EQ(CountKind(brep, EdgeKind::kJump), 4);
  for (const BRepFace& face : brep.faces) {
    EXPECT_EQ(face.outer.vertices.size(), 3u);
  }
}

TEST(ExactStage, NearlyMeetingPlanesAreSnappedToOneApex) {
  const Polyhedron pyramid = MakeConvexHull({{-30, -30, 230},
                                             {30, -30, 230},
                                             {30, 30, 230},
                                             {-30, 30, 230},
                                             {0, 0, 190}});
  ExactScene scene = MakeExactScene({pyramid}, TestPinhole());
  ASSERT_EQ(scene.input.faces.size(), 4u);
  // The face with the fewest pixels moved by a tenth of a pixel footprint
  // (0.38 at the apex): four corners of three planes each, 0.03 apart.
  auto fewest =
      std::min_element(scene.input.faces.begin(), scene.input.faces.end(),
                       [](const auto& a, const auto& b) {
                         return a.pixel_count < b.pixel_count;
                       });
  fewest->d += 0.04 * fewest->normal_cam.norm();
  const ExactStageResult result = BuildBRep(scene.input);
  EXPECT_EQ(result.snapped_planes, 1);
  const BRep& brep = result.brep;
  EXPECT_EQ(brep.vertices.size(), 5u);  // one apex, not four
  EXPECT_EQ(brep.edges.size(), 8u);
  for (const BRepFace& face : brep.faces) {
    EXPECT_EQ(face.outer.vertices.size(), 3u);
  }
  EXPECT_EQ(VertexStrings(brep).count({"0", "0", "190"}), 1u);
  std::vector<int> face_of;
  const PolygonMesh mesh = BRepToMesh(brep, &face_of);
  EXPECT_EQ(CheckBRepMesh(brep, mesh, face_of), "");
  // Without snapping the four corners stay apart.
  ExactStageOptions no_snap;
  no_snap.snap_px = 0;
  EXPECT_GT(BuildBRep(scene.input, no_snap).brep.vertices.size(), 5u);
}

TEST(ExactStage, ThroughHoleGivesAFaceWithAHole) {
  const Polyhedron frame =
      Moved(MakeExtrusion({{-30, -30}, {30, -30}, {30, 30}, {-30, 30}},
                          {{{-12, -12}, {-12, 12}, {12, 12}, {12, -12}}}, 30),
            {0, 0, 200});
  const ExactScene scene = MakeExactScene({frame}, TestPinhole());
  ASSERT_EQ(scene.input.faces.size(), 5u);  // the front and four walls
  const ExactStageResult result = BuildBRep(scene.input);
  ExpectValid(scene, result);
  const BRep& brep = result.brep;
  int with_hole = 0;
  for (const BRepFace& face : brep.faces) {
    if (face.holes.empty()) continue;
    ++with_hole;
    EXPECT_EQ(face.outer.vertices.size(), 4u);
    EXPECT_EQ(face.holes[0].vertices.size(), 4u);
  }
  EXPECT_EQ(with_hole, 1);
  // Written as simple convex polygons, cut along edges between the face's
  // own vertices; a valid Surface_mesh.
  std::vector<int> face_of;
  const PolygonMesh mesh = BRepToMesh(brep, &face_of);
  EXPECT_GT(mesh.faces.size(), brep.faces.size());
  EXPECT_EQ(CheckBRepMesh(brep, mesh, face_of), "");
  EXPECT_EQ(brep.vertices.size(), 12u);
  EXPECT_EQ(CountKind(brep, EdgeKind::kConvexRoof), 4);   // the hole's rim
  EXPECT_EQ(CountKind(brep, EdgeKind::kConcaveRoof), 4);  // its corners
  EXPECT_EQ(CountKind(brep, EdgeKind::kJump), 8);
  std::vector<Eigen::Vector3d> seen;
  for (const auto& [o, v, unused] : scene.visible_vertices) {
    seen.push_back(frame.vertices[v]);
  }
  EXPECT_EQ(VertexStrings(brep), IntegerStrings(seen));
}

TEST(ExactStage, OccludedFacesEndAtTheOccludersOutline) {
  const Polyhedron back = Moved(MakeBox({60, 40, 40}), {0, 0, 300});
  const Polyhedron front = Moved(MakeBox({20, 20, 20}), {15, 15, 200});
  const ExactScene scene = MakeExactScene({back, front}, TestPinhole());
  const ExactStageResult result = BuildBRep(scene.input);
  ExpectValid(scene, result);
  EXPECT_EQ(result.brep.faces.size(), scene.input.faces.size());
  // The front box is whole; its corners are exact.
  const std::set<std::array<std::string, 3>> vertices =
      VertexStrings(result.brep);
  for (const auto& [o, v, unused] : scene.visible_vertices) {
    if (o != 1) continue;
    EXPECT_EQ(vertices.count(*IntegerStrings({front.vertices[v]}).begin()), 1u);
  }
}

// Faces one and two of in, their pixel counts from its labels, adjacent
// across a border of the given kind.
void SetTwoAdjacentFaces(ExactStageInput::Face one, ExactStageInput::Face two,
                         BorderKind kind, ExactStageInput* in) {
  for (int l : in->labels) {
    one.pixel_count += l == one.label;
    two.pixel_count += l == two.label;
  }
  in->faces = {one, two};
  RegionAdjacency adjacency;
  adjacency.label_a = std::min(one.label, two.label);
  adjacency.label_b = std::max(one.label, two.label);
  adjacency.kind = kind;
  in->adjacency = {adjacency};
}

// A strip three pixels wide (face 2, z = 200) from column first_u on,
// behind a nearer face 1 (z = 100) below it; their border is v = 20 + 0.2 u
// (pixel centres on it are face 1's). The strip's far edge, against no
// data, is a jump line half a pixel beyond its pixels.
ExactStageInput StripBehindANearerFace(int first_u) {
  const int w = 120, h = 60;
  ExactStageInput in;
  in.camera = OrthoCamera(w, h);
  in.width = w;
  in.height = h;
  in.labels.assign(w * h, 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double border = 20.0 + 0.2 * u;
      in.labels[v * w + u] = v >= border                         ? 1
                             : v >= border - 3.0 && u >= first_u ? 2
                                                                 : 0;
    }
  }
  ExactStageInput::Face near_face, far_face;
  near_face.label = 1;
  near_face.d = -100.0;
  far_face.label = 2;
  far_face.d = -200.0;
  SetTwoAdjacentFaces(near_face, far_face, BorderKind::kJump, &in);
  in.adjacency[0].border_pixels = w - first_u;
  ExactStageInput::Line far_edge;
  far_edge.line_uv = {0.2, -1.0, 16.5};
  far_edge.face_label = 2;
  in.jump_lines = {far_edge};
  return in;
}

// The strip's pixels its B-rep face covers when rendered back, and the
// pixels left of column 39 it covers; the mesh must be valid.
std::pair<int, int> StripSeen(const ExactStageInput& in,
                              const ExactStageOptions& options = {}) {
  const ExactStageResult result = BuildBRep(in, options);
  std::vector<int> face_of_polygon;
  const PolygonMesh mesh = BRepToMesh(result.brep, &face_of_polygon);
  EXPECT_EQ(CheckBRepMesh(result.brep, mesh, face_of_polygon), "");
  const std::vector<int> back = RenderBRepLabels(result.brep, in.camera);
  std::pair<int, int> seen(0, 0);
  for (size_t i = 0; i < in.labels.size(); ++i) {
    if (back[i] == 0 || result.brep.faces[back[i] - 1].region_label != 2) {
      continue;
    }
    if (in.labels[i] == 2) ++seen.first;
    if (static_cast<int>(i) % in.width < 39) ++seen.second;
  }
  return seen;
}

// As a stair's tread behind the step before it: the Hough line of the
// nearer face's outline can cross the band of close parallel edges at a
// slightly wrong angle, within a few pixels of much of the border. The
// line fitted to the border still bounds both faces, so the strip keeps
// its whole length.
TEST(ExactStage, StripBesideAJumpLineThatCrossesItKeepsItsLength) {
  ExactStageInput in = StripBehindANearerFace(0);
  // The near face's outline at 1/30 too shallow a slope, crossing the strip
  // (within 3 pixels of the border for three quarters of it).
  ExactStageInput::Line crossing;
  crossing.line_uv = {0.2 - 1.0 / 30.0, -1.0, 19.5};
  crossing.face_label = 1;
  in.jump_lines.push_back(crossing);
  EXPECT_GE(StripSeen(in).first, in.faces[1].pixel_count * 95 / 100);
}

// The strip beginning a third of the way along, against missing data, in
// an edge too short for any line: its cell runs on along its lines to the
// image border. Arranged again with its pixel box, it ends where its pixels
// do.
TEST(ExactStage, StripEndingWithNoLineOfItsOwnEndsAtItsPixels) {
  const ExactStageInput in = StripBehindANearerFace(40);
  const auto [own, beyond] = StripSeen(in);
  EXPECT_GE(own, in.faces[1].pixel_count * 95 / 100);
  EXPECT_EQ(beyond, 0);
  // Without the box the strip reaches over the missing data to the border.
  ExactStageOptions no_box;
  no_box.box_below_coverage = 0.0;
  no_box.box_above_foreign = 1e9;
  EXPECT_GE(StripSeen(in, no_box).second, 60);
}

// A triangle (face 2, z = 100) at the image's left edge, with no jump line,
// in front of face 1 (z = 200) all around it, or of unlabelled pixels: its
// border there is straight only in two stretches, its two free sides.
// Each stretch's line bounds it, so its B-rep face covers its pixels and
// hardly any others; without them (and without border lines at all) its
// pixel box leaves it a rectangle over face 1, or, with nothing around it,
// its one cell is the whole image, too little of it its own to keep.
ExactStageInput TriangleOn(int surround) {
  const int w = 100, h = 60;
  ExactStageInput in;
  in.camera = OrthoCamera(w, h);
  in.width = w;
  in.height = h;
  in.labels.assign(w * h, surround);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      // Below v = 10, left of the line from (60, 10) to (0, 50).
      if (v >= 10 && 40.0 * u + 60.0 * v <= 3000.0) in.labels[v * w + u] = 2;
    }
  }
  ExactStageInput::Face back, front;
  back.label = 1;
  back.d = -200.0;
  front.label = 2;
  front.d = -100.0;
  for (int l : in.labels) {
    back.pixel_count += l == 1;
    front.pixel_count += l == 2;
  }
  in.faces = {front};
  if (surround == 1) {
    in.faces.push_back(back);
    RegionAdjacency adjacency;
    adjacency.label_a = 1;
    adjacency.label_b = 2;
    adjacency.kind = BorderKind::kJump;
    in.adjacency = {adjacency};
  }
  return in;
}

// Face 2's pixels its B-rep face covers, and the others it covers.
std::pair<int, int> TriangleSeen(const ExactStageInput& in,
                                 const ExactStageOptions& options) {
  const ExactStageResult result = BuildBRep(in, options);
  std::vector<int> face_of_polygon;
  const PolygonMesh mesh = BRepToMesh(result.brep, &face_of_polygon);
  EXPECT_EQ(CheckBRepMesh(result.brep, mesh, face_of_polygon), "");
  const std::vector<int> back = RenderBRepLabels(result.brep, in.camera);
  std::pair<int, int> own_and_other(0, 0);
  for (size_t i = 0; i < in.labels.size(); ++i) {
    const int f = back[i];
    if (f == 0 || result.brep.faces[f - 1].region_label != 2) continue;
    ++(in.labels[i] == 2 ? own_and_other.first : own_and_other.second);
  }
  return own_and_other;
}

TEST(ExactStage, FaceWithoutJumpLinesIsBoundedByItsBorderStretches) {
  for (int surround : {1, 0}) {
    const ExactStageInput in = TriangleOn(surround);
    const int pixels = in.faces[0].pixel_count;
    const auto [own, other] = TriangleSeen(in, ExactStageOptions());
    EXPECT_GE(own, pixels * 95 / 100) << surround;
    EXPECT_LE(other, pixels * 3 / 100) << surround;
    ExactStageOptions no_border_lines;
    no_border_lines.min_border_line_samples = 0;
    const auto [own_without, other_without] = TriangleSeen(in, no_border_lines);
    EXPECT_TRUE(own_without < pixels / 2 || other_without >= pixels / 5)
        << surround << ": " << own_without << " own, " << other_without
        << " other";
  }
}

// A wall (face 2, Z = 150) standing on a floor (face 1, Y + Z = 170.5,
// which it meets at v = 50), a trapezoid in the image whose slanted sides
// and top pass in front of the floor, with no jump lines: part of their
// border follows the roof line, the rest is a jump. The rest's stretches
// bound the wall, so its B-rep face is the trapezoid, not its pixel box.
TEST(ExactStage, BorderPartRoofPartJumpGetsItsJumpStretches) {
  const int w = 100, h = 60;
  ExactStageInput in;
  in.camera = OrthoCamera(w, h);
  in.width = w;
  in.height = h;
  in.labels.assign(w * h, 1);
  for (int v = 30; v < 50; ++v) {
    for (int u = 0; u < w; ++u) {
      const double inset = 10.0 + 0.75 * (50 - v);
      if (u >= inset && u <= w - 1 - inset) in.labels[v * w + u] = 2;
    }
  }
  ExactStageInput::Face floor, wall;
  floor.label = 1;
  floor.normal_cam = Eigen::Vector3d(0, 1, 1);
  floor.d = -170.5;
  wall.label = 2;
  wall.d = -150.0;
  SetTwoAdjacentFaces(floor, wall, BorderKind::kBoth, &in);
  const int pixels = in.faces[1].pixel_count;
  const auto [own, other] = TriangleSeen(in, ExactStageOptions());
  EXPECT_GE(own, pixels * 95 / 100);
  EXPECT_LE(other, pixels * 3 / 100);
}

}  // namespace
}  // namespace rangebrep::testing
