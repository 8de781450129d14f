// Scoring a result (polygon mesh or label image) against a scene's ground
// truth (scenes/FORMAT.md, "How a reconstruction is scored"): the region
// metric of Hoover et al. (1996, IEEE PAMI 18(7)), normal angles, coverage,
// depth and corner errors, and the mesh's structure.
#ifndef RANGEBREP_EVAL_H_
#define RANGEBREP_EVAL_H_

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rangebrep/camera.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"

namespace rangebrep {

// ---------------------------------------------------------------------------
// The region metric of Hoover et al. 1996.

struct HooverOptions {
  // Overlap tolerance T; Hoover et al. define the metric for 0.5 < T <= 1
  // (above 0.5 no region can take part in two instances).
  double tolerance = 0.8;
  void Check() const;  // throws std::invalid_argument
};

struct RegionPair {
  int machine = 0;  // machine region label
  int truth = 0;    // true region label
  int64_t overlap = 0;
};

struct RegionGroup {
  int label = 0;            // the one region (true for over, machine for under)
  std::vector<int> others;  // the regions it is split into / merges, sorted
};

struct HooverResult {
  int truth_regions = 0;    // labels > 0 in truth at counted pixels
  int machine_regions = 0;  // labels > 0 in machine at counted pixels
  // Instances: correct pairs, true regions over-segmented, machine regions
  // under-segmenting, true regions missed, machine regions that are noise.
  int correct = 0;
  int over = 0;
  int under = 0;
  int missed = 0;
  int noise = 0;
  std::vector<RegionPair> correct_pairs;     // sorted by truth label
  std::vector<RegionGroup> over_segmented;   // label: the true region
  std::vector<RegionGroup> under_segmented;  // label: the machine region
  std::vector<int> missed_labels;            // sorted
  std::vector<int> noise_labels;             // sorted
  // Region sizes P_n and P_m: label -> counted pixels.
  std::map<int, int64_t> truth_sizes;
  std::map<int, int64_t> machine_sizes;
};

// Hoover et al.'s five categories, in their order (correct, over-, under-
// segmentation, then missed and noise for the rest), each region in at most
// one. Label 0 is "no region" in both images. A region's size is every
// counted pixel of its label, including those over the other image's 0 (as
// the SegComp compare tool counts). counted: empty = every pixel, else one
// value per pixel, 0 = ignore the pixel in both images. Throws
// std::invalid_argument on mismatched sizes or negative labels.
HooverResult CompareRegions(const std::vector<int>& truth,
                            const std::vector<int>& machine,
                            const std::vector<uint8_t>& counted,
                            const HooverOptions& options = {});

// ---------------------------------------------------------------------------
// Mesh structure.

struct MeshStructureOptions {
  // A face is degenerate if its area is at most this times the square of its
  // largest vertex distance (scale free, so it works in any units).
  double degenerate_area_ratio = 1e-10;
  void Check() const;  // throws std::invalid_argument
};

struct MeshStructure {
  int vertices = 0;
  int faces = 0;
  int edges = 0;              // undirected edges
  int boundary_edges = 0;     // used by one face (normal for visible faces)
  int nonmanifold_edges = 0;  // used by more than two faces
  int misoriented_edges = 0;  // used at least twice in the same direction
  int degenerate_faces = 0;   // < 3 distinct vertices or ~zero area
  // Largest distance of a face's vertex from the face's total-least-squares
  // plane, over the non-degenerate faces (scene units).
  double max_nonplanarity = 0.0;
};

// Vertices with exactly equal coordinates are taken as one, so a polygon
// soup is judged by its geometry, not by its index bookkeeping.
MeshStructure MeasureMeshStructure(const PolygonMesh& mesh,
                                   const MeshStructureOptions& options = {});

// ---------------------------------------------------------------------------
// A scene to score against.

enum class SceneKind { kSynthetic, kAbw, kLabelled };
enum class ResultKind { kMesh, kLabels };
// "synthetic", "abw", "labelled"
const char* SceneKindName(SceneKind kind);
const char* ResultKindName(ResultKind kind);  // "mesh", "labels"

struct EvalScene {
  SceneKind kind = SceneKind::kSynthetic;
  std::string name;        // the prefix, or the .range file
  std::string truth_path;  // labels.png or .gt-seg
  std::string depth_path;  // depth.png or .range; "" if absent
  Camera camera;
  int width = 0;
  int height = 0;
  std::vector<int> truth;        // per pixel: true region label, 0 = none
  std::vector<uint8_t> counted;  // per pixel: 1 = scored (ABW: has data)
  // Per pixel: the true surface's Z (synthetic: gt.off rendered noise-free;
  // ABW: the measured depth), NaN where there is none.
  std::vector<double> true_depth;
  // The measured range points (for plane fits to label images' regions);
  // empty when the scene has no depth file.
  std::vector<Eigen::Vector3d> points;
  std::vector<uint8_t> point_valid;
  // Unit outward normal of each true region (gt.json plane, or a total-least-
  // squares fit for ABW), oriented towards the sensor.
  std::map<int, Eigen::Vector3d> true_normals;
  std::vector<Eigen::Vector3d> corners;  // gt.json visible_corners xyz
};

struct EvalOptions {
  HooverOptions hoover;
  MeshStructureOptions mesh;
  // A visible corner is found if a result vertex lies within this many pixel
  // footprints (at the corner's depth) of it, in 3D.
  double corner_radius_px = 3.0;
  int64_t max_pixels = kDefaultMaxPixels;
  void Check() const;  // throws std::invalid_argument
};

// SCENE is a synthetic scene prefix (PREFIX.labels.png, .camera.json,
// .gt.json, .gt.off, and .depth.png if present; a path to one of these files
// is accepted too), a SegComp NAME.range with NAME.gt-seg beside it, or a
// labelled range image (PREFIX.depth.png, its camera and PREFIX.labels.png
// without a .gt.json, as the NYU frames: true planes fitted to the labelled
// points, pixels without a depth not scored).
// InputError on missing, bad or inconsistent files.
EvalScene LoadEvalScene(const std::string& scene,
                        const EvalOptions& options = {});

// ---------------------------------------------------------------------------
// The report.

struct EvalReport {
  std::string result_path;
  ResultKind result_kind = ResultKind::kMesh;
  std::string scene_name;
  SceneKind scene_kind = SceneKind::kSynthetic;
  double tolerance = 0.8;
  // Machine labels: each group of polygons that share edges and lie in one
  // plane is one region, numbered from 1 in order of its first polygon (a
  // mesh without coplanar neighbours: polygon f is label f + 1).
  HooverResult hoover;
  // Per correct pair (same order): angle between the result's and the true
  // normal in degrees; NaN if a plane could not be fitted (< 3 points).
  std::vector<double> pair_angles_deg;
  std::optional<double> angle_mean_deg;  // over the finite pair angles
  std::optional<double> angle_max_deg;
  int64_t true_pixels = 0;     // counted pixels with a true region
  int64_t covered_pixels = 0;  // ... of them where the result has a region
  std::optional<double> coverage;
  // |Z_result - Z_true| / footprint at Z_true, over counted pixels where
  // both exist; meshes only. Percentiles interpolate linearly.
  int64_t depth_pixels = 0;
  std::optional<double> depth_err_median_px;
  std::optional<double> depth_err_p95_px;
  int gt_corners = 0;
  int corners_found = 0;                     // meshes only
  std::optional<double> corner_recall;       // meshes with gt_corners > 0
  std::optional<double> corner_err_mean_px;  // over the corners found
  std::optional<MeshStructure> mesh;         // meshes only
};

EvalReport EvaluateMesh(const PolygonMesh& mesh, const EvalScene& scene,
                        const EvalOptions& options = {});
// labels: width * height values of the scene, 0 = unlabelled. Planes of the
// correct regions are fitted to the scene's range points (InputError if the
// scene has none).
EvalReport EvaluateLabels(const std::vector<int>& labels,
                          const EvalScene& scene,
                          const EvalOptions& options = {});
// The same, scoring the result's own plane normals (camera frame; label l
// has region_normals_cam[l - 1]) instead of planes fitted to its labelled
// pixels: how good the planes a segmentation outputs are.
EvalReport EvaluateLabels(
    const std::vector<int>& labels,
    const std::vector<Eigen::Vector3d>& region_normals_cam,
    const EvalScene& scene, const EvalOptions& options = {});

// RESULT is a mesh (OFF or PLY) or a label image (PNG, 16- or 8-bit; or a
// SegComp Sun rasterfile, regions >= 10 as in .gt-seg), told apart by
// content.
EvalReport Evaluate(const std::string& result, const std::string& scene,
                    const EvalOptions& options = {});

// One JSON object: result, result_kind, scene, scene_kind; hoover {tolerance,
// gt_regions, machine_regions, correct, over, under, missed, noise,
// angle_mean_deg, angle_max_deg, correct_pairs, over_segmented,
// under_segmented, missed_labels, noise_labels}; coverage, true_pixels,
// depth_pixels, depth_err_median_px, depth_err_p95_px, gt_corners,
// corners_found, corner_recall, corner_err_mean_px; vertices, faces, edges,
// boundary_edges, nonmanifold_edges, misoriented_edges, degenerate_faces,
// max_nonplanarity. What does not apply (e.g. depth for a label image) is
// null, so every key is always there.
std::string EvalReportToJson(const EvalReport& report, int indent = 2);

// The true objects of a synthetic scene's gt.json (closed polyhedra, camera
// frame) as one mesh, leaving out those named exclude_name (the floor slab,
// which is not an object; FORMAT.md); a face's holes are joined to its loop
// by cuts run once each way (as PolyhedraToMesh writes them; ScoreSolid
// takes them). InputError on a bad file.
PolygonMesh LoadTrueObjects(const std::string& gt_json,
                            const std::string& exclude_name = "floor");

}  // namespace rangebrep

#endif  // RANGEBREP_EVAL_H_
