// Regions split along a shallow crease: two faces a few degrees apart have
// no roof edge between them under noise (thesis 3.2.4 finds creases only
// above its angle threshold), and region growing joins them. One plane then
// fits neither: two planes fitted to a split of the region's normals (and
// refined by distance) leave clearly less residual. Each such region is
// split in two when both parts are connected, large enough, and their
// planes meet at an angle.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "rangebrep/segment.h"
#include "segment/plane_fit.h"

namespace rangebrep {
namespace {

using segment_internal::MomentSums;
using segment_internal::PointMoments;

struct PartFit {
  Plane plane;
  double rss = 0.0;  // sum of squared distances of the part's points
  int count = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  bool ok = false;
};

// The plane of the pixels (listed by index into pixels) in part.
PartFit FitPart(const PointGrid& grid, const std::vector<int>& pixels,
                const std::vector<int>& listed,
                const std::vector<uint8_t>& in_part, uint8_t part) {
  MomentSums sums;
  for (int k : listed) {
    if (in_part[k] != part) continue;
    if (sums.count == 0) sums.origin = grid.point_cam[pixels[k]];
    sums.Add(grid.point_cam[pixels[k]]);
  }
  PartFit fit;
  double rms = 0.0;
  fit.count = sums.count;
  const PointMoments moments = sums.Moments();
  if (fit.count < 3 || !moments.Fit(grid.camera, &fit.plane, &rms)) return fit;
  fit.rss = rms * rms * fit.count;
  fit.centroid = moments.Centroid();
  fit.ok = true;
  return fit;
}

// The largest 4-connected set (neighbours stride pixels apart) of the
// listed pixels (indices into pixels) in part; the other listed pixels of
// part leave it (to other_part). scratch: an image of -1, restored on
// return.
void KeepLargestComponent(int width, int height, const std::vector<int>& pixels,
                          const std::vector<int>& listed, int stride,
                          uint8_t part, uint8_t other_part,
                          std::vector<uint8_t>* in_part,
                          std::vector<int>* scratch) {
  // scratch holds each listed pixel's place in listed (-1 elsewhere).
  for (size_t j = 0; j < listed.size(); ++j) {
    (*scratch)[pixels[listed[j]]] = static_cast<int>(j);
  }
  std::vector<int> component(listed.size(), -1);
  std::vector<int> queue;
  int best = -1, best_size = 0, next = 0;
  for (size_t start = 0; start < listed.size(); ++start) {
    if ((*in_part)[listed[start]] != part || component[start] >= 0) continue;
    queue.assign(1, static_cast<int>(start));
    component[start] = next;
    for (size_t head = 0; head < queue.size(); ++head) {
      const int p = pixels[listed[queue[head]]];
      const int u = p % width, v = p / width;
      const int around[4] = {u >= stride ? p - stride : -1,
                             u + stride < width ? p + stride : -1,
                             v >= stride ? p - stride * width : -1,
                             v + stride < height ? p + stride * width : -1};
      for (int q : around) {
        if (q < 0) continue;
        const int j = (*scratch)[q];
        if (j < 0 || (*in_part)[listed[j]] != part || component[j] >= 0) {
          continue;
        }
        component[j] = next;
        queue.push_back(j);
      }
    }
    if (static_cast<int>(queue.size()) > best_size) {
      best = next, best_size = static_cast<int>(queue.size());
    }
    ++next;
  }
  for (size_t j = 0; j < listed.size(); ++j) {
    if ((*in_part)[listed[j]] == part && component[j] != best) {
      (*in_part)[listed[j]] = other_part;
    }
    (*scratch)[pixels[listed[j]]] = -1;
  }
}

// Two parts of the listed pixels, two planes, from two first means of
// their normals (seed): the two means of the normals (spherical k-means),
// refined by distance to the parts' planes, each part its largest piece.
// False if a part has no plane.
bool SplitFromSeeds(const PointGrid& grid, const NormalMap& normals,
                    const std::vector<int>& pixels,
                    const std::vector<int>& listed,
                    const std::vector<int>& with_normal, int stride,
                    const std::array<Eigen::Vector3f, 2>& seeds,
                    std::vector<int>* scratch, std::vector<uint8_t>* in_part,
                    PartFit* fits) {
  auto normal = [&](int k) -> Eigen::Vector3f {
    return normals.normal_cam[pixels[k]];
  };
  Eigen::Vector3f mean[2] = {seeds[0], seeds[1]};
  for (int k : listed) (*in_part)[k] = 0;
  for (int iteration = 0; iteration < 4; ++iteration) {
    Eigen::Vector3f sum[2] = {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
    for (int k : with_normal) {
      const uint8_t part = normal(k).dot(mean[1]) > normal(k).dot(mean[0]);
      (*in_part)[k] = part;
      sum[part] += normal(k);
    }
    if (sum[0].squaredNorm() == 0 || sum[1].squaredNorm() == 0) return false;
    mean[0] = sum[0].normalized();
    mean[1] = sum[1].normalized();
  }
  for (int iteration = 0; iteration < 3; ++iteration) {
    for (uint8_t part : {0, 1}) {
      fits[part] = FitPart(grid, pixels, listed, *in_part, part);
    }
    if (!fits[0].ok || !fits[1].ok) return false;
    for (int k : listed) {
      const Eigen::Vector3d& point = grid.point_cam[pixels[k]];
      (*in_part)[k] = std::abs(fits[1].plane.SignedDistance(point)) <
                      std::abs(fits[0].plane.SignedDistance(point));
    }
  }
  // Noise alone splits by distance into interleaved specks; a crease into
  // two pieces.
  KeepLargestComponent(grid.width, grid.height, pixels, listed, stride, 0, 1,
                       in_part, scratch);
  KeepLargestComponent(grid.width, grid.height, pixels, listed, stride, 1, 0,
                       in_part, scratch);
  for (uint8_t part : {0, 1}) {
    fits[part] = FitPart(grid, pixels, listed, *in_part, part);
  }
  return fits[0].ok && fits[1].ok;
}

// The split of the listed pixels seeded by the two sides of the normals'
// principal axis about their mean. (Seeding by the normal farthest from
// the plane's and the one farthest from that can start a part on a few
// stray normals along an edge and leave it there: random scenes, large
// faces found 0.8623 -> 0.8640, a 21-degree crease now split. Trying both
// and keeping the better split gained 3 more faces of 9,559 for 10% more
// instructions on ABW image 1.)
bool SplitListed(const PointGrid& grid, const NormalMap& normals,
                 const std::vector<int>& pixels, const std::vector<int>& listed,
                 int stride, std::vector<int>* scratch,
                 std::vector<uint8_t>* in_part, PartFit* fits) {
  std::vector<int> with_normal;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k : listed) {
    if (!normals.has_normal[pixels[k]]) continue;
    with_normal.push_back(k);
    mean += normals.normal_cam[pixels[k]].cast<double>();
  }
  if (with_normal.empty()) return false;
  mean /= static_cast<double>(with_normal.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int k : with_normal) {
    const Eigen::Vector3d d =
        normals.normal_cam[pixels[k]].cast<double>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::Vector3d axis =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter)
          .eigenvectors()
          .col(2);
  Eigen::Vector3d side[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (int k : with_normal) {
    const Eigen::Vector3d n = normals.normal_cam[pixels[k]].cast<double>();
    side[(n - mean).dot(axis) > 0] += n;
  }
  if (side[0].squaredNorm() == 0 || side[1].squaredNorm() == 0) return false;
  return SplitFromSeeds(
      grid, normals, pixels, listed, with_normal, stride,
      {side[0].normalized().cast<float>(), side[1].normalized().cast<float>()},
      scratch, in_part, fits);
}

// The first look at a region takes every kStride-th pixel of every
// kStride-th row.
constexpr int kStride = 2;

// Whether (and how) a region's pixels split: in_part 0 or 1 per pixel.
// First on every other pixel of every other row (a quarter of the work;
// most regions stop there), then on all of them.
bool FindSplit(const PointGrid& grid, const NormalMap& normals,
               const std::vector<int>& pixels, double noise_sigma,
               const CreaseSplitOptions& options, std::vector<int>* scratch,
               std::vector<uint8_t>* in_part, PartFit* fits) {
  if (static_cast<int>(pixels.size()) < 2 * options.min_part_pixels) {
    return false;
  }
  std::vector<int> lattice;
  lattice.reserve(pixels.size() / (kStride * kStride) + 16);
  for (size_t k = 0; k < pixels.size(); ++k) {
    const int p = pixels[k];
    if ((p % grid.width) % kStride == 0 && (p / grid.width) % kStride == 0) {
      lattice.push_back(static_cast<int>(k));
    }
  }
  // One plane's residual, against the noise along its normal (a range
  // sensor's errors lie along the ray): a region that one plane fits to
  // the noise has no crease to find. (Starts in_part afresh, all 0.)
  auto one_plane = [&](const std::vector<int>& listed, double* rss) {
    in_part->assign(pixels.size(), 0);
    const PartFit fit = FitPart(grid, pixels, listed, *in_part, 0);
    *rss = fit.rss;
    if (!fit.ok) return false;
    const Eigen::Vector3d ray = grid.camera.IsPinhole()
                                    ? Eigen::Vector3d(fit.centroid.normalized())
                                    : Eigen::Vector3d::UnitZ();
    const double noise = noise_sigma * std::abs(fit.plane.normal_cam.dot(ray));
    return fit.rss >
           options.min_excess * options.min_excess * noise * noise * fit.count;
  };
  // The two planes meet at an angle and leave clearly less residual.
  auto passes = [&](double rss_one) {
    const double angle_deg =
        std::acos(std::min(1.0, std::abs(fits[0].plane.normal_cam.dot(
                                    fits[1].plane.normal_cam)))) *
        180.0 / M_PI;
    return angle_deg >= options.min_angle_deg &&
           fits[0].rss + fits[1].rss <= (1.0 - options.min_rss_drop) * rss_one;
  };
  double rss_one = 0.0;
  if (!one_plane(lattice, &rss_one) ||
      !SplitListed(grid, normals, pixels, lattice, kStride, scratch, in_part,
                   fits) ||
      kStride * kStride * std::min(fits[0].count, fits[1].count) <
          options.min_part_pixels ||
      !passes(rss_one)) {
    return false;
  }
  std::vector<int> everyone(pixels.size());
  for (size_t k = 0; k < pixels.size(); ++k) everyone[k] = static_cast<int>(k);
  if (!one_plane(everyone, &rss_one) ||
      !SplitListed(grid, normals, pixels, everyone, 1, scratch, in_part,
                   fits) ||
      std::min(fits[0].count, fits[1].count) < options.min_part_pixels) {
    return false;
  }
  // Both parts one piece each (the second may have been cut by the first).
  std::vector<uint8_t> check = *in_part;
  KeepLargestComponent(grid.width, grid.height, pixels, everyone, 1, 1, 2,
                       &check, scratch);
  for (uint8_t part : check) {
    if (part == 2) return false;
  }
  return passes(rss_one);
}

}  // namespace

void CreaseSplitOptions::Check() const {
  if (min_part_pixels < 3) {
    throw std::invalid_argument("crease split: min_part_pixels must be >= 3");
  }
  if (!(min_angle_deg >= 0 && min_angle_deg < 90)) {
    throw std::invalid_argument("crease split: min_angle_deg not in [0, 90)");
  }
  if (!(min_excess >= 0)) {
    throw std::invalid_argument("crease split: min_excess < 0");
  }
  if (!(min_rss_drop >= 0 && min_rss_drop <= 1)) {
    throw std::invalid_argument("crease split: min_rss_drop not in [0, 1]");
  }
}

int SplitCreasedRegions(const PointGrid& grid, const NormalMap& normals,
                        double noise_sigma, const CreaseSplitOptions& options,
                        Segmentation* segmentation) {
  options.Check();
  if (!options.enabled) return 0;
  std::vector<Region>& regions = segmentation->regions;
  std::vector<int>& labels = segmentation->labels;
  // The pixels of the regions large enough to split.
  std::vector<std::vector<int>> pixels(regions.size());
  std::vector<uint8_t> large(regions.size() + 1, 0);
  for (size_t r = 0; r < regions.size(); ++r) {
    if (regions[r].pixel_count >= 2 * options.min_part_pixels) {
      large[r + 1] = 1;
      pixels[r].reserve(regions[r].pixel_count);
    }
  }
  for (size_t i = 0; i < labels.size(); ++i) {
    const int l = labels[i];
    if (l > 0 && large[l] && grid.valid[i]) pixels[l - 1].push_back(i);
  }
  std::vector<int> scratch(labels.size(), -1);
  std::vector<uint8_t> in_part;
  int splits = 0;
  const size_t count = regions.size();
  for (size_t r = 0; r < count; ++r) {
    PartFit fits[2];
    if (!FindSplit(grid, normals, pixels[r], noise_sigma, options, &scratch,
                   &in_part, fits)) {
      continue;
    }
    Region part = regions[r];
    part.label = static_cast<int>(regions.size()) + 1;
    for (int p = 0; p < 2; ++p) {
      Region& region = p == 0 ? regions[r] : part;
      region.plane = fits[p].plane;
      region.rms_residual = std::sqrt(fits[p].rss / fits[p].count);
      region.fit_count = fits[p].count;
      region.centroid_cam = fits[p].centroid;
    }
    for (size_t k = 0; k < pixels[r].size(); ++k) {
      if (in_part[k] == 1) labels[pixels[r][k]] = part.label;
    }
    regions.push_back(part);
    ++splits;
  }
  if (splits == 0) return 0;
  // Numbered in scan order again.
  std::vector<int> renumber(regions.size() + 1, 0);
  std::vector<Region> ordered;
  for (int& l : labels) {
    if (l <= 0) continue;
    if (renumber[l] == 0) {
      ordered.push_back(regions[l - 1]);
      renumber[l] = static_cast<int>(ordered.size());
      ordered.back().label = renumber[l];
    }
    l = renumber[l];
  }
  // Pixel counts from the labels (invalid pixels the region held stay with
  // its first part).
  for (Region& region : ordered) region.pixel_count = 0;
  for (int l : labels) {
    if (l > 0) ++ordered[l - 1].pixel_count;
  }
  regions = std::move(ordered);
  return splits;
}

}  // namespace rangebrep
