// The noise model of a range image (noise_model.h): tile residuals binned
// by depth and slope, three variance terms fitted to the bins' medians,
// then the planarity of larger windows against it.
#include "rangebrep/noise_model.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace rangebrep {
namespace {

// The median of a chi-square variable with 22 degrees of freedom over 22
// (Wilson-Hilferty): a 5 x 5 tile's plane leaves 25 - 3.
constexpr double kChi22Median = 0.9704;

// A k x k window's plane fit in the image domain, where a plane is linear:
// Z for an orthographic camera, 1/Z for a pinhole. Every pixel valid.
struct WindowFit {
  double z = 0.0;       // mean depth
  double slope2 = 0.0;  // squared depth change per pixel
  double rss_z = 0.0;   // residual sum of squares, depth units
  int count = 0;
};

bool FitWindow(const PointGrid& grid, int u0, int v0, int k, WindowFit* fit) {
  const bool pinhole = grid.camera.IsPinhole();
  const double half = 0.5 * (k - 1);
  // Orthogonal design: sum of du^2 over the window (and of dv^2).
  const double sum_d2 = k * (k * (k * k - 1.0) / 12.0);
  double sw = 0, sdu = 0, sdv = 0, sz = 0;
  const int first = grid.Index(u0, v0);
  const double z0 = grid.point_cam[first].z();
  const double w0 = pinhole ? 1.0 / z0 : z0;
  double sww = 0;
  for (int v = 0; v < k; ++v) {
    const int row = grid.Index(u0, v0 + v);
    for (int u = 0; u < k; ++u) {
      if (!grid.valid[row + u]) return false;
      const double z = grid.point_cam[row + u].z();
      const double w = (pinhole ? 1.0 / z : z) - w0;
      sw += w;
      sww += w * w;
      sdu += (u - half) * w;
      sdv += (v - half) * w;
      sz += z;
    }
  }
  const int n = k * k;
  const double mean_w = sw / n, a = sdu / sum_d2, b = sdv / sum_d2;
  const double rss_w =
      std::max(0.0, sww - n * mean_w * mean_w - sum_d2 * (a * a + b * b));
  fit->z = sz / n;
  // d(1/Z) = -dZ / Z^2: back to depth units.
  const double to_z = pinhole ? fit->z * fit->z : 1.0;
  fit->slope2 = (a * a + b * b) * to_z * to_z;
  fit->rss_z = rss_w * to_z * to_z;
  fit->count = n;
  return true;
}

double SlantDeg(const Camera& camera, const WindowFit& fit) {
  return std::atan(std::sqrt(fit.slope2) / camera.Footprint(fit.z)) * 180.0 /
         M_PI;
}

// In place: the middle element's value (v not empty).
double Median(std::vector<double>& v) {
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

struct Bin {
  double z = 0, slope2 = 0, variance = 0;
  int count = 0;
};

// Non-negative weighted least squares for variance = a + b z^4 + c slope^2
// over the bins, weighted so that the errors are relative and scaled by the
// bin's count. Of the fits on each subset of the terms with coefficients
// all >= 0, the one with the fewest terms whose error is within sampling
// error of the best: a bin's median variance of 22 degrees of freedom is
// off by about 0.4 / sqrt(count) relative, so each bin adds about 0.15 to
// the weighted squared error of a right model. (One plane seen at one slant
// cannot tell the terms apart; the constant then stands for all.)
std::array<double, 3> FitTerms(const std::vector<Bin>& bins) {
  // Columns scaled to their largest value, for conditioning (z^4 is ~1e12).
  std::array<double, 3> scale = {1.0, 0.0, 0.0};
  for (const Bin& b : bins) {
    scale[1] = std::max(scale[1], std::pow(b.z, 4));
    scale[2] = std::max(scale[2], b.slope2);
  }
  struct Candidate {
    int terms = 0;
    double error = 0;
    std::array<double, 3> coefficients = {0, 0, 0};
  };
  std::vector<Candidate> candidates;
  // Subsets in order of size: {a}, {b}, {c}, {a, b}, {a, c}, {b, c}, all.
  for (int subset : {1, 2, 4, 3, 5, 6, 7}) {
    std::vector<int> cols;
    for (int c = 0; c < 3; ++c) {
      if ((subset >> c & 1) && scale[c] > 0) cols.push_back(c);
    }
    if (cols.empty()) continue;
    const int m = static_cast<int>(cols.size());
    Eigen::MatrixXd a(bins.size(), m);
    Eigen::VectorXd y(bins.size());
    for (size_t i = 0; i < bins.size(); ++i) {
      const Bin& b = bins[i];
      const double weight = std::sqrt(b.count) / b.variance;
      const double x[3] = {1.0, std::pow(b.z, 4), b.slope2};
      for (int j = 0; j < m; ++j)
        a(i, j) = weight * x[cols[j]] / scale[cols[j]];
      y(i) = weight * b.variance;
    }
    const Eigen::VectorXd solution =
        (a.transpose() * a).ldlt().solve(a.transpose() * y);
    if (!solution.allFinite() || (solution.array() < 0).any()) continue;
    Candidate c;
    c.terms = m;
    c.error = (a * solution - y).squaredNorm();
    for (int j = 0; j < m; ++j)
      c.coefficients[cols[j]] = solution(j) / scale[cols[j]];
    candidates.push_back(c);
  }
  if (candidates.empty()) return {0, 0, 0};
  double best_error = candidates[0].error;
  for (const Candidate& c : candidates)
    best_error = std::min(best_error, c.error);
  const double slack = 0.15 * static_cast<double>(bins.size());
  for (const Candidate& c : candidates) {  // fewest terms first
    if (c.error <= best_error + slack) return c.coefficients;
  }
  return candidates[0].coefficients;
}

// How the k x k windows of the grid fit planes against what the model
// predicts for them (their rms over it); 1 with fewer than 10 windows.
double Planarity(const PointGrid& grid, const NoiseModel& model,
                 const NoiseModelOptions& options, int k) {
  std::vector<double> ratios;
  WindowFit fit;
  // (Small windows on a chessboard's black squares where there are plenty.)
  const bool all = k > 8 || grid.CountValid() < 2 * 1000 * k * k;
  for (int v = 0; v + k <= grid.height; v += k) {
    for (int u = 0; u + k <= grid.width; u += k) {
      if (!all && (u / k + v / k) % 2 != 0) continue;
      if (!FitWindow(grid, u, v, k, &fit)) continue;
      if (SlantDeg(grid.camera, fit) > options.max_slant_deg) continue;
      const double depth = model.DepthSigma(fit.z);
      const double lateral = model.sigma_lateral;
      const double predicted = depth * depth + lateral * lateral * fit.slope2;
      if (!(predicted > 0)) continue;
      ratios.push_back(std::sqrt(fit.rss_z / (fit.count - 3) / predicted));
    }
  }
  if (ratios.size() < 10) return 1.0;
  // The lower quartile, over where a window of white noise would have it:
  // windows across edges and creases lie in the upper tail, so the lower
  // quartile is the planar windows' own.
  auto quartile = ratios.begin() + ratios.size() / 4;
  std::nth_element(ratios.begin(), quartile, ratios.end());
  const double white = 1.0 - 0.674 * std::sqrt(1.0 / (2.0 * (k * k - 3)));
  return *quartile / white;
}

// The growth of the depth step with depth, q in step = q Z^2 (0: none
// beyond the image's own step): where a sensor measured coarser than the
// image stores, the histogram of depth levels is a comb, most pixels on
// peaks, levels that hold at least twice as many as each neighbour (and
// 20 pixels or more on average). Over six depth ranges of equal pixel
// counts, a comb's period in levels is the range's span over its peaks;
// q is the median of the ranges' step / Z^2 where the comb is coarser
// than 1.5 levels, in two ranges at least.
double QuantisationGrowth(const PointGrid& grid) {
  const double step = grid.depth_step;
  if (!(step > 0.0)) return 0.0;
  const int valid = grid.CountValid();
  const PointGrid::DepthRange depths = grid.Depths();
  const double z_min = depths.nearest, z_max = depths.deepest;
  constexpr double kMaxLevels = 1 << 20;
  if (valid < 1000 || !((z_max - z_min) / step < kMaxLevels)) return 0.0;
  const int levels = static_cast<int>(std::lround((z_max - z_min) / step)) + 1;
  std::vector<int> count(levels + 2, 0);  // framed by an empty level
  const double per_step = 1.0 / step;
  for (size_t i = 0; i < grid.valid.size(); ++i) {
    if (!grid.valid[i]) continue;
    ++count[1 +
            static_cast<int>((grid.point_cam[i].z() - z_min) * per_step + 0.5)];
  }
  constexpr int kRanges = 6;
  std::vector<double> growth;
  int level = 1;
  for (int r = 0; r < kRanges && level <= levels; ++r) {
    long long in_range = 0, on_peaks = 0;
    int first = -1, last = -1, peaks = 0;
    const long long range_pixels = valid / kRanges;
    double z_sum = 0.0;
    for (; level <= levels && in_range < range_pixels; ++level) {
      const int c = count[level];
      if (c == 0) continue;
      if (first < 0) first = level;
      last = level;
      in_range += c;
      z_sum += static_cast<double>(c) * (z_min + (level - 1) * step);
      if (c >= 2 * std::max(count[level - 1], count[level + 1])) {
        ++peaks;
        on_peaks += c;
      }
    }
    // (Peaks of a few pixels each are a sparse tail's, not a comb's.)
    if (peaks < 3 || 2 * on_peaks < in_range || on_peaks < 20LL * peaks) {
      continue;
    }
    const double period = static_cast<double>(last - first + 1) / peaks;
    const double z = z_sum / static_cast<double>(in_range);
    if (period > 1.5 && z > 0.0) growth.push_back(period * step / (z * z));
  }
  if (growth.size() < 2) return 0.0;
  return Median(growth);
}

}  // namespace

double NoiseModel::Step(double z) const {
  return std::max(quantisation, quantisation_z2 * z * z);
}

double NoiseModel::DepthVariance(double z) const {
  const double z2 = sigma_z2 * z * z;
  const double step = Step(z);
  return std::max(sigma_depth * sigma_depth + z2 * z2, step * step / 12.0);
}

double NoiseModel::DepthSigma(double z) const {
  return std::sqrt(DepthVariance(z));
}

double NoiseModel::NormalSigma(const Camera& camera,
                               const Eigen::Vector3d& point_cam,
                               const Eigen::Vector3d& normal_cam) const {
  const Eigen::Vector3d ray = camera.IsPinhole()
                                  ? Eigen::Vector3d(point_cam.normalized())
                                  : Eigen::Vector3d::UnitZ();
  const double c = std::min(1.0, std::abs(normal_cam.dot(ray)));
  const double depth = DepthSigma(point_cam.z());
  const double lateral = sigma_lateral * camera.Footprint(point_cam.z());
  return std::sqrt(depth * depth * c * c + lateral * lateral * (1.0 - c * c));
}

double NoiseModel::NormalSigma(const Camera& camera, const NoiseSums& sums,
                               const Eigen::Vector3d& point_cam,
                               const Eigen::Vector3d& normal_cam) const {
  if (sums.count == 0) return NormalSigma(camera, point_cam, normal_cam);
  const Eigen::Vector3d ray = camera.IsPinhole()
                                  ? Eigen::Vector3d(point_cam.normalized())
                                  : Eigen::Vector3d::UnitZ();
  const double c = std::min(1.0, std::abs(normal_cam.dot(ray)));
  const double n = sums.count;
  const double step2 =
      std::max(quantisation * quantisation,
               quantisation_z2 * quantisation_z2 * sums.z4 / n);
  const double depth_variance =
      std::max(sigma_depth * sigma_depth + sigma_z2 * sigma_z2 * sums.z4 / n,
               step2 / 12.0);
  // Footprint(z)^2: z^2 / (fx fy) for a pinhole, constant otherwise.
  const double footprint2 = camera.IsPinhole()
                                ? sums.z2 / n / (camera.fx * camera.fy)
                                : camera.pixel_size * camera.pixel_size;
  return std::sqrt(depth_variance * c * c +
                   sigma_lateral * sigma_lateral * footprint2 * (1.0 - c * c));
}

double NoiseModel::Planarity(double extent_px) const {
  const double p8 = std::max(1.0, planarity8);
  const double p16 = std::max(p8, planarity16);
  if (extent_px <= 8.0) return p8;
  if (extent_px <= 16.0) return p8 + (p16 - p8) * (extent_px - 8.0) / 8.0;
  const double growth = std::min(0.5, std::log2(p16 / p8));
  return p16 * std::pow(extent_px / 16.0, growth);
}

double NoiseModel::PlanarLimit(double normal_sigma, double extent_px, int count,
                               double z) const {
  const double limit = normal_sigma * Planarity(extent_px);
  return limit * limit *
         (1.0 + kModelTolerance + z * std::sqrt(2.0 / std::max(1, count - 3)));
}

std::string NoiseModel::Describe() const {
  char text[256];
  char step[64];
  if (quantisation_z2 > 0.0) {
    std::snprintf(step, sizeof step, "step %.3g, growing %.3g Z^2",
                  quantisation, quantisation_z2);
  } else {
    std::snprintf(step, sizeof step, "step %.3g", quantisation);
  }
  std::snprintf(text, sizeof text,
                "depth %.3g, growing %.3g Z^2, lateral %.3g px, %s; "
                "planarity %.2f (8 px), %.2f (16 px); %d tiles",
                sigma_depth, sigma_z2, sigma_lateral, step, planarity8,
                planarity16, tiles);
  return text;
}

void NoiseModelOptions::Check() const {
  if (!(max_slant_deg > 0 && max_slant_deg < 90)) {
    throw std::invalid_argument("noise model: max_slant_deg not in (0, 90)");
  }
  if (min_tiles_per_bin < 3) {
    throw std::invalid_argument("noise model: min_tiles_per_bin must be >= 3");
  }
}

NoiseModel EstimateNoiseModel(const PointGrid& grid,
                              const NoiseModelOptions& options) {
  options.Check();
  NoiseModel model;
  model.quantisation = grid.depth_step;
  constexpr int kTile = 5;
  std::vector<WindowFit> tiles;
  WindowFit fit;
  // Every other tile, as on a chessboard's black squares, where that still
  // leaves some 2,500: half the work (an image with fewer valid pixels takes
  // them all, or the depth bins go thin).
  const bool all_tiles = grid.CountValid() < 2 * 2500 * kTile * kTile;
  for (int v = 0; v + kTile <= grid.height; v += kTile) {
    for (int u = 0; u + kTile <= grid.width; u += kTile) {
      if (!all_tiles && (u / kTile + v / kTile) % 2 != 0) continue;
      if (!FitWindow(grid, u, v, kTile, &fit)) continue;
      if (SlantDeg(grid.camera, fit) > options.max_slant_deg) continue;
      tiles.push_back(fit);
    }
  }
  model.tiles = static_cast<int>(tiles.size());
  if (model.tiles < options.min_tiles_per_bin) return model;
  // Six depth bins of equal counts by four slant bins.
  std::vector<double> depths;
  for (const WindowFit& t : tiles) depths.push_back(t.z);
  std::sort(depths.begin(), depths.end());
  constexpr int kDepthBins = 6;
  const double slant_edges[] = {0.0, 30.0, 50.0, 62.0, 90.0};
  std::vector<std::vector<double>> variances(kDepthBins * 4);
  std::vector<std::vector<double>> bin_z(kDepthBins * 4), bin_s(kDepthBins * 4);
  for (const WindowFit& t : tiles) {
    const int zb = std::min<int>(
        kDepthBins - 1,
        static_cast<int>(std::upper_bound(depths.begin(), depths.end(), t.z) -
                         depths.begin()) *
            kDepthBins / static_cast<int>(depths.size()));
    const double slant = SlantDeg(grid.camera, t);
    int sb = 0;
    while (sb < 3 && slant >= slant_edges[sb + 1]) ++sb;
    const int b = zb * 4 + sb;
    variances[b].push_back(t.rss_z / (t.count - 3) / kChi22Median);
    bin_z[b].push_back(t.z);
    bin_s[b].push_back(t.slope2);
  }
  std::vector<Bin> bins;
  for (size_t b = 0; b < variances.size(); ++b) {
    if (static_cast<int>(variances[b].size()) < options.min_tiles_per_bin) {
      continue;
    }
    Bin bin;
    bin.count = static_cast<int>(variances[b].size());
    bin.variance = Median(variances[b]);
    bin.z = Median(bin_z[b]);
    bin.slope2 = Median(bin_s[b]);
    if (bin.variance > 0) bins.push_back(bin);
  }
  if (bins.empty()) return model;
  // A comb from a sensor's steps shows in the tiles too: those that slope
  // across a step or more have about the step's own variance, step^2 / 12.
  // (A noise-free image of smooth planes is a comb of its pixels' own
  // depths; its tiles show none of that variance.)
  const double growth = QuantisationGrowth(grid);
  for (const Bin& b : bins) {
    const double step = std::max(model.quantisation, growth * b.z * b.z);
    if (step > 1.5 * model.quantisation &&
        kTile * kTile * b.slope2 >= step * step &&
        b.variance >= 0.25 * step * step / 12.0) {
      model.quantisation_z2 = growth;
    }
  }
  const std::array<double, 3> terms = FitTerms(bins);
  model.sigma_depth = std::sqrt(terms[0]);
  model.sigma_z2 = std::sqrt(terms[1]);
  model.sigma_lateral = std::sqrt(terms[2]);
  model.planarity8 = Planarity(grid, model, options, 8);
  model.planarity16 = Planarity(grid, model, options, 16);
  return model;
}

}  // namespace rangebrep
