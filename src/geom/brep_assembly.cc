// The exact stage end to end (DESIGN.md "exact stage"): exact planes and
// candidate lines, one arrangement per face, then the B-rep: a vertex is an
// exact point, so faces that meet there share it by equality, not by an
// epsilon (thesis 3.2.9's unification).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "geom/exact_geometry.h"
#include "geom/rounded_loops.h"
#include "rangebrep/errors.h"

namespace rangebrep {

const char* VertexClassName(VertexClass c) {
  switch (c) {
    case VertexClass::kValidI:
      return "valid I";
    case VertexClass::kOutside:
      return "outside";
    case VertexClass::kInside:
      return "inside";
    case VertexClass::kOnEdge:
      return "on an edge";
    case VertexClass::kValidII:
      return "valid II";
  }
  return "?";
}

void ExactStageInput::Check() const {
  camera.Check();
  if (width <= 0 || height <= 0 || width != camera.width ||
      height != camera.height) {
    throw std::invalid_argument(
        "exact stage: image size " + std::to_string(width) + "x" +
        std::to_string(height) + " does not match the camera");
  }
  if (labels.size() != static_cast<size_t>(width) * height) {
    throw std::invalid_argument("exact stage: labels do not match the size");
  }
  std::map<int, int> seen;
  for (const Face& face : faces) {
    if (face.label <= 0 || !seen.emplace(face.label, 0).second) {
      throw std::invalid_argument("exact stage: face label " +
                                  std::to_string(face.label) +
                                  " is not positive or not unique");
    }
    if (!face.normal_cam.allFinite() || !std::isfinite(face.d) ||
        face.normal_cam.squaredNorm() == 0) {
      throw std::invalid_argument("exact stage: face " +
                                  std::to_string(face.label) +
                                  " has no finite plane");
    }
  }
  for (const Line& line : jump_lines) {
    if (!line.line_uv.allFinite() || !line.start_uv.allFinite() ||
        !line.end_uv.allFinite() ||
        (line.line_uv.x() == 0 && line.line_uv.y() == 0)) {
      throw std::invalid_argument("exact stage: a jump line is not a line");
    }
  }
}

void ExactStageOptions::Check() const {
  if (min_cell_pixels < 0) {
    throw std::invalid_argument("exact stage: min_cell_pixels < 0");
  }
  if (!(min_cell_share >= 0 && min_cell_share <= 1)) {
    throw std::invalid_argument("exact stage: min_cell_share not in [0, 1]");
  }
  if (border_gap_px < 0 || border_gap_px > 100) {
    throw std::invalid_argument("exact stage: border_gap_px not in [0, 100]");
  }
  if (!(roof_support_px > 0 && roof_support_px <= 100)) {
    throw std::invalid_argument("exact stage: roof_support_px not in (0, 100]");
  }
  if (!(min_roof_support >= 0 && min_roof_support <= 1)) {
    throw std::invalid_argument("exact stage: min_roof_support not in [0, 1]");
  }
  if (min_border_line_samples < 0) {
    throw std::invalid_argument("exact stage: min_border_line_samples < 0");
  }
  if (!(line_reach_px >= 0)) {
    throw std::invalid_argument("exact stage: line_reach_px < 0");
  }
  if (!(snap_rms_factor >= 0 && snap_rms_factor <= 100)) {
    throw std::invalid_argument("exact stage: snap_rms_factor not in [0, 100]");
  }
  if (!(corner_reach_px >= 0 && corner_reach_px <= 100)) {
    throw std::invalid_argument("exact stage: corner_reach_px not in [0, 100]");
  }
  if (!(snap_px >= 0 && snap_px <= 100)) {
    throw std::invalid_argument("exact stage: snap_px not in [0, 100]");
  }
  if (!(box_below_coverage >= 0 && box_below_coverage <= 1)) {
    throw std::invalid_argument(
        "exact stage: box_below_coverage not in [0, 1]");
  }
  if (!(box_above_foreign >= 0) || !(box_min_gain >= 0)) {
    throw std::invalid_argument(
        "exact stage: box_above_foreign or box_min_gain < 0");
  }
  if (!(box_margin_px >= 0 && box_margin_px <= 100)) {
    throw std::invalid_argument("exact stage: box_margin_px not in [0, 100]");
  }
  if (max_faces < 1 || max_jump_lines < 0) {
    throw std::invalid_argument(
        "exact stage: max_faces < 1 or max_jump_lines < 0");
  }
}

namespace geom {
namespace {

struct LessXyz {
  bool operator()(const Point3& a, const Point3& b) const {
    return CGAL::compare_xyz(a, b) == CGAL::SMALLER;
  }
};

// A loop as global vertex ids and the candidate line of each edge.
struct IdLoop {
  std::vector<int> vertices;
  std::vector<int> lines;
};
struct IdFace {
  int input_face = 0;
  std::vector<IdLoop> loops;  // outer first
};

class Assembler {
 public:
  Assembler(const ExactStageInput& input, const ExactCamera& camera,
            const std::vector<ExactPlane>& planes, const CandidateLines& lines)
      : input_(input), camera_(camera), planes_(planes), lines_(lines) {}

