// One face's exact arrangement of its candidate lines, the cells its pixels
// support, and the loops of their union (thesis 3.2.7 "compare", 3.2.8 and
// 3.2.9, done on an Arrangement_2 instead of pairwise line intersections).
#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "geom/exact_geometry.h"

namespace rangebrep::geom {
namespace {

using SegmentTraits = CGAL::Arr_segment_traits_2<Kernel>;
// Each curve carries the candidate lines it lies on (-1: a side of the
// clipping rectangle inside the image), so an edge's line is known without
// exact tests.
using Traits = CGAL::Arr_consolidated_curve_data_traits_2<SegmentTraits, int>;
// Face data: -1 undecided, 0 not the face's, 1 the face's.
using Dcel = CGAL::Arr_face_extended_dcel<Traits, int>;
using Arrangement = CGAL::Arrangement_2<Traits, Dcel>;
using Segment2 = Kernel::Segment_2;
using Curve = Traits::Curve_2;
using Rect = Kernel::Iso_rectangle_2;

// Pixels whose centres lie in a convex cell: the face's own, all.
struct CellCount {
  int own = 0;
  int total = 0;
  // The largest count of any other label; counted only where the face's
  // own reach min_share of the total (elsewhere the cell is not the face's
  // whatever it is, and this is 0).
  int most_other = 0;
};

CellCount CountPixels(const ExactStageInput& input, int label,
                      Arrangement::Face_const_handle cell, double min_share,
                      std::vector<int>* other_counts) {
  std::vector<double> xs, ys;
  auto edge = cell->outer_ccb();
  do {
    xs.push_back(CGAL::to_double(edge->source()->point().x()));
    ys.push_back(CGAL::to_double(edge->source()->point().y()));
  } while (++edge != cell->outer_ccb());
  const int n = static_cast<int>(xs.size());
  const double y_min = *std::min_element(ys.begin(), ys.end());
  const double y_max = *std::max_element(ys.begin(), ys.end());
  CellCount count;
  // The rows' intervals with pixels of other labels, for most_other.
  struct Run {
    const int* first;
    const int* last;
  };
  std::vector<Run> mixed;
  const int v_begin = std::max(0, static_cast<int>(std::ceil(y_min)));
  const int v_end =
      std::min(input.height - 1, static_cast<int>(std::floor(y_max)));
  for (int v = v_begin; v <= v_end; ++v) {
    // Cells are convex (a line arrangement clipped to a rectangle): one
    // interval per row.
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int k = 0; k < n; ++k) {
      const double ya = ys[k], yb = ys[(k + 1) % n];
      const double xa = xs[k], xb = xs[(k + 1) % n];
      if (v < std::min(ya, yb) || v > std::max(ya, yb)) continue;
      if (ya == yb) {
        lo = std::min({lo, xa, xb});
        hi = std::max({hi, xa, xb});
      } else {
        const double x = xa + (v - ya) * (xb - xa) / (yb - ya);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    const int u_begin = std::max(0, static_cast<int>(std::ceil(lo)));
    const int u_end =
        std::min(input.width - 1, static_cast<int>(std::floor(hi)));
    if (u_end < u_begin) continue;
    const int* row = input.labels.data() + static_cast<size_t>(v) * input.width;
    // The face's own, in a loop that vectorises.
    int own = 0;
    for (int u = u_begin; u <= u_end; ++u) own += row[u] == label;
    count.total += u_end - u_begin + 1;
    count.own += own;
    if (own < u_end - u_begin + 1)
      mixed.push_back({row + u_begin, row + u_end});
  }
  if (!(count.own >= min_share * count.total) || count.own == count.total) {
    return count;
  }
  std::vector<int> touched;
  for (const Run& run : mixed) {
    for (const int* p = run.first; p <= run.last; ++p) {
      const int l = *p;
      if (l != label && l > 0 && (*other_counts)[l]++ == 0) {
        touched.push_back(l);
      }
    }
  }
  for (int l : touched) {
    count.most_other = std::max(count.most_other, (*other_counts)[l]);
    (*other_counts)[l] = 0;
  }
  return count;
}

// Small cells take the state of the decided neighbours they share the most
// border with (outside the rectangle counts as not the face's).
void DecideSmallCells(Arrangement* arr) {
  for (int pass = 0; pass < 16; ++pass) {
    bool changed = false;
    for (auto cell = arr->faces_begin(); cell != arr->faces_end(); ++cell) {
      if (cell->data() != -1) continue;
      double length[2] = {0, 0};
      auto edge = cell->outer_ccb();
      do {
        const int state = edge->twin()->face()->data();
        if (state >= 0) {
          length[state] += std::sqrt(CGAL::to_double(CGAL::squared_distance(
              edge->source()->point(), edge->target()->point())));
        }
      } while (++edge != cell->outer_ccb());
      if (length[0] == 0 && length[1] == 0) continue;
      cell->set_data(length[1] > length[0] ? 1 : 0);
      changed = true;
    }
    if (!changed) break;
  }
  for (auto cell = arr->faces_begin(); cell != arr->faces_end(); ++cell) {
    if (cell->data() == -1) cell->set_data(0);
  }
}

// Where a cell of face i's arrangement meets one of its roof lines (i, j)
// from j's side: the other face, the midpoint of the edge there, and
// whether it is within the line's supported extent. Along the extent j
// lies on one side and i on the other (the pixels there say which).
struct Across {
  int other;
  int line;               // the roof line's id
  Point2 source, target;  // of the edge
  bool in_extent;
};
std::map<Arrangement::Face_handle, std::vector<Across>> CellsAcrossRoofLines(
    const CandidateLines& lines, int face, Arrangement* arr) {
  std::map<Arrangement::Face_handle, std::vector<Across>> across;
  for (auto edge = arr->edges_begin(); edge != arr->edges_end(); ++edge) {
    for (int id : edge->curve().data()) {
      if (id < 0) continue;
      const CandidateLine& line = lines.lines[id];
      if (line.kind != LineKind::kRoof || line.side_a == 0) continue;
      if (line.face_a != face && line.face_b != face) continue;
      const int own_side = line.face_a == face ? line.side_a : -line.side_a;
      // A halfedge's face is on its left: the sign of the line there is
      // that of its normal (a, b) against the direction turned left.
      const Kernel::Vector_2 d =
          edge->target()->point() - edge->source()->point();
      const int left_sign =
          CGAL::sign(line.line.b() * d.x() - line.line.a() * d.y());
      const auto far_side = left_sign == own_side ? edge->twin() : edge;
      if (far_side->face()->is_unbounded()) continue;
      const Point2 mid =
          CGAL::midpoint(edge->source()->point(), edge->target()->point());
      const Eigen::Vector2d mid_uv(CGAL::to_double(mid.x()),
                                   CGAL::to_double(mid.y()));
      const Eigen::Vector2d along = line.extent[1] - line.extent[0];
      const double t = along.dot(mid_uv - line.extent[0]);
      across[far_side->face()].push_back(
          {line.face_a == face ? line.face_b : line.face_a, id,
           edge->source()->point(), edge->target()->point(),
           t >= 0 && t <= along.squaredNorm()});
    }
  }
  return across;
}

// Whether point lies within reach_px of a roof line's supported extent.
bool NearExtent(const CandidateLine& line, const Point2& point,
                double reach_px) {
  const Eigen::Vector2d p(CGAL::to_double(point.x()),
                          CGAL::to_double(point.y()));
  const Eigen::Vector2d a = line.extent[0], b = line.extent[1];
  const Eigen::Vector2d ab = b - a;
  const double t =
      ab.squaredNorm() > 0
          ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0)
          : 0.0;
  return (a + t * ab - p).norm() <= reach_px;
}

// Whether a point lies strictly inside a simple loop (exact).
bool Inside(const ImageLoop& loop, const Point2& point) {
  return CGAL::bounded_side_2(loop.points.begin(), loop.points.end(), point,
                              Kernel()) == CGAL::ON_BOUNDED_SIDE;
}

}  // namespace

bool Covers(const std::vector<ImageFace>& components, const Point2& point) {
  auto inside = [&](const ImageLoop& loop) { return Inside(loop, point); };
  for (const ImageFace& component : components) {
    if (!inside(component.outer)) continue;
    bool in_hole = false;
    for (const ImageLoop& hole : component.holes) {
      in_hole = in_hole || inside(hole);
    }
    if (!in_hole) return true;
  }
  return false;
}

namespace {

// The line an edge lies on: the smallest id of its curve's lines (several
// when candidate lines overlap there), -1 for none.
int EdgeLine(Arrangement::Halfedge_const_handle edge) {
  int best = -1;
  for (int id : edge->curve().data()) {
    if (id >= 0 && (best < 0 || id < best)) best = id;
  }
  return best;
}

// The loop of a CCB as image points, without the vertices where it goes
// straight on (two edges on one line: a removed line crossed there),
// reversed into the sensor's orientation (the image's v axis points down).
// ids: the arrangement vertex of each point, to find where the loop
// passes a vertex twice.
ImageLoop ReadLoop(Arrangement::Ccb_halfedge_const_circulator first,
                   std::vector<const void*>* ids) {
  std::vector<Arrangement::Vertex_const_handle> vertices;
  std::vector<int> lines;
  auto edge = first;
  do {
    vertices.push_back(edge->source());
    lines.push_back(EdgeLine(edge));
  } while (++edge != first);
  // A vertex the loop passes twice stays even where it goes straight on
  // (the loop touches itself there, SplitAtPinches cuts it).
  std::map<const void*, int> visits;
  for (const auto& vertex : vertices) ++visits[&*vertex];
  // Reversed: point k of the loop is followed by the edge that led into it.
  ImageLoop loop;
  ids->clear();
  const size_t n = vertices.size();
  for (size_t k = n; k-- > 0;) {
    const int in = lines[(k + n - 1) % n], out = lines[k];
    if (in == out && in >= 0 && visits[&*vertices[k]] == 1) continue;
    loop.points.push_back(vertices[k]->point());
    loop.line.push_back(in);
    ids->push_back(&*vertices[k]);
  }
  return loop;
}

// A loop that passes a vertex twice (the union of the kept cells pinched
// there: two lobes touching, or a hole touching the outline) as simple
// loops, cut at every such vertex. Each keeps its edges' lines.
std::vector<ImageLoop> SplitAtPinches(const ImageLoop& loop,
                                      const std::vector<const void*>& ids) {
  std::vector<ImageLoop> out;
  ImageLoop path;
  std::vector<const void*> path_ids;
  for (size_t k = 0; k < loop.points.size(); ++k) {
    const auto seen = std::find(path_ids.begin(), path_ids.end(), ids[k]);
    if (seen != path_ids.end()) {
      // The stretch since its first visit closes on itself.
      const size_t i = seen - path_ids.begin();
      ImageLoop piece;
      piece.points.assign(path.points.begin() + i, path.points.end());
      piece.line.assign(path.line.begin() + i, path.line.end());
      if (piece.points.size() >= 3) out.push_back(std::move(piece));
      path.points.resize(i);
      path.line.resize(i);
      path_ids.resize(i);
    }
    path.points.push_back(loop.points[k]);
    path.line.push_back(loop.line[k]);
    path_ids.push_back(ids[k]);
  }
  if (path.points.size() >= 3) out.push_back(std::move(path));
  return out;
}

// The orientation of a simple loop, at its lexicographically smallest
// point (a convex corner).
CGAL::Orientation LoopOrientation(const ImageLoop& loop) {
  const size_t n = loop.points.size();
  const size_t k = std::min_element(loop.points.begin(), loop.points.end()) -
                   loop.points.begin();
  return CGAL::orientation(loop.points[(k + n - 1) % n], loop.points[k],
                           loop.points[(k + 1) % n]);
}

// The components of a kept cell of the union: its outer loop and holes,
// each split at its pinches; loops turned like an outer one (clockwise in
// (u, v) once read: the arrangement's outer boundaries are counterclockwise)
// are components, the others holes of the one they lie in.
void ReadComponents(Arrangement::Face_const_handle cell,
                    std::vector<ImageFace>* out) {
  std::vector<ImageLoop> loops;
  std::vector<const void*> ids;
  ImageLoop whole = ReadLoop(cell->outer_ccb(), &ids);
  for (ImageLoop& piece : SplitAtPinches(whole, ids)) {
    loops.push_back(std::move(piece));
  }
  for (auto hole = cell->inner_ccbs_begin(); hole != cell->inner_ccbs_end();
       ++hole) {
    whole = ReadLoop(*hole, &ids);
    for (ImageLoop& piece : SplitAtPinches(whole, ids)) {
      loops.push_back(std::move(piece));
    }
  }
  const size_t first = out->size();
  std::vector<ImageLoop> holes;
  for (ImageLoop& loop : loops) {
    if (LoopOrientation(loop) == CGAL::CLOCKWISE) {
      out->push_back({std::move(loop), {}});
    } else {
      holes.push_back(std::move(loop));
    }
  }
  for (ImageLoop& hole : holes) {
    // The midpoint of an edge: no edge is on two loops.
    const Point2 inside = CGAL::midpoint(hole.points[0], hole.points[1]);
    size_t owner = first;
    for (size_t c = first; c < out->size(); ++c) {
      if (Inside((*out)[c].outer, inside)) {
        owner = c;
        break;
      }
    }
    if (owner < out->size()) (*out)[owner].holes.push_back(std::move(hole));
  }
}

// Whether a pixel of label lies within reach pixels of uv.
bool Reaches(const ExactStageInput& input, int label, const Eigen::Vector2d& uv,
             double reach) {
  const int u0 = std::max(0, static_cast<int>(std::floor(uv.x() - reach)));
  const int u1 =
      std::min(input.width - 1, static_cast<int>(std::ceil(uv.x() + reach)));
  const int v0 = std::max(0, static_cast<int>(std::floor(uv.y() - reach)));
  const int v1 =
      std::min(input.height - 1, static_cast<int>(std::ceil(uv.y() + reach)));
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      if (input.labels[static_cast<size_t>(v) * input.width + u] == label &&
          (Eigen::Vector2d(u, v) - uv).norm() <= reach) {
        return true;
      }
    }
  }
  return false;
}

