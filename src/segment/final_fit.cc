// The planes of the final regions (thesis 3.2.5.3): the regions' planes were
// fitted to their shrunk cores, which for a face a few pixels wide is a
// handful of pixels from its middle; once the labels are final, each plane
// is fitted again to all of the region's pixels near it.
#include <algorithm>
#include <stdexcept>
#include <vector>

#include "rangebrep/segment.h"
#include "segment/plane_fit.h"

namespace rangebrep {

using segment_internal::MomentSums;
using segment_internal::PointMoments;

void RefitRegionPlanes(const PointGrid& grid, double sigmas, double noise_sigma,
                       Segmentation* segmentation) {
  if (!(sigmas > 0.0)) {
    throw std::invalid_argument("RefitRegionPlanes: sigmas must be > 0");
  }
  std::vector<Region>& regions = segmentation->regions;
  // MomentSums: bitwise the moments PointMoments::Add would give, for less
  // work per point; a run of one label's pixels is summed in registers.
  std::vector<MomentSums> sums(regions.size());
  std::vector<double> limits;
  for (size_t k = 0; k < regions.size(); ++k) {
    sums[k].origin = regions[k].centroid_cam;
    // As the regions' own robust refit: the rms, but not below a tenth of
    // the noise (exact synthetic planes have an rms of 0).
    limits.push_back(sigmas *
                     std::max(regions[k].rms_residual, 0.1 * noise_sigma));
  }
  const std::vector<int>& labels = segmentation->labels;
  int current = 0;
  MomentSums run;
  Plane plane_of_run;
  double limit_of_run = 0.0;
  for (size_t i = 0; i < labels.size(); ++i) {
    const int l = labels[i];
    if (l <= 0 || !grid.valid[i]) continue;
    if (l != current) {
      if (current != 0) sums[current - 1] = run;
      current = l;
      run = sums[l - 1];
      plane_of_run = regions[l - 1].plane;
      limit_of_run = limits[l - 1];
    }
    const Eigen::Vector3d& point = grid.point_cam[i];
    if (std::abs(plane_of_run.SignedDistance(point)) > limit_of_run) continue;
    run.Add(point);
  }
  if (current != 0) sums[current - 1] = run;
  for (size_t k = 0; k < regions.size(); ++k) {
    Plane plane;
    double rms = 0.0;
    const PointMoments moments = sums[k].Moments();
    // Keeps the old plane where the new points fix none.
    if (moments.count() < 3 || !moments.Fit(grid.camera, &plane, &rms)) {
      continue;
    }
    Region& region = regions[k];
    region.plane = plane;
    region.rms_residual = rms;
    region.fit_count = moments.count();
    region.centroid_cam = moments.Centroid();
  }
}

}  // namespace rangebrep
