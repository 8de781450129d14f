// Internal to src/geom/: the exact numbers of the exact stage (solid/ uses
// its exact rounding too). Includes CGAL, so only geom/ and solid/ .cc files
// include it (DESIGN.md: CGAL stays out of public headers).
#ifndef RANGEBREP_GEOM_EXACT_GEOMETRY_H_
#define RANGEBREP_GEOM_EXACT_GEOMETRY_H_

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <array>
#include <map>
#include <string>
#include <vector>

#include "geom/cgal_lock.h"
#include "rangebrep/camera.h"
#include "rangebrep/exact_stage.h"

namespace rangebrep::geom {

using Kernel = CGAL::Epeck;
using FT = Kernel::FT;
using Point2 = Kernel::Point_2;
using Line2 = Kernel::Line_2;
using Point3 = Kernel::Point_3;

// A face's plane n . X + d = 0, exact, oriented so that the sensor is on
// its positive side (the outward normal points at the camera).
struct ExactPlane {
  FT nx, ny, nz, d;
  FT Eval(const Point3& p) const {
    return nx * p.x() + ny * p.y() + nz * p.z() + d;
  }
};

// The camera as exact numbers: a pixel (u, v) sees the ray X(t) =
// t * ((u - cx) / fx, (v - cy) / fy, 1) (pinhole, t = Z) or
// ((u - cx) s, (v - cy) s, t) (orthographic). Along such a ray a plane's
// n . X(t) + d is alpha(u, v) t + beta(u, v), with alpha and beta affine in
// (u, v) and one of them constant, so the image of a plane-plane
// intersection is a line (thesis 3.2.7, exactly).
struct ExactCamera {
  bool pinhole = true;
  FT cx, cy, fx, fy, pixel_size;
  explicit ExactCamera(const Camera& camera);
  // Coefficients (a, b, c) of alpha and beta: a u + b v + c.
  std::array<FT, 3> Alpha(const ExactPlane& plane) const;
  std::array<FT, 3> Beta(const ExactPlane& plane) const;
  // The image line where two planes meet; false if they meet in no line
  // seen by the camera (parallel, or their line is along a ray).
  bool RoofLine(const ExactPlane& a, const ExactPlane& b, Line2* line) const;
  // The point of `plane` seen at image point uv; false if the ray misses it
  // (parallel) or meets it behind the sensor.
  bool BackProject(const ExactPlane& plane, const Point2& uv,
                   Point3* point) const;
};

// Index into input.faces of each face label.
std::map<int, int> FaceIndexOfLabel(const ExactStageInput& input);

ExactPlane MakeExactPlane(const ExactStageInput::Face& face,
                          const ExactCamera& camera);

// Clusters of four or more planes meeting at almost one point (within
// options.snap_px pixel footprints): the three best supported fix the exact
// point, the others are moved along their normals through it when that
// moves them by at most max(snap_rms_factor * rms, snap_px footprints).
// Returns how many planes moved.
int SnapPlaneClusters(const ExactStageInput& input,
                      const ExactStageOptions& options,
                      std::vector<ExactPlane>* planes);

enum class LineKind { kRoof, kJump, kBorder };

// A candidate boundary line in the image, shared by the faces it may bound.
struct CandidateLine {
  Line2 line;
  LineKind kind = LineKind::kJump;
  int face_a = -1;  // roof: the two faces (indices into input.faces)
  int face_b = -1;
  int jump = -1;  // jump: index into input.jump_lines, -1 for a border fit
  // Roof: where the regions' border supports it ("compare"), image points.
  std::array<Eigen::Vector2d, 2> extent = {Eigen::Vector2d::Zero(),
                                           Eigen::Vector2d::Zero()};
  // Roof: the sign of a u + b v + c on face_a's side along the extent (its
  // pixels and face_b's there say which), 0 if they do not tell.
  int side_a = 0;
};

struct CandidateLines {
  std::vector<CandidateLine> lines;
  std::vector<std::vector<int>> per_face;  // line indices, per input face
  // The sides of the pixel box of faces that need one (AddPixelBoxLines),
  // per input face.
  std::vector<std::vector<int>> box_per_face;
};

// Roof lines of roof-adjacent faces, jump lines of the face and of the
// faces beside it, and the image border (thesis 3.2.7 "combine", but only
// between adjacent regions, DESIGN.md). The first four lines are the image
// border.
CandidateLines MakeCandidateLines(const ExactStageInput& input,
                                  const std::vector<ExactPlane>& planes,
                                  const ExactCamera& camera,
                                  const ExactStageOptions& options);

// Each face's pixel bounding box (inclusive; u1 < 0 for none), in one pass
// over the labels.
struct PixelBox {
  int u0, v0, u1, v1;
};
std::vector<PixelBox> FaceBoxes(const ExactStageInput& input);

// The rectangle along the principal axes of each listed face's pixels,
// margin_px beyond their outermost centres, as four jump lines of that face
// (into box_per_face). Its own lines may leave a cell of a thin face open
// along its length, reaching far through other faces' ground: where the
// face ends against missing data or behind a nearer face in an edge too
// short for the Hough transform, nothing else closes it.
void AddPixelBoxLines(const ExactStageInput& input,
                      const std::vector<PixelBox>& boxes,
                      const std::vector<int>& faces, double margin_px,
                      CandidateLines* lines);

// Where a roof line ends at the outline, the jump lines of its two faces
// that cut it within options.snap_px of each other (near their ends) are
// turned about their far ends to pass through the midpoint of the two cuts,
// so the roof line and both jump lines meet in one exact point (the snap of
// DESIGN.md "unification", for the jump lines' viewing planes).
void SnapJumpLines(const ExactStageInput& input,
                   const ExactStageOptions& options, CandidateLines* lines);

// One kept component of a face's arrangement: loops as image points, CCW
// seen from the sensor for the outer one, CW for holes; line[k] is the
// candidate line the edge from point k to point k + 1 lies on.
struct ImageLoop {
  std::vector<Point2> points;
  std::vector<int> line;
};
struct ImageFace {
  ImageLoop outer;
  std::vector<ImageLoop> holes;
};
struct FaceArrangement {
  std::vector<ImageFace> components;
  // Kept cells across one of its roof lines when no other faces' unions
  // were given to check them against: a point inside one beside the line,
  // and the face on the line's other side.
  struct Contested {
    Point2 inside;
    int other;
  };
  std::vector<Contested> contested;
  int cells = 0;
  int kept_cells = 0;
  int covered_pixels = 0;  // the face's pixels in its kept cells
  int foreign_pixels = 0;  // the other pixels there (others', unlabelled)
  std::vector<CandidateVertex> vertices;
};

// Whether an image point lies inside a face's kept union.
bool Covers(const std::vector<ImageFace>& components, const Point2& point);

// How a face is arranged beyond its candidate lines. claimed, when given,
// holds every face's components from a first pass: a kept cell across a
// roof line that the face on the other side covers beside the line's
// middle (strict: or near either end) is dropped. boxed: the face's pixel
// box lines join its candidates.
struct ArrangeRules {
  const std::vector<std::vector<ImageFace>>* claimed = nullptr;
  bool strict = false;
  bool boxed = false;
};

// The face's exact Arrangement_2 of its candidate lines, cells kept by the
// support of the face's pixels ("compare"), their union's loops.
FaceArrangement ArrangeFace(const ExactStageInput& input, int face,
                            const PixelBox& box, const CandidateLines& lines,
                            const ExactStageOptions& options,
                            const ArrangeRules& rules = {});

// The exact value of x as "p/q" (or "p") in lowest terms, and rounded once
// to the nearest double.
std::string ExactString(const FT& x);
double RoundToNearest(const FT& x);

}  // namespace rangebrep::geom

#endif  // RANGEBREP_GEOM_EXACT_GEOMETRY_H_