// The thesis's vertex classes (3.2.8) for every vertex of the decided
// arrangement, before the union's inner edges go.
void ClassifyVertices(const ExactStageInput& input, int label,
                      const ExactStageOptions& options, const Arrangement& arr,
                      std::vector<CandidateVertex>* out) {
  out->clear();
  for (auto vertex = arr.vertices_begin(); vertex != arr.vertices_end();
       ++vertex) {
    bool kept = false, dropped = false;
    std::vector<int> boundary_lines;
    auto edge = vertex->incident_halfedges();
    do {
      const int here = edge->face()->data();
      kept |= here == 1;
      dropped |= here != 1;
      if (here != edge->twin()->face()->data()) {
        boundary_lines.push_back(EdgeLine(edge));
      }
    } while (++edge != vertex->incident_halfedges());
    CandidateVertex candidate;
    candidate.uv = {CGAL::to_double(vertex->point().x()),
                    CGAL::to_double(vertex->point().y())};
    if (boundary_lines.empty()) {
      candidate.kind =
          kept && !dropped ? VertexClass::kInside : VertexClass::kOutside;
    } else if (boundary_lines.size() == 2 &&
               boundary_lines[0] == boundary_lines[1]) {
      candidate.kind = VertexClass::kOnEdge;
    } else {
      candidate.kind =
          Reaches(input, label, candidate.uv, options.corner_reach_px)
              ? VertexClass::kValidI
              : VertexClass::kValidII;
    }
    out->push_back(candidate);
  }
}

