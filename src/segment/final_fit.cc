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

using segment_internal::PointMoments;

void RefitRegionPlanes(const PointGrid& grid, double sigmas, double noise_sigma,
                       Segmentation* segmentation) {
  if (!(sigmas > 0.0)) {
    throw std::invalid_argument("RefitRegionPlanes: sigmas must be > 0");
  }
  std::vector<Region>& regions = segmentation->regions;
  std::vector<PointMoments> moments;
  std::vector<double> limits;
  for (const Region& region : regions) {
    moments.emplace_back(region.centroid_cam);
    // As the regions' own robust refit: the rms, but not below a tenth of
    // the noise (exact synthetic planes have an rms of 0).
    limits.push_back(sigmas * std::max(region.rms_residual, 0.1 * noise_sigma));
  }
  const std::vector<int>& labels = segmentation->labels;
  for (size_t i = 0; i < labels.size(); ++i) {
    const int l = labels[i];
    if (l <= 0 || !grid.valid[i]) continue;
    const Region& region = regions[l - 1];
    const Eigen::Vector3d& point = grid.point_cam[i];
    if (std::abs(region.plane.SignedDistance(point)) > limits[l - 1]) continue;
    moments[l - 1].Add(point);
  }
  for (size_t k = 0; k < regions.size(); ++k) {
    Plane plane;
    double rms = 0.0;
    // Keeps the old plane where the new points fix none.
    if (moments[k].count() < 3 || !moments[k].Fit(grid.camera, &plane, &rms)) {
      continue;
    }
    Region& region = regions[k];
    region.plane = plane;
    region.rms_residual = rms;
    region.fit_count = moments[k].count();
    region.centroid_cam = moments[k].Centroid();
  }
}

}  // namespace rangebrep
