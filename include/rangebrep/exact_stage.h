// The geometric half of the method (thesis 3.2.7-3.2.9, DESIGN.md "exact
// stage"): from region labels, planes, adjacency and jump lines to the
// B-rep of every visible face, with exact geometry and topology. Each plane
// enters the exact world (CGAL Epeck, inside src/geom/ only) once, as the
// exact value of its double coefficients.
#ifndef RANGEBREP_EXACT_STAGE_H_
#define RANGEBREP_EXACT_STAGE_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rangebrep/brep.h"
#include "rangebrep/camera.h"
#include "rangebrep/segment.h"

namespace rangebrep {

// What the exact stage reads: everything in the image frame of `camera`.
struct ExactStageInput {
  Camera camera;
  int width = 0;
  int height = 0;
  std::vector<int> labels;  // width * height, 0 = none, else a face's label
  struct Face {
    int label = 0;
    // n . X + d = 0, camera frame, any scale (tests give exact small
    // integers); the normal's side does not matter.
    Eigen::Vector3d normal_cam = Eigen::Vector3d::UnitZ();
    double d = 0.0;
    int pixel_count = 0;
    double rms_residual = 0.0;  // of the fit; 0 for exact planes
  };
  std::vector<Face> faces;
  std::vector<RegionAdjacency> adjacency;
  // Image lines where a face ends at a depth jump: a*u + b*v + c = 0 (any
  // scale), and the face it bounds (0 = unknown). The viewing plane through
  // such a line is, in the image, the line itself.
  struct Line {
    Eigen::Vector3d line_uv = Eigen::Vector3d::Zero();
    int face_label = 0;
    // Where its pixels start and end along it; equal: unknown, and the
    // line is not snapped (exact inputs, whose lines meet where they must).
    Eigen::Vector2d start_uv = Eigen::Vector2d::Zero();
    Eigen::Vector2d end_uv = Eigen::Vector2d::Zero();
  };
  std::vector<Line> jump_lines;
  void Check() const;  // throws std::invalid_argument naming what is wrong
};

struct ExactStageOptions {
  // A cell of a face's arrangement is judged by its own pixels when at
  // least this many pixel centres lie in it; smaller cells follow the
  // neighbour they share most border with (random scenes, corners found:
  // 12 pixels 0.8808, 8 0.8827, 5 0.8841, 3 0.8852, with 3% more vertices
  // on ABW at 3).
  int min_cell_pixels = 5;
  // A judged cell belongs to the face when at least this share of its
  // pixels carry the face's label, and no other label has more.
  double min_cell_share = 0.3;
  // "Compare" (thesis 3.2.7): the roof line of two adjacent regions is a
  // candidate only if at least min_roof_support of their border samples
  // (midpoints between a pixel of one and the next of the other along rows
  // and columns, at most border_gap_px unlabelled pixels apart) lie within
  // roof_support_px of it.
  int border_gap_px = 4;
  double roof_support_px = 3.0;
  double min_roof_support = 0.3;
  // Adjacent regions with no roof line along their border get the line
  // fitted to it when it has at least this many samples, all within 1.5
  // pixels of the line, and a border's straight stretches count
  // from this many samples within half a pixel (0 = neither). Random
  // scenes, corners found: 14 samples 0.861, 10 0.871, 5 0.881; at 4 an ABW
  // region was lost.
  int min_border_line_samples = 5;
  // A candidate line farther than this from every border pixel of a face,
  // not crossing it, is left out of that face's arrangement (0 = keep all).
  double line_reach_px = 8.0;
  // Where a roof line ends at the outline, each of its two faces has its
  // own jump line there; when they cut the roof line within snap_px of each
  // other (and near both lines' ends), both are turned about their other
  // ends to pass through the midpoint, so the two faces share one vertex.
  double snap_px = 2.0;
  // Four or more planes whose corners lie within snap_px pixel footprints
  // of each other are made to meet in one exact point: the three with the
  // most pixels fix it, each other moves along its normal, by at most
  // max(snap_rms_factor * its fit's rms, snap_px footprints).
  double snap_rms_factor = 3.0;
  // A boundary corner is valid I when a pixel of the face lies within this
  // many pixels of it.
  double corner_reach_px = 3.0;
  // A face whose kept cells hold less than box_below_coverage of its
  // pixels, or other pixels (others', unlabelled) more than
  // box_above_foreign times its pixel count, is arranged again with the
  // rectangle along its pixels' principal axes, box_margin_px beyond their
  // outermost centres, among its candidate lines, and kept so if that
  // holds more of its pixels less the others, by box_min_gain of its pixel
  // count. A thin face's cell may have
  // no line of its own to close it (it ends against missing data in an
  // edge too short for the Hough transform), and a face whose lines do not
  // all pass "compare" may reach beyond its pixels. (box_above_foreign on
  // random scenes, corners found: 0.1 0.8841, 0.05 0.8852, 0.03 0.8856 but
  // an ABW region lost.)
  double box_below_coverage = 0.9;
  double box_above_foreign = 0.05;
  double box_margin_px = 0.5;
  double box_min_gain = 0.01;
  // Bounds on the work handed to the exact stage: an input with more faces
  // (planes) or jump lines is refused (rangebrep::Failure saying so) before
  // anything is built. Real scenes have tens of faces and hundreds of
  // lines; a segmentation of pure noise on a large image may have tens of
  // thousands.
  int max_faces = 20000;
  int max_jump_lines = 200000;
  void Check() const;  // throws std::invalid_argument naming the field
};

// The thesis's five classes of candidate vertices (3.2.8), for the
// vertices of a face's arrangement: a corner of the kept boundary that the
// face's pixels reach (valid I) or that only the cells' support gives
// (valid II: the region stops short of it, e.g. beside a jump); a vertex
// where a boundary goes straight on (on an edge); one inside the face or
// outside it (dropped).
enum class VertexClass { kValidI, kOutside, kInside, kOnEdge, kValidII };
const char* VertexClassName(VertexClass c);

struct CandidateVertex {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  VertexClass kind = VertexClass::kOutside;
};

struct ExactStageResult {
  BRep brep;
  // Per face (ExactStageInput order): candidate lines and arrangement cells,
  // and how many cells were kept, for the debug output and tests.
  struct FaceReport {
    int label = 0;
    int candidate_lines = 0;
    int cells = 0;
    int kept_cells = 0;
    std::vector<CandidateVertex> vertices;  // of its arrangement, classed
    // Kept components left out of the B-rep because a corner of theirs is
    // not in front of the camera on the face's plane (a plane seen nearly
    // edge-on, whose cells reach past its horizon), or because their loops,
    // rounded to the B-rep's image points, are not simple polygons.
    int dropped_components = 0;
  };
  int snapped_planes = 0;  // planes moved to meet a cluster's point
  // Every roof line that passed "compare", with the stretch of it the two
  // regions' border supports (thesis 3.2.7).
  struct RoofLine {
    int label_a = 0;
    int label_b = 0;
    Eigen::Vector3d line_uv = Eigen::Vector3d::Zero();  // a u + b v + c = 0
    Eigen::Vector2d start_uv = Eigen::Vector2d::Zero();
    Eigen::Vector2d end_uv = Eigen::Vector2d::Zero();
  };
  std::vector<RoofLine> roof_lines;
  std::vector<FaceReport> faces;
  double milliseconds = 0.0;
};

ExactStageResult BuildBRep(const ExactStageInput& input,
                           const ExactStageOptions& options = {});

}  // namespace rangebrep

#endif  // RANGEBREP_EXACT_STAGE_H_