// Arranges the face within rect; false if a kept cell reaches a side of
// rect that is not the image border (the rectangle was too small).
bool ArrangeIn(const ExactStageInput& input, int face,
               const CandidateLines& lines, const ExactStageOptions& options,
               const ArrangeRules& rules, const Rect& rect, const Rect& image,
               FaceArrangement* out) {
  const auto* claimed = rules.claimed;
  const bool strict = rules.strict;
  const int label = input.faces[face].label;
  std::vector<Curve> segments;
  for (int k = 0; k < 4; ++k) {
    // Side k runs from rect.vertex(k) to vertex(k + 1): top, right,
    // bottom, left; the image border's candidate lines are 0 left, 1 right,
    // 2 top, 3 bottom.
    const Segment2 side(rect.vertex(k), rect.vertex((k + 1) % 4));
    const Segment2 frame(image.vertex(k), image.vertex((k + 1) % 4));
    static constexpr int kBorderLine[4] = {2, 1, 3, 0};
    segments.emplace_back(
        side, side.supporting_line() == frame.supporting_line() ? kBorderLine[k]
                                                                : -1);
  }
  // Lines are cut a little outside rect, so their ends are not on its sides
  // (an end exactly on a side is a degenerate event the sweep settles with
  // exact numbers); the stubs outside lie in the unbounded face and go with
  // the inner edges below.
  const Rect wider(rect.min() - Kernel::Vector_2(2, 2),
                   rect.max() + Kernel::Vector_2(2, 2));
  std::vector<int> face_lines = lines.per_face[face];
  if (rules.boxed) {
    face_lines.insert(face_lines.end(), lines.box_per_face[face].begin(),
                      lines.box_per_face[face].end());
  }
  for (int id : face_lines) {
    if (lines.lines[id].kind == LineKind::kBorder) continue;
    const auto cut = CGAL::intersection(wider, lines.lines[id].line);
    if (!cut) continue;
    if (const Segment2* s = boost::get<Segment2>(&*cut)) {
      if (!s->is_degenerate()) segments.emplace_back(*s, id);
    }
  }
  Arrangement arr;
  CGAL::insert(arr, segments.begin(), segments.end());

  int max_label = 0;
  for (const ExactStageInput::Face& f : input.faces) {
    max_label = std::max(max_label, f.label);
  }
  std::vector<int> other_counts(max_label + 1, 0);
  out->cells = 0;
  std::map<Arrangement::Face_handle, std::pair<int, int>> pixel_counts;
  std::vector<Arrangement::Face_handle> all_own;  // small, only own pixels
  for (auto cell = arr.faces_begin(); cell != arr.faces_end(); ++cell) {
    if (cell->is_unbounded()) {
      cell->set_data(0);
      continue;
    }
    ++out->cells;
    const CellCount count =
        CountPixels(input, label, cell, options.min_cell_share, &other_counts);
    if (count.total > 0) pixel_counts[cell] = {count.own, count.total};
    if (count.total < options.min_cell_pixels) {
      cell->set_data(-1);
      if (count.total > 0 && count.own == count.total) all_own.push_back(cell);
    } else {
      const bool own = count.own >= options.min_cell_share * count.total &&
                       count.own >= count.most_other;
      cell->set_data(own ? 1 : 0);
    }
  }
  // Small cells have too few pixels to say whose they are; across a roof
  // line the line says it.
  const auto across = CellsAcrossRoofLines(lines, face, &arr);
  for (const auto& [cell, places] : across) {
    for (const Across& place : places) {
      if (place.in_extent && cell->data() == -1) cell->set_data(0);
    }
  }
  // A cell across two of the face's roof lines where they meet at its
  // corner, near where both are supported, is the wedge opposite the
  // face's at a vertex of three faces (fitted planes put the vertex a
  // little off the pixels' corner, and the face's pixels may reach into
  // that wedge): the other two faces' ground, never this face's.
  for (const auto& [cell, places] : across) {
    if (cell->data() == 0) continue;
    bool opposite = false;
    for (size_t i = 0; i < places.size() && !opposite; ++i) {
      for (size_t j = i + 1; j < places.size() && !opposite; ++j) {
        const Across& p = places[i];
        const Across& q = places[j];
        if (p.line == q.line) continue;
        for (const Point2& corner : {p.source, p.target}) {
          if (corner != q.source && corner != q.target) continue;
          opposite =
              opposite ||
              (NearExtent(lines.lines[p.line], corner, options.line_reach_px) &&
               NearExtent(lines.lines[q.line], corner, options.line_reach_px));
        }
      }
    }
    if (opposite) cell->set_data(0);
  }
  // A small cell on the face's side of its lines whose every pixel is the
  // face's is the face's: a corner where a jump line meets a roof line is
  // otherwise cut off by a chord of some other line passing near it.
  for (const Arrangement::Face_handle cell : all_own) {
    if (cell->data() == -1) cell->set_data(1);
  }
  DecideSmallCells(&arr);
  // A kept cell across a roof line where the face on the other side keeps
  // the ground beside the line too (its arrangement has no line through the
  // sliver, so its cell there is larger) would make the faces overlap and
  // share that edge in one direction: it goes to the other face. A kept
  // cell across where the other face is not stays: a region may wrap round
  // the end of the other face.
  out->contested.clear();
  for (const auto& [cell, places] : across) {
    if (cell->data() != 1) continue;
    // Cells are convex: the mean of the corners is inside, and so is a
    // point a little way from an edge's midpoint towards it.
    FT u(0), v(0);
    int n = 0;
    auto edge = cell->outer_ccb();
    do {
      u += edge->source()->point().x();
      v += edge->source()->point().y();
      ++n;
    } while (++edge != cell->outer_ccb());
    const Point2 centre(u / n, v / n);
    // Beside the edge's middle; strict, also near both ends (the other face
    // may cover only part of it; then the whole cell goes).
    for (const Across& place : places) {
      for (const FT& t :
           strict ? std::vector<FT>{FT(1) / 64, FT(1) / 2, FT(63) / 64}
                  : std::vector<FT>{FT(1) / 2}) {
        const Point2 on = place.source + (place.target - place.source) * t;
        const Point2 beside = on + (centre - on) / FT(1024);
        if (claimed == nullptr) {
          out->contested.push_back({beside, place.other});
        } else if (Covers((*claimed)[place.other], beside)) {
          cell->set_data(0);
        }
      }
    }
  }

  // A kept cell on a side of rect inside the image: rect was too small.
  for (auto edge = arr.edges_begin(); edge != arr.edges_end(); ++edge) {
    if (edge->face()->data() == edge->twin()->face()->data()) continue;
    if (EdgeLine(edge) < 0) return false;
  }

  out->kept_cells = 0;
  out->covered_pixels = 0;
  out->foreign_pixels = 0;
  for (const auto& [cell, count] : pixel_counts) {
    if (cell->data() != 1) continue;
    out->covered_pixels += count.first;
    out->foreign_pixels += count.second - count.first;
  }
  for (auto cell = arr.faces_begin(); cell != arr.faces_end(); ++cell) {
    out->kept_cells += cell->data() == 1;
  }
  ClassifyVertices(input, label, options, arr, &out->vertices);
  // The union of the kept cells: drop every edge with the same state on
  // both sides.
  std::vector<Arrangement::Halfedge_handle> inner;
  for (auto edge = arr.edges_begin(); edge != arr.edges_end(); ++edge) {
    if (edge->face()->data() == edge->twin()->face()->data()) {
      inner.push_back(edge);
    }
  }
  for (auto edge : inner) arr.remove_edge(edge);

  out->components.clear();
  for (auto cell = arr.faces_begin(); cell != arr.faces_end(); ++cell) {
    if (cell->data() == 1) ReadComponents(cell, &out->components);
  }
  return true;
}

}  // namespace

