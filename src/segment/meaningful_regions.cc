// Regions too small for their plane to mean anything at the image's noise
// leave the segmentation (their pixels unlabelled, as pixels no plane
// explains): a plane fitted to N points spread with in-plane variances
// l1 >= l2 tilts by about noise / sqrt(N l2) radians from chance alone, so a
// region whose normal the noise leaves that uncertain is a fragment (a
// scanner's column artefact, the rim of a shadow, a speck of clutter), not
// a face the B-rep should carry. "Noise" is the larger of the model's and
// the region's own robust scatter about its plane (the regression's
// standard error): a curved or cluttered patch that no plane fits has a
// plane no better known than its scatter says, however large it is.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "rangebrep/segment.h"
#include "segment/plane_fit.h"

namespace rangebrep {
namespace {

using segment_internal::MomentSums;

constexpr double kSignificance = 2.5;

// The standard error, degrees, of the normal of a plane fitted to points
// with these moments at this noise (along the normal), each standing for
// weight points.
double NormalErrorDeg(const segment_internal::PointMoments& moments, int weight,
                      double noise_sigma) {
  if (moments.count() < 3) return 180.0;
  // The covariance's two largest eigenvalues: the in-plane spread.
  const Eigen::Vector3d spread =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(moments.Covariance(),
                                                     Eigen::EigenvaluesOnly)
          .eigenvalues();
  const double narrow = spread(1);
  if (!(narrow > 0.0)) return 180.0;
  return std::atan(noise_sigma / std::sqrt(static_cast<double>(weight) *
                                           moments.count() * narrow)) *
         180.0 / M_PI;
}

// The standard deviation of distances from a plane, from the lower
// quartile of their absolute values (a quarter of |N(0, s)| lies under
// 0.3186 s): outliers at a narrow region's rim, even many, sway it little.
double RobustScatter(std::vector<float>& distances) {
  if (distances.empty()) return 0.0;
  auto quartile = distances.begin() + distances.size() / 4;
  std::nth_element(distances.begin(), quartile, distances.end());
  return *quartile / 0.3186;
}

}  // namespace

int DropMeaninglessRegions(const PointGrid& grid, const NoiseModel& noise,
                           double max_normal_error_deg,
                           Segmentation* segmentation) {
  if (!(max_normal_error_deg >= 0.0)) {
    throw std::invalid_argument(
        "DropMeaninglessRegions: max_normal_error_deg must be >= 0");
  }
  if (max_normal_error_deg == 0.0) return 0;
  std::vector<Region>& regions = segmentation->regions;
  std::vector<int>& labels = segmentation->labels;
  std::vector<MomentSums> sums(regions.size());
  std::vector<NoiseSums> noise_sums(regions.size());
  std::vector<std::vector<float>> distances(regions.size());
  for (size_t k = 0; k < regions.size(); ++k) {
    sums[k].origin = regions[k].centroid_cam;
  }
  // Every second pixel of every second row: the moments' spread and the
  // noise are the same, for a quarter of the work (the count is scaled up).
  const int w = grid.width, h = grid.height;
  for (int v = 0; v < h; v += 2) {
    for (int u = 0; u < w; u += 2) {
      const int i = v * w + u;
      const int l = labels[i];
      if (l <= 0 || !grid.valid[i]) continue;
      sums[l - 1].Add(grid.point_cam[i]);
      noise_sums[l - 1].Add(grid.point_cam[i].z());
      distances[l - 1].push_back(static_cast<float>(
          std::abs(regions[l - 1].plane.SignedDistance(grid.point_cam[i]))));
    }
  }
  std::vector<int> renumber(regions.size() + 1, 0);
  std::vector<Region> kept;
  for (size_t k = 0; k < regions.size(); ++k) {
    const Region& region = regions[k];
    // The region's own scatter where the noise model cannot explain it
    // (what the crease split tests: PlanarLimit at 2.5 sigmas).
    const double model_sigma =
        noise.NormalSigma(grid.camera, noise_sums[k], region.centroid_cam,
                          region.plane.normal_cam);
    const double scatter = RobustScatter(distances[k]);
    const int count = 4 * static_cast<int>(distances[k].size());
    const double sigma =
        scatter * scatter > noise.PlanarLimit(model_sigma, std::sqrt(count),
                                              count, kSignificance)
            ? scatter
            : model_sigma;
    if (NormalErrorDeg(sums[k].Moments(), 4, sigma) > max_normal_error_deg) {
      continue;
    }
    kept.push_back(region);
    kept.back().label = static_cast<int>(kept.size());
    renumber[k + 1] = kept.back().label;
  }
  const int dropped = static_cast<int>(regions.size() - kept.size());
  if (dropped == 0) return 0;
  for (int& l : labels) {
    if (l > 0) l = renumber[l];
  }
  regions = std::move(kept);
  return dropped;
}

}  // namespace rangebrep
