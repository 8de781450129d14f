// The low-level half of the method (thesis 3.2.1-3.2.6) in one call: from a
// PointGrid to planar regions with planes, their adjacency and the labelled
// jump lines, keeping every intermediate map for the debug pictures.
#ifndef RANGEBREP_SEGMENTATION_H_
#define RANGEBREP_SEGMENTATION_H_

#include <vector>

#include "rangebrep/despeckle.h"
#include "rangebrep/edges.h"
#include "rangebrep/lines.h"
#include "rangebrep/noise_model.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/segment.h"

namespace rangebrep {

struct SegmentationOptions {
  DespeckleOptions despeckle;
  NoiseModelOptions noise;
  // Rounds of FillSpeckle after the regions (0: speckle stays unlabelled).
  int speckle_fill_passes = 3;
  // RefitRegionPlanes on the final regions: points within this many rms of
  // a region's plane (0: the planes of the shrunk cores stay).
  double final_refit_sigmas = 2.0;
  // Then regions with a shallow crease split (on the finest scale's
  // normals).
  CreaseSplitOptions crease_split;
  // Then regions whose normal the noise leaves more uncertain than this
  // (degrees; DropMeaninglessRegions) are left unlabelled (0: none).
  double max_normal_error_deg = 1.2;
  // And the planes of a shallow crease made to meet on its border.
  CreasePlaneOptions crease_planes;
  JumpEdgeOptions jumps;
  // Normals and roof edges at each of these windows, coarse to fine
  // (normals.window is replaced by each in turn). The 3-pixel window seeds
  // faces 4 to 8 pixels wide, which the 7-pixel one gives only a line of
  // seeds whose plane is free to turn about it (on 1,309 random scenes:
  // large faces 0.914 -> 0.923 correct, corners 0.80 -> 0.83).
  std::vector<int> normal_windows = {15, 7, 3};
  NormalOptions normals;
  RoofEdgeOptions roofs;
  RegionOptions regions;
  AdjacencyOptions adjacency;
  DataBorderOptions data_border;  // jump pixels for Hough where data ends
  HoughOptions hough;
  JumpLabelOptions jump_labels;
  void Check() const;
};

struct SegmentationTimings {
  double despeckle_ms = 0, jumps_ms = 0, normals_ms = 0, roofs_ms = 0,
         regions_ms = 0, adjacency_ms = 0, hough_ms = 0, jump_labels_ms = 0;
  double TotalMs() const {
    return despeckle_ms + jumps_ms + normals_ms + roofs_ms + regions_ms +
           adjacency_ms + hough_ms + jump_labels_ms;
  }
};

struct SegmentationResult {
  std::vector<uint8_t> speckle;  // 1 = a depth that fit no neighbour
  NoiseModel noise;              // of the image without its speckle
  JumpEdgeMap jumps;
  std::vector<uint8_t> data_border;  // 1 = valid pixel beside missing data
  // Coarse to fine. The finer scales' roof edges are computed only where
  // the coarser scales' regions left usable pixels uncovered (the only
  // pixels the regions read them at), 0 elsewhere.
  std::vector<SurfaceScale> scales;
  Segmentation segmentation;
  std::vector<RegionAdjacency> adjacency;
  std::vector<JumpLine> jump_lines_all;  // every Hough line
  std::vector<JumpLine> jump_lines;      // those that bound a face
  SegmentationTimings timings;
};

SegmentationResult SegmentPointGrid(const PointGrid& grid,
                                    const SegmentationOptions& options = {});

}  // namespace rangebrep

#endif  // RANGEBREP_SEGMENTATION_H_
