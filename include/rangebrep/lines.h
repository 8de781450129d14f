// Symbolic jump edges: straight lines through the jump edge map by a Hough
// transform (thesis 3.2.2), each assigned to the face it bounds (3.2.6).
#ifndef RANGEBREP_LINES_H_
#define RANGEBREP_LINES_H_

#include <Eigen/Core>
#include <vector>

#include "rangebrep/edges.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/segment.h"

namespace rangebrep {

// Lines are voted for as rho = u cos(theta) + v sin(theta), theta in
// [0, 180) degrees: (cos(theta), sin(theta)) is the line's normal, which is
// the depth gradient's direction at its pixels.
struct HoughOptions {
  double theta_step_deg = 1.0;  // 180 / theta_step_deg cells, rounded
  double rho_step = 1.0;        // pixels
  // A pixel votes only for directions within this of its Sobel gradient
  // direction, modulo 180 degrees (gradient-guided voting, thesis 3.2.2), and
  // only such pixels can belong to a line. >= 90, or an empty
  // JumpEdgeMap::direction: unguided, every pixel votes for every theta.
  double direction_window_deg = 10.0;
  // Thesis table 3.3: cells with more than votes_threshold votes, whose
  // neighbourhood (+-neighbourhood cells in rho and theta) sums to more
  // than sum_threshold, are lines. 0 = automatic, from min_pixels:
  // votes_threshold = min_pixels / 2 - 1 and sum_threshold =
  // (2 * neighbourhood + 1) * min_pixels / 2 (a pixel votes once per theta).
  // The cells kept are also local maxima of the neighbourhood sum over the
  // same neighbourhood (non-maximum suppression), and more than
  // votes_threshold of their voters must lie on one stretch of the line
  // (gaps of at most max_gap_pixels + 2).
  int votes_threshold = 0;
  int neighbourhood = 1;
  int sum_threshold = 0;
  int min_pixels = 8;  // a line needs at least this many pixels of its own
  // Jump pixels near a line whose projections onto it are more than this
  // apart split it into runs (the thesis's start and end point per line).
  // Any jump pixel bridges a gap (e.g. where another edge crosses).
  double max_gap_pixels = 4;
  // Pixels this close to a line belong to it: a Sobel band up to
  // 2 * max_distance_px wide is one line through its centre.
  double max_distance_px = 2.0;
  // Once a line is accepted, the direction-compatible jump pixels this close
  // to it (along its extent) can start no other line, so a wider band, or
  // its stray pixels, give no second, parallel line. 0 = only its own pixels.
  double suppress_distance_px = 3.5;
  double min_length_px = 3.0;  // start to end; shorter runs are blobs
  void Check() const;          // throws std::invalid_argument naming the field
};

struct JumpLine {
  // a*u + b*v + c = 0 with a^2 + b^2 = 1: vertical lines need no special
  // case (DESIGN.md, "c*y = a*x + b" of thesis 4.2 in normalised form).
  // DetectJumpLines orients (a, b) along the pixels' mean depth gradient, so
  // a*u + b*v + c < 0 on the near (occluding) side and > 0 on the far side.
  Eigen::Vector3d line_uv = Eigen::Vector3d::Zero();
  // End points, on the line, the projections of its extreme pixels;
  // end_uv - start_uv points along (-b, a).
  Eigen::Vector2d start_uv = Eigen::Vector2d::Zero();
  Eigen::Vector2d end_uv = Eigen::Vector2d::Zero();
  // Jump pixels of the line, row-major indices, ordered from start to end.
  // Every jump pixel belongs to at most one line.
  std::vector<int> pixels;
  // Votes of its Hough cell when it was taken, before the refit (stronger
  // lines' pixels no longer voting).
  int votes = 0;
  double rms_px = 0.0;        // total-least-squares refit residual, pixels
  int face_label = 0;         // region it bounds (LabelJumpLines), 0 = none
  double face_support = 0.0;  // LabelJumpLines: share of samples for it
};

// Gradient-guided rho-theta Hough transform with the two-step threshold of
// thesis table 3.3, then per accepted cell: the jump pixels near its line,
// split at gaps into runs, each run refitted by total least squares (and its
// pixels recollected around the refit line until it settles). Cells are
// taken strongest first (neighbourhood sum, then votes, then cell index); an
// accepted line's pixels stop voting and join no other line (Herman's
// method, thesis 2.1.2), so one edge gives one line; a second round finds
// lines a stronger one's votes hid. Returned in that order, the runs of one
// cell from start to end. Deterministic. Uses pixels with is_jump == 1 and
// a finite direction. Thread-safe; each thread keeps its accumulator (a few
// MB for 512 x 512) between calls. Throws std::invalid_argument if the map's
// arrays do not match its size or a side exceeds 32767 pixels.
std::vector<JumpLine> DetectJumpLines(const JumpEdgeMap& jumps,
                                      const HoughOptions& options = {});

struct JumpLabelOptions {
  // Sample every step_px along the line (thesis: "each mth point"), half a
  // step in from its ends.
  double step_px = 2.0;
  // Look this far either side of the line (perpendicular) for the two
  // surfaces: the first valid pixel with a region label from probe_px out to
  // max_probe_px (pixels next to a jump are often unlabelled), else the
  // first valid pixel.
  double probe_px = 2.5;
  double max_probe_px = 6.0;
  // A sample supports a face when the near side (smaller Z; or the only
  // valid side) is that face, its point lies within fit_rms_factor * the
  // region's rms_residual + fit_footprints pixel footprints of the face's
  // plane, and the far side's point (if valid) does not: a far point on the
  // near face's plane means no depth jump there.
  double fit_rms_factor = 3.0;
  double fit_footprints = 1.0;
  // A line bounds the face that is on the near side at most samples when at
  // least this share of all its samples support that face.
  double min_support = 0.6;
  // A line no face reaches min_support on is split into the runs of
  // consecutive samples that support one face, those of at least this many
  // samples each bounding that face (one image line along the outline of
  // several faces).
  int min_run_samples = 5;
  // Such a piece is fitted again to its own pixels (at least 8) when they
  // lie nearer that line than the whole one by more than this, rms, in
  // pixels: edges of several faces nearly, not exactly, on one image line
  // (a pinhole view) each get their own; collinear ones (an orthographic
  // block) keep the fit to all their pixels.
  double piece_refit_px = 0.25;
  void Check() const;  // throws std::invalid_argument naming the field
};

// Assigns each line to the one face it bounds (the nearer surface at the
// jump, whose points fit the line's near side best); lines that fit no face
// are dropped as noise (thesis figure 3.11), and so are false jumps whose two
// sides are the same plane. A line along several faces' outlines is split
// into one piece per face (JumpLabelOptions::min_run_samples). Returns the
// kept lines and pieces, in input order, with face_label and face_support
// set. Throws std::invalid_argument if the grid
// and segmentation sizes differ.
std::vector<JumpLine> LabelJumpLines(const PointGrid& grid,
                                     const Segmentation& segmentation,
                                     std::vector<JumpLine> lines,
                                     const JumpLabelOptions& options = {});

}  // namespace rangebrep

#endif  // RANGEBREP_LINES_H_