  // False (and nothing added) if a corner of the face is not in front of
  // the camera on its plane.
  bool AddFace(int input_face, const ImageFace& face) {
    IdFace out{input_face, {}};
    std::vector<const ImageLoop*> loops = {&face.outer};
    for (const ImageLoop& hole : face.holes) loops.push_back(&hole);
    std::vector<std::pair<Point3, Point2>> added;
    for (const ImageLoop* loop : loops) {
      IdLoop ids;
      for (size_t k = 0; k < loop->points.size(); ++k) {
        Point3 p;
        if (!camera_.BackProject(planes_[input_face], loop->points[k], &p)) {
          return false;
        }
        added.emplace_back(p, loop->points[k]);
        ids.vertices.push_back(-1 - static_cast<int>(added.size() - 1));
        ids.lines.push_back(loop->line[k]);
      }
      out.loops.push_back(std::move(ids));
    }
    // The B-rep's image points are these rounded once: they must still
    // make simple loops (the mesh writer triangulates them).
    std::vector<std::vector<Eigen::Vector2d>> rounded;
    for (const ImageLoop* loop : loops) {
      rounded.emplace_back();
      for (const Point2& p : loop->points) {
        rounded.back().emplace_back(CGAL::to_double(p.x()),
                                    CGAL::to_double(p.y()));
      }
    }
    if (!RoundedLoopsAreSimple(rounded)) return false;
    for (IdLoop& loop : out.loops) {
      for (int& v : loop.vertices) {
        const auto& [p, uv] = added[-1 - v];
        v = Intern(p, uv);
      }
    }
    faces_.push_back(std::move(out));
    return true;
  }

  BRep Finish() {
    ConformRoofEdges();
    BRep brep;
    for (size_t v = 0; v < points_.size(); ++v) {
      BRepVertex vertex;
      for (int k = 0; k < 3; ++k) {
        vertex.exact_cam[k] = ExactString(points_[v][k]);
        vertex.point_cam[k] = RoundToNearest(points_[v][k]);
      }
      vertex.uv = {CGAL::to_double(uvs_[v].x()), CGAL::to_double(uvs_[v].y())};
      brep.vertices.push_back(vertex);
    }
    std::map<std::pair<int, int>, int> edge_of;
    for (size_t f = 0; f < faces_.size(); ++f) {
      const IdFace& face = faces_[f];
      const ExactStageInput::Face& in = input_.faces[face.input_face];
      BRepFace out;
      const ExactPlane& plane = planes_[face.input_face];
      const Eigen::Vector3d n(CGAL::to_double(plane.nx),
                              CGAL::to_double(plane.ny),
                              CGAL::to_double(plane.nz));
      out.normal_cam = n.normalized();
      out.d = CGAL::to_double(plane.d) / n.norm();
      out.region_label = in.label;
      out.pixel_count = in.pixel_count;
      out.rms_residual = in.rms_residual;
      for (size_t l = 0; l < face.loops.size(); ++l) {
        const IdLoop& ids = face.loops[l];
        BRepLoop loop;
        loop.vertices = ids.vertices;
        const size_t n_v = ids.vertices.size();
        for (size_t k = 0; k < n_v; ++k) {
          const int a = ids.vertices[k], b = ids.vertices[(k + 1) % n_v];
          const auto key = std::minmax(a, b);
          auto found = edge_of.find(key);
          if (found == edge_of.end()) {
            BRepEdge edge;
            edge.v0 = a;
            edge.v1 = b;
            edge.kind = Kind(face.input_face, ids.lines[k], a, b);
            edge.face_left = static_cast<int>(f);
            found =
                edge_of.emplace(key, static_cast<int>(brep.edges.size())).first;
            brep.edges.push_back(edge);
          } else {
            BRepEdge& edge = brep.edges[found->second];
            if (edge.v0 == b && edge.face_right < 0) {
              edge.face_right = static_cast<int>(f);
            }
          }
          loop.edges.push_back(found->second);
        }
        if (l == 0) {
          out.outer = std::move(loop);
        } else {
          out.holes.push_back(std::move(loop));
        }
      }
      brep.faces.push_back(std::move(out));
    }
    // A roof line's edge that only one face runs along is where that face
    // ends (the other face stops short of it): a jump.
    for (BRepEdge& edge : brep.edges) {
      const bool roof = edge.kind == EdgeKind::kConvexRoof ||
                        edge.kind == EdgeKind::kConcaveRoof;
      if (roof && edge.face_right < 0) edge.kind = EdgeKind::kJump;
    }
    return brep;
  }

