// The SegComp evaluation of Hoover et al. (1996): segment every ABW image
// of a folder and score it against its ground truth.
#ifndef RANGEBREP_SEGCOMP_H_
#define RANGEBREP_SEGCOMP_H_

#include <string>
#include <vector>

#include "rangebrep/eval.h"
#include "rangebrep/segmentation.h"

namespace rangebrep {

struct SegcompImage {
  std::string name;  // file name of the .range
  int gt_regions = 0;
  int correct = 0;
  int over = 0;
  int under = 0;
  int missed = 0;
  int noise = 0;
  // Over the correct regions (0 if none): each region's fitted plane
  // against the robust TLS plane of its .gt-seg region's points.
  double angle_mean_deg = 0.0;
  double segment_ms = 0.0;  // SegmentPointGrid, wall clock
  std::string noise_model;  // NoiseModel::Describe of the image
};

struct SegcompSummary {
  std::vector<SegcompImage> images;  // sorted by name
  // Means over the images (angle: over all correct regions of all images).
  double gt_regions = 0, correct = 0, over = 0, under = 0, missed = 0,
         noise = 0, angle_mean_deg = 0, segment_ms = 0;
};

// Every abw.test.*.range in dir with a .gt-seg beside it, and every
// NAME.depth.png with NAME.labels.png (and no NAME.gt.json) beside it, as
// the NYU frames of ../shared/nyu. InputError if there is none.
SegcompSummary RunSegcomp(const std::string& dir,
                          const SegmentationOptions& segmentation = {},
                          const EvalOptions& eval = {});

// Hoover et al.'s table, per image and on average, in Markdown, then each
// image's noise model.
std::string SegcompTable(const SegcompSummary& summary);

}  // namespace rangebrep

#endif  // RANGEBREP_SEGCOMP_H_
