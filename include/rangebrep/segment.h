// Planar regions, their planes and their adjacency (thesis 3.2.5).
#ifndef RANGEBREP_SEGMENT_H_
#define RANGEBREP_SEGMENT_H_

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "rangebrep/edges.h"
#include "rangebrep/noise_model.h"
#include "rangebrep/point_grid.h"

namespace rangebrep {

// n.X + d = 0 in the camera frame, n unit and pointing at the sensor.
struct Plane {
  Eigen::Vector3d normal_cam = Eigen::Vector3d::UnitZ();
  double d = 0.0;
  double SignedDistance(const Eigen::Vector3d& point_cam) const {
    return normal_cam.dot(point_cam) + d;
  }
};

struct Region {
  int label = 0;        // 1-based, the value in Segmentation::labels
  int pixel_count = 0;  // pixels in the final label image
  int fit_count = 0;    // pixels the plane was fitted to
  Plane plane;
  double rms_residual = 0.0;  // of the fit, along the normal, depth units
  Eigen::Vector3d centroid_cam = Eigen::Vector3d::Zero();
};

struct RegionOptions {
  // Seeds and growth use pixels with a normal that are neither jump nor roof
  // edges; a pixel joins a region when its normal is within angle_deg of the
  // region's running mean normal.
  double angle_deg = 10.0;
  // 3x3 erosions of the seeds before fitting (thesis 3.2.5.2). Off by
  // default: on the ABW images it lost more narrow faces than the fits
  // gained (the fits have a robust refit instead).
  int shrink_passes = 0;
  // Adjacent regions merge when one plane fits each of them with an rms at
  // most merge_rms_factor times that region's own (or the noise) ...
  double merge_rms_factor = 2.0;
  // ... or, for both, the rougher region's rms when it has at least this
  // share of the other's pixels (pieces of one warped face).
  double merge_peer_share = 0.25;
  // ... that rms counting up to this many noise sigmas.
  double merge_peer_max_sigmas = 3.0;
  // Adjacent regions merge when one plane explains both within the noise
  // (NoiseModel::PlanarLimit at this many standard deviations).
  double merge_significance = 2.5;
  // Regions grow over the pixels within this many sigmas of their plane,
  // sigma the larger of the fit's rms and the depth noise (the noise
  // model's at the region's depth, at least the image's robust estimate),
  // measured along the ray at the region's centroid.
  double grow_distance_sigmas = 5.0;
  // ... the fit's rms along the ray counting up to this many noise sigmas.
  double grow_max_rough_sigmas = 6.0;
  // Then grown pixels beside another region move to the one whose plane
  // they lie nearer, for this many passes.
  int border_passes = 2;
  // Robust refit: drop points farther than this many rms from the plane.
  double refit_sigmas = 2.5;
  int min_region_pixels = 0;  // 0 = automatic (from the image size)
  // Unlabelled pixels this close to a region join the one with the nearest
  // plane at the end, whatever the distance (mixed pixels, outliers).
  int fill_passes = 0;
  // Connected pixels no scale could seed become a region when one plane
  // fits them with an rms below this many noise sigmas (the noise model's
  // along the plane's normal there, at least the image's robust estimate;
  // 0: never).
  double leftover_rms_sigmas = 3.0;
  void Check() const;
};

struct Segmentation {
  int width = 0;
  int height = 0;
  std::vector<int> labels;                // 0 = none, else Region::label
  std::vector<int> labels_before_shrink;  // seeded at the coarsest scale
  std::vector<int> labels_shrunk;         // the pixels the planes fit
  std::vector<Region> regions;            // regions[k].label == k + 1
};

// The normals and roof edges at one window size.
struct SurfaceScale {
  int window = 0;
  NormalMap normals;
  RoofEdgeMap roofs;
};

// scales run coarse to fine: each seeds regions only where the coarser
// ones left pixels unlabelled.
Segmentation SegmentRegions(const PointGrid& grid, const JumpEdgeMap& jumps,
                            const NoiseModel& noise,
                            const std::vector<SurfaceScale>& scales,
                            const RegionOptions& options = {});

// Scale k of the coarse-to-fine scales, made when the regions come to it.
// For k > 0 its maps are read only where needed is 1 (the usable pixels the
// regions of the coarser scales leave uncovered), so they need be computed
// only there; for k = 0 needed is empty and every usable pixel is read. The
// scale must live until SegmentRegions returns.
using ScaleMaker = std::function<const SurfaceScale&(
    int k, const std::vector<uint8_t>& needed)>;

// The same with scale_count scales made by make, in order.
Segmentation SegmentRegions(const PointGrid& grid, const JumpEdgeMap& jumps,
                            const NoiseModel& noise, int scale_count,
                            const ScaleMaker& make,
                            const RegionOptions& options = {});

// Speckle pixels (FindSpeckle: wrong depths, missing data for the edge maps
// and the regions) join the region that holds most of their 8 neighbours,
// at least four, for up to passes rounds, so that runs a few pixels long
// fill from both ends: a label image says which face a pixel sees, and a
// wrong depth still sees one. Updates the regions' pixel counts.
void FillSpeckle(const std::vector<uint8_t>& speckle, int passes,
                 Segmentation* segmentation);

// Each region's plane fitted again (total least squares) to the pixels of
// its final label within sigmas times its fit's rms (at least a tenth of
// noise_sigma) of its plane: the regions' planes come from their shrunk
// cores, a few pixels of a thin face. Updates plane, rms, fit count and
// centroid; a region whose pixels fix no plane keeps its own.
void RefitRegionPlanes(const PointGrid& grid, double sigmas, double noise_sigma,
                       Segmentation* segmentation);

// Regions split along creases too shallow for the roof edges (a few
// degrees under noise), by model selection at the noise: a region that one
// plane does not explain within the noise (NoiseModel::PlanarLimit at
// significance, on all its points or on those within three noise limits)
// is split into the fewest planes, 2 to max_parts, that each explain their
// part, leave at least min_gain noise variances less residual a plane
// added, and meet each other at min_angle_deg or more (or at the bends the
// image's planarity hides at the region's extent, if larger). The parts
// come from bisecting k-means of the region's normals, refined by distance
// to their planes, each a single 4-connected piece of at least
// min_part_pixels. Parts are tried again for up to rounds rounds.
struct CreaseSplitOptions {
  bool enabled = true;
  int min_part_pixels = 100;
  double significance = 2.5;
  // A plane explains its points when at most this share of them lie beyond
  // three noise limits (mixed pixels at jumps) and the rest within one.
  // When no number of planes passes so, the share is not counted (what
  // lies beyond is the data's own, not a face a further plane finds).
  double max_outlier_share = 0.02;
  // A region is tried when one plane leaves its points within three noise
  // limits spread more than the noise does, or more than this share beyond.
  double candidate_outlier_share = 0.06;
  double min_gain = 25.0;
  double min_angle_deg = 1.0;
  int max_parts = 4;
  int rounds = 2;
  void Check() const;  // throws std::invalid_argument
};

// Splits the regions of segmentation that have such a crease; regions are
// numbered in scan order again. scales (coarse to fine): the parts are
// seeded from the coarsest normals whose window lies inside the region (they
// tell faces a degree apart), else from the finest (they see faces a few
// pixels wide). Returns how many regions were split (a region split in k
// counts k - 1).
int SplitCreasedRegions(const PointGrid& grid,
                        const std::vector<SurfaceScale>& scales,
                        const NoiseModel& noise,
                        const CreaseSplitOptions& options,
                        Segmentation* segmentation);

// Regions whose plane the noise leaves too uncertain to mean anything: the
// standard error of their normal, noise / sqrt(N l2) with N their valid
// pixels and l2 the smaller in-plane variance of their points (a strip is
// uncertain across), above max_normal_error_deg (0: keep all). Their pixels
// become unlabelled; the others keep their order, numbered from 1 again.
// Returns how many were dropped.
int DropMeaninglessRegions(const PointGrid& grid, const NoiseModel& noise,
                           double max_normal_error_deg,
                           Segmentation* segmentation);

enum class BorderKind { kRoof, kJump, kBoth };

struct RegionAdjacency {
  int label_a = 0;  // label_a < label_b
  int label_b = 0;
  BorderKind kind = BorderKind::kRoof;
  int border_pixels = 0;  // 4-neighbour pixel pairs along the shared border
};

struct AdjacencyOptions {
  // Regions separated by at most this many unlabelled pixels touch.
  int gap_pixels = 3;
  void Check() const;
};

// Which regions touch, and whether across a roof edge (their planes meet
// there) or a jump (a jump edge pixel, or a pixel without data, lies
// between them).
std::vector<RegionAdjacency> FindAdjacency(
    const PointGrid& grid, const JumpEdgeMap& jumps,
    const Segmentation& segmentation, const AdjacencyOptions& options = {});

// Two adjacent regions whose planes are within max_angle_deg meet on a line
// that the least change of either plane moves far (it is ill-conditioned):
// their fitted planes' intersection can lie pixels away from the border the
// pixels show. Where it misses a straight border (at least
// min_border_samples samples, their rms from the border's line at most
// max_border_rms_px) by more than min_offset_px on average, the region with
// fewer pixels takes the plane through the other's plane's line under the
// border that fits its points best, when that raises its rms by at most
// max_rms_rise_sigmas noise sigmas (else the larger region tries). Each
// region's plane moves at most once (thesis 3.2.7 compares the roof line
// with the border; this makes the two agree).
struct CreasePlaneOptions {
  bool enabled = true;
  double max_angle_deg = 12.0;
  int min_border_samples = 20;
  double max_border_rms_px = 2.0;
  double min_offset_px = 1.0;
  double max_rms_rise_sigmas = 0.5;
  void Check() const;  // throws std::invalid_argument
};

// Aligns segmentation's planes so (see CreasePlaneOptions; noise_sigma: the
// depth noise along the ray). Returns how many planes moved.
int AlignCreasePlanes(const PointGrid& grid,
                      const std::vector<RegionAdjacency>& adjacency,
                      double noise_sigma, const CreasePlaneOptions& options,
                      Segmentation* segmentation);

}  // namespace rangebrep

#endif  // RANGEBREP_SEGMENT_H_