 private:
  int Intern(const Point3& p, const Point2& uv) {
    const auto found = id_of_.find(p);
    if (found != id_of_.end()) return found->second;
    const int id = static_cast<int>(points_.size());
    id_of_.emplace(p, id);
    points_.push_back(p);
    uvs_.push_back(uv);
    return id;
  }

  // A roof edge is shared by the two faces that meet there, but each face's
  // arrangement has its own other lines, so one face may have a vertex on
  // the shared edge that the other lacks (where a jump line ends on it):
  // both get every vertex either has on that line, so the mesh is conforming.
  void ConformRoofEdges() {
    std::map<int, std::vector<int>> on_line;
    for (const IdFace& face : faces_) {
      for (const IdLoop& loop : face.loops) {
        for (size_t k = 0; k < loop.vertices.size(); ++k) {
          const int line = loop.lines[k];
          if (line < 0 || lines_.lines[line].kind != LineKind::kRoof) continue;
          on_line[line].push_back(loop.vertices[k]);
          on_line[line].push_back(
              loop.vertices[(k + 1) % loop.vertices.size()]);
        }
      }
    }
    for (auto& [line, ids] : on_line) {
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    }
    for (IdFace& face : faces_) {
      for (IdLoop& loop : face.loops) {
        IdLoop split;
        const size_t n = loop.vertices.size();
        for (size_t k = 0; k < n; ++k) {
          const int a = loop.vertices[k], b = loop.vertices[(k + 1) % n];
          const int line = loop.lines[k];
          split.vertices.push_back(a);
          split.lines.push_back(line);
          const auto found = on_line.find(line);
          if (found == on_line.end()) continue;
          std::vector<int> between;
          for (int c : found->second) {
            if (CGAL::collinear_are_strictly_ordered_along_line(
                    points_[a], points_[c], points_[b])) {
              between.push_back(c);
            }
          }
          std::sort(between.begin(), between.end(), [&](int x, int y) {
            return CGAL::has_smaller_distance_to_point(points_[a], points_[x],
                                                       points_[y]);
          });
          for (int c : between) {
            split.vertices.push_back(c);
            split.lines.push_back(line);
          }
        }
        loop = std::move(split);
      }
    }
  }

  // The kind of face input_face's loop edge a -> b on candidate line.
  EdgeKind Kind(int input_face, int line, int a, int b) const {
    if (line < 0) return EdgeKind::kJump;
    const CandidateLine& candidate = lines_.lines[line];
    if (candidate.kind == LineKind::kBorder) return EdgeKind::kBorder;
    if (candidate.kind == LineKind::kJump) return EdgeKind::kJump;
    // The loop runs CCW seen from the sensor, the side the outward normal
    // n points to, so n x (b - a) points from the edge into the face. The
    // edge is convex where that direction goes behind the other face's
    // plane (into the solid the other face bounds).
    const ExactPlane& here = planes_[input_face];
    const ExactPlane& there =
        planes_[candidate.face_a == input_face ? candidate.face_b
                                               : candidate.face_a];
    const Kernel::Vector_3 inward = CGAL::cross_product(
        Kernel::Vector_3(here.nx, here.ny, here.nz), points_[b] - points_[a]);
    const FT towards =
        there.nx * inward.x() + there.ny * inward.y() + there.nz * inward.z();
    return CGAL::is_negative(towards) ? EdgeKind::kConvexRoof
                                      : EdgeKind::kConcaveRoof;
  }