std::vector<PixelBox> FaceBoxes(const ExactStageInput& input) {
  int max_label = 0;
  for (const ExactStageInput::Face& f : input.faces) {
    max_label = std::max(max_label, f.label);
  }
  std::vector<PixelBox> by_label(max_label + 1,
                                 {input.width, input.height, -1, -1});
  for (int v = 0; v < input.height; ++v) {
    const int* row = input.labels.data() + static_cast<size_t>(v) * input.width;
    for (int u = 0; u < input.width; ++u) {
      const int l = row[u];
      if (l <= 0 || l > max_label) continue;
      PixelBox& box = by_label[l];
      box.u0 = std::min(box.u0, u);
      box.u1 = std::max(box.u1, u);
      box.v0 = std::min(box.v0, v);
      box.v1 = std::max(box.v1, v);
    }
  }
  std::vector<PixelBox> out;
  for (const ExactStageInput::Face& f : input.faces)
    out.push_back(by_label[f.label]);
  return out;
}

FaceArrangement ArrangeFace(const ExactStageInput& input, int face,
                            const PixelBox& box, const CandidateLines& lines,
                            const ExactStageOptions& options,
                            const ArrangeRules& rules) {
  FaceArrangement out;
  if (box.u1 < 0) return out;  // no pixels
  const Rect image(Point2(-0.5, -0.5),
                   Point2(input.width - 0.5, input.height - 0.5));
  // First within the face's bounding box and a margin (most cells of the
  // arrangement of the whole image are far from the face), then, if the
  // face reaches the margin, within a wider one, then in the whole image.
  const int size = std::max(box.u1 - box.u0, box.v1 - box.v0);
  for (const int margin : {std::max(8, size / 4), std::max(24, size)}) {
    const Rect near(Point2(std::max(box.u0 - margin, 0) - 0.5,
                           std::max(box.v0 - margin, 0) - 0.5),
                    Point2(std::min(box.u1 + margin, input.width - 1) + 0.5,
                           std::min(box.v1 + margin, input.height - 1) + 0.5));
    if (ArrangeIn(input, face, lines, options, rules, near, image, &out)) {
      return out;
    }
  }
  ArrangeIn(input, face, lines, options, rules, image, image, &out);
  return out;
}

}  // namespace rangebrep::geom