  const ExactStageInput& input_;
  const ExactCamera& camera_;
  const std::vector<ExactPlane>& planes_;
  const CandidateLines& lines_;
  std::map<Point3, int, LessXyz> id_of_;
  std::vector<Point3> points_;
  std::vector<Point2> uvs_;
  std::vector<IdFace> faces_;
};

// Where two faces overlap in the assembled B-rep: a point just inside the
// face labelled extra_label that one of other_labels covers too.
struct Overlap {
  int extra_label;
  std::vector<int> other_labels;
  Eigen::Vector2d beside_uv;
};

// Every loop of the B-rep's faces, with its face's region label.
template <typename Visit>
void ForEachLoop(const BRep& brep, Visit&& visit) {
  for (const BRepFace& face : brep.faces) {
    visit(face.region_label, face.outer);
    for (const BRepLoop& hole : face.holes) visit(face.region_label, hole);
  }
}

// Edges two faces' loops run along in the same direction: they overlap on
// its left (the image's v axis points down: left seen from the sensor is
// (d.y, -d.x)), at a point a 1/1024 of the edge's length from its middle.
void EdgesRunOneWay(const BRep& brep, std::vector<Overlap>* out) {
  std::map<std::pair<int, int>, int> face_of_edge;
  ForEachLoop(brep, [&](int label, const BRepLoop& loop) {
    const size_t n = loop.vertices.size();
    for (size_t k = 0; k < n; ++k) {
      const std::pair<int, int> edge(loop.vertices[k],
                                     loop.vertices[(k + 1) % n]);
      const auto [it, added] = face_of_edge.emplace(edge, label);
      if (added || it->second == label) continue;
      const Eigen::Vector2d& from = brep.vertices[edge.first].uv;
      const Eigen::Vector2d d = brep.vertices[edge.second].uv - from;
      out->push_back({label,
                      {it->second},
                      from + 0.5 * d + Eigen::Vector2d(d.y(), -d.x()) / 1024});
    }
  });
}

// Vertices whose corners close a fan around them and have corners besides:
// those lie in the fan's faces (the faces' angles there add up to more than
// a turn), and Surface_mesh cannot take such a vertex. The point is just
// inside the extra corner, along the sum of its edges' inward normals
// (inside whether the corner is convex or reflex).
void OverfullVertices(const BRep& brep, std::vector<Overlap>* out) {
  struct Corner {
    int label, from, to;
  };
  std::map<int, std::vector<Corner>> corners_at;
  ForEachLoop(brep, [&](int label, const BRepLoop& loop) {
    const size_t n = loop.vertices.size();
    for (size_t k = 0; k < n; ++k) {
      corners_at[loop.vertices[k]].push_back(
          {label, loop.vertices[(k + n - 1) % n], loop.vertices[(k + 1) % n]});
    }
  });
  for (const auto& [v, corners] : corners_at) {
    if (corners.size() < 4) continue;  // a fan of 3 and one more at least
    // The corner across each corner's outgoing edge comes in along it.
    std::map<int, size_t> coming_from;
    for (size_t c = 0; c < corners.size(); ++c) {
      coming_from.emplace(corners[c].from, c);
    }
    for (size_t start = 0; start < corners.size(); ++start) {
      std::vector<bool> in_fan(corners.size(), false);
      size_t c = start;
      size_t steps = 0;
      while (!in_fan[c] && steps++ < corners.size()) {
        in_fan[c] = true;
        const auto next = coming_from.find(corners[c].to);
        if (next == coming_from.end()) break;
        c = next->second;
      }
      if (c != start || !in_fan[c] || steps < 2) continue;  // no closed fan
      std::vector<int> fan_labels;
      for (size_t k = 0; k < corners.size(); ++k) {
        if (in_fan[k]) fan_labels.push_back(corners[k].label);
      }
      const Eigen::Vector2d& at = brep.vertices[v].uv;
      for (size_t k = 0; k < corners.size(); ++k) {
        if (in_fan[k]) continue;
        const Eigen::Vector2d in = at - brep.vertices[corners[k].from].uv;
        const Eigen::Vector2d go = brep.vertices[corners[k].to].uv - at;
        const Eigen::Vector2d inward =
            Eigen::Vector2d(in.y(), -in.x()).normalized() +
            Eigen::Vector2d(go.y(), -go.x()).normalized();
        if (!(inward.norm() > 0.0)) continue;
        const double reach = std::min(in.norm(), go.norm()) / 1024;
        out->push_back(
            {corners[k].label, fan_labels, at + reach * inward.normalized()});
      }
      break;  // one fan per vertex
    }
  }
}

std::vector<Overlap> FindOverlaps(const BRep& brep) {
  std::vector<Overlap> out;
  EdgesRunOneWay(brep, &out);
  OverfullVertices(brep, &out);
  return out;
}

// The region labels of the faces of the overlaps.
std::vector<int> OverlappingFaces(const std::vector<Overlap>& overlaps) {
  std::set<int> out;
  for (const Overlap& o : overlaps) {
    out.insert(o.extra_label);
    out.insert(o.other_labels.begin(), o.other_labels.end());
  }
  return std::vector<int>(out.begin(), out.end());
}

// Drops, for each place two faces still overlap, the components of the
// face with fewer pixels that cover it (the last resort that keeps faces
// from overlapping). Returns whether any went.
bool DropOverlappingComponents(const ExactStageInput& input,
                               const std::vector<Overlap>& overlaps,
                               std::vector<FaceArrangement>* arrangements) {
  const std::map<int, int> index_of_label = FaceIndexOfLabel(input);
  bool dropped = false;
  for (const Overlap& o : overlaps) {
    const Point2 point(o.beside_uv.x(), o.beside_uv.y());
    const int a = index_of_label.at(o.extra_label);
    // The first other face that covers the point (an edge's: its one).
    int b = -1;
    for (int label : o.other_labels) {
      const int f = index_of_label.at(label);
      if (f != a && Covers((*arrangements)[f].components, point)) {
        b = f;
        break;
      }
    }
    if (b < 0) continue;
    const int f =
        input.faces[a].pixel_count <= input.faces[b].pixel_count ? a : b;
    std::vector<ImageFace>& components = (*arrangements)[f].components;
    for (size_t k = components.size(); k-- > 0;) {
      if (!Covers({components[k]}, point)) continue;
      components.erase(components.begin() + k);
      dropped = true;
    }
  }
  return dropped;
}

}  // namespace
}  // namespace geom

ExactStageResult BuildBRep(const ExactStageInput& input,
                           const ExactStageOptions& options) {
  using namespace geom;
  const std::lock_guard<std::recursive_mutex> hold(CgalLock());
  input.Check();
  options.Check();
  if (static_cast<int64_t>(input.faces.size()) > options.max_faces ||
      static_cast<int64_t>(input.jump_lines.size()) > options.max_jump_lines) {
    throw Failure("the segmentation gives the exact stage " +
                  std::to_string(input.faces.size()) + " planes and " +
                  std::to_string(input.jump_lines.size()) +
                  " jump lines, more than it takes (" +
                  std::to_string(options.max_faces) + " and " +
                  std::to_string(options.max_jump_lines) +
                  "): is the image noise?");
  }
  const auto start = std::chrono::steady_clock::now();
  const ExactCamera camera(input.camera);
  std::vector<ExactPlane> planes;
  for (const ExactStageInput::Face& face : input.faces) {
    planes.push_back(MakeExactPlane(face, camera));
  }
  ExactStageResult result;
  result.snapped_planes = SnapPlaneClusters(input, options, &planes);
  CandidateLines lines = MakeCandidateLines(input, planes, camera, options);
  SnapJumpLines(input, options, &lines);
  for (const CandidateLine& line : lines.lines) {
    if (line.kind != LineKind::kRoof) continue;
    result.roof_lines.push_back(
        {input.faces[line.face_a].label, input.faces[line.face_b].label,
         Eigen::Vector3d(CGAL::to_double(line.line.a()),
                         CGAL::to_double(line.line.b()),
                         CGAL::to_double(line.line.c())),
         line.extent[0], line.extent[1]});
  }
  const std::vector<PixelBox> boxes = FaceBoxes(input);
  const int faces = static_cast<int>(input.faces.size());
  std::vector<FaceArrangement> arrangements;
  for (int f = 0; f < faces; ++f) {
    arrangements.push_back(ArrangeFace(input, f, boxes[f], lines, options));
  }
  // Faces whose kept cells miss some of their pixels, or take others', are
  // arranged again with their pixel box.
  std::vector<ArrangeRules> rules(faces);
  std::vector<int> unclosed;
  // (Kept so when the box's arrangement holds clearly more of the face's
  // pixels less the others: exact inputs, whose kept cells are the face,
  // keep their arrangement. Pixel centres on a line count on both sides.)
  auto support = [](const FaceArrangement& a) {
    return a.covered_pixels - a.foreign_pixels;
  };
  for (int f = 0; f < faces; ++f) {
    const double pixels = input.faces[f].pixel_count;
    if (arrangements[f].covered_pixels < options.box_below_coverage * pixels ||
        arrangements[f].foreign_pixels > options.box_above_foreign * pixels) {
      unclosed.push_back(f);
    }
  }
  AddPixelBoxLines(input, boxes, unclosed, options.box_margin_px, &lines);
  for (int f : unclosed) {
    ArrangeRules boxed;
    boxed.boxed = true;
    FaceArrangement again =
        ArrangeFace(input, f, boxes[f], lines, options, boxed);
    if (support(again) >
        support(arrangements[f]) +
            options.box_min_gain * input.faces[f].pixel_count) {
      arrangements[f] = std::move(again);
      rules[f] = boxed;
    }
  }
  // Faces that kept a cell across a roof line that the face on its other
  // side covers too are arranged again, with the others' unions to give
  // such cells away (rare: thin slivers).
  std::vector<std::vector<ImageFace>> claimed;
  for (const FaceArrangement& a : arrangements) claimed.push_back(a.components);
  for (int f = 0; f < faces; ++f) {
    bool overlaps = false;
    for (const FaceArrangement::Contested& cell : arrangements[f].contested) {
      overlaps = overlaps || Covers(claimed[cell.other], cell.inside);
    }
    if (overlaps) {
      rules[f].claimed = &claimed;
      arrangements[f] =
          ArrangeFace(input, f, boxes[f], lines, options, rules[f]);
    }
  }
  auto assemble = [&] {
    Assembler assembler(input, camera, planes, lines);
    result.faces.clear();
    for (int f = 0; f < faces; ++f) {
      const FaceArrangement& arrangement = arrangements[f];
      ExactStageResult::FaceReport report;
      report.label = input.faces[f].label;
      report.candidate_lines = static_cast<int>(lines.per_face[f].size());
      report.cells = arrangement.cells;
      report.kept_cells = arrangement.kept_cells;
      report.vertices = arrangement.vertices;
      for (const ImageFace& component : arrangement.components) {
        report.dropped_components += !assembler.AddFace(f, component);
      }
      result.faces.push_back(report);
    }
    return assembler.Finish();
  };
  result.brep = assemble();
  // Two faces that still run along one edge the same way overlap beside it
  // (a cell across a roof line that the other face covers only near one
  // end), and so do faces whose corners at a vertex add up to more than a
  // turn: those faces are arranged strictly, and the B-rep assembled again.
  const std::vector<int> overlapping =
      OverlappingFaces(FindOverlaps(result.brep));
  if (!overlapping.empty()) {
    const std::map<int, int> index_of_label = FaceIndexOfLabel(input);
    for (int label : overlapping) {
      const int f = index_of_label.at(label);
      rules[f].claimed = &claimed;
      rules[f].strict = true;
      arrangements[f] =
          ArrangeFace(input, f, boxes[f], lines, options, rules[f]);
    }
    result.brep = assemble();
    if (DropOverlappingComponents(input, FindOverlaps(result.brep),
                                  &arrangements)) {
      result.brep = assemble();
    }
  }
  result.milliseconds = std::chrono::duration<double, std::milli>(
                            std::chrono::steady_clock::now() - start)
                            .count();
  return result;
}

}  // namespace rangebrep
