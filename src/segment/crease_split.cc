// Regions split along shallow creases: faces a few degrees apart have no
// roof edge between them under noise (thesis 3.2.4 finds creases only above
// its angle threshold), and region growing joins them. Whether a region is
// one plane or several is decided against the image's noise model: one
// plane that leaves more residual than the noise explains is replaced by
// the fewest planes (2 to 4: a hipped roof's four faces) that each explain
// their part, found from the region's normals and refined by distance.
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
  double noise_sigma = 0.0;  // of distances from the plane, over the points
  // Set by ScoreParts: the mean square distance of the points within three
  // noise limits of the plane (over the Gaussian's share of it there), and
  // the share of the points beyond.
  double trimmed_ms = 0.0;
  double outlier_share = 0.0;
  bool ok = false;
};

constexpr int kMaxParts = 4;
// E[x^2 | |x| <= 3 sigma] / sigma^2 for a Gaussian.
constexpr double kTrimmedVariance = 0.9733;

// The fits of parts 0..k-1 of the listed pixels, in one pass.
void FitParts(const PointGrid& grid, const std::vector<int>& pixels,
              const std::vector<int>& listed,
              const std::vector<uint8_t>& in_part, int k, PartFit* fits) {
  MomentSums sums[kMaxParts];
  for (int idx : listed) {
    MomentSums& s = sums[in_part[idx]];
    const Eigen::Vector3d& point = grid.point_cam[pixels[idx]];
    if (s.count == 0) s.origin = point;
    s.Add(point);
  }
  for (int part = 0; part < k; ++part) {
    PartFit& fit = fits[part];
    fit = PartFit();
    fit.count = sums[part].count;
    double rms = 0.0;
    const PointMoments moments = sums[part].Moments();
    if (fit.count < 3 || !moments.Fit(grid.camera, &fit.plane, &rms)) continue;
    fit.rss = rms * rms * fit.count;
    fit.centroid = moments.Centroid();
    fit.ok = true;
  }
}

// Each part's noise (PartFit::noise_sigma), then its trimmed mean square
// and outlier share, its limit the noise's at the part's extent (the listed
// pixels stride apart).
void ScoreParts(const PointGrid& grid, const NoiseModel& noise,
                const std::vector<int>& pixels, const std::vector<int>& listed,
                const std::vector<uint8_t>& in_part, int k, int stride,
                PartFit* fits) {
  NoiseSums noise_sums[kMaxParts];
  for (int idx : listed) {
    noise_sums[in_part[idx]].Add(grid.point_cam[pixels[idx]].z());
  }
  for (int part = 0; part < k; ++part) {
    fits[part].noise_sigma =
        noise.NormalSigma(grid.camera, noise_sums[part], fits[part].centroid,
                          fits[part].plane.normal_cam);
  }
  double limit[kMaxParts], sum[kMaxParts] = {}, outliers[kMaxParts] = {};
  for (int part = 0; part < k; ++part) {
    limit[part] =
        3.0 * fits[part].noise_sigma *
        noise.Planarity(std::sqrt(fits[part].count * stride * stride));
  }
  for (int idx : listed) {
    const uint8_t part = in_part[idx];
    const double d =
        std::abs(fits[part].plane.SignedDistance(grid.point_cam[pixels[idx]]));
    if (d <= limit[part]) {
      sum[part] += d * d;
    } else {
      outliers[part] += 1.0;
    }
  }
  for (int part = 0; part < k; ++part) {
    PartFit& fit = fits[part];
    const double inliers = fit.count - outliers[part];
    fit.trimmed_ms = inliers > 0 ? sum[part] / inliers / kTrimmedVariance : 0.0;
    fit.outlier_share = fit.count > 0 ? outliers[part] / fit.count : 1.0;
  }
}

// The part (of k) whose plane lies nearest point, other than skip.
uint8_t NearestPlane(const PartFit* fits, int k, const Eigen::Vector3d& point,
                     int skip = -1) {
  uint8_t best = 0;
  double best_distance = -1.0;
  for (int part = 0; part < k; ++part) {
    if (part == skip) continue;
    const double d = std::abs(fits[part].plane.SignedDistance(point));
    if (best_distance < 0 || d < best_distance) {
      best = static_cast<uint8_t>(part);
      best_distance = d;
    }
  }
  return best;
}

// Each part's largest 4-connected piece (neighbours stride pixels apart)
// stays; the part's other pieces go to the part most of their neighbours
// are in (the nearest other plane if they touch none). scratch: an image of
// -1, restored on return. Returns whether every part was one piece already
// (but for pieces cut off from the rest of the region).
bool KeepLargestPieces(const PointGrid& grid, const std::vector<int>& pixels,
                       const std::vector<int>& listed, int stride, int k,
                       const PartFit* fits, std::vector<uint8_t>* in_part,
                       std::vector<int>* scratch) {
  const int width = grid.width, height = grid.height;
  // scratch holds each listed pixel's place in listed (-1 elsewhere).
  for (size_t j = 0; j < listed.size(); ++j) {
    (*scratch)[pixels[listed[j]]] = static_cast<int>(j);
  }
  auto for_neighbours = [&](int j, auto&& visit) {
    const int p = pixels[listed[j]];
    const int u = p % width, v = p / width;
    const int around[4] = {u >= stride ? p - stride : -1,
                           u + stride < width ? p + stride : -1,
                           v >= stride ? p - stride * width : -1,
                           v + stride < height ? p + stride * width : -1};
    for (int q : around) {
      if (q >= 0 && (*scratch)[q] >= 0) visit((*scratch)[q]);
    }
  };
  std::vector<int> piece(listed.size(), -1);
  std::vector<int> queue;
  int pieces = 0;
  int best[kMaxParts], best_size[kMaxParts];
  for (int part = 0; part < k; ++part) best[part] = -1, best_size[part] = 0;
  for (size_t start = 0; start < listed.size(); ++start) {
    if (piece[start] >= 0) continue;
    const uint8_t part = (*in_part)[listed[start]];
    const int id = pieces++;
    queue.assign(1, static_cast<int>(start));
    piece[start] = id;
    for (size_t head = 0; head < queue.size(); ++head) {
      for_neighbours(queue[head], [&](int j) {
        if ((*in_part)[listed[j]] != part || piece[j] >= 0) return;
        piece[j] = id;
        queue.push_back(j);
      });
    }
    if (static_cast<int>(queue.size()) > best_size[part]) {
      best[part] = id;
      best_size[part] = static_cast<int>(queue.size());
    }
  }
  // The votes of each small piece's neighbours outside it.
  std::vector<std::array<int, kMaxParts>> votes(pieces);
  for (auto& v : votes) v.fill(0);
  // (A piece that touches no other part is cut off from the rest of the
  // region, not by the split: it leaves the part whole.)
  bool whole = true;
  for (size_t j = 0; j < listed.size(); ++j) {
    const uint8_t part = (*in_part)[listed[j]];
    if (piece[j] == best[part]) continue;
    for_neighbours(static_cast<int>(j), [&](int i) {
      if (piece[i] == piece[j]) return;
      ++votes[piece[j]][(*in_part)[listed[i]]];
      whole = false;
    });
  }
  if (!whole) {
    std::vector<uint8_t> moved(listed.size());
    for (size_t j = 0; j < listed.size(); ++j) {
      const uint8_t part = (*in_part)[listed[j]];
      moved[j] = part;
      if (piece[j] == best[part]) continue;
      const std::array<int, kMaxParts>& v = votes[piece[j]];
      int most = -1;
      for (int other = 0; other < k; ++other) {
        if (other != part && v[other] > 0 && (most < 0 || v[other] > v[most])) {
          most = other;
        }
      }
      moved[j] =
          most >= 0
              ? static_cast<uint8_t>(most)
              : NearestPlane(fits, k, grid.point_cam[pixels[listed[j]]], part);
    }
    for (size_t j = 0; j < listed.size(); ++j) (*in_part)[listed[j]] = moved[j];
  }
  for (size_t j = 0; j < listed.size(); ++j) (*scratch)[pixels[listed[j]]] = -1;
  return whole;
}

// k planes by distance from the parts in_part holds, until no pixel
// changes sides (or one in kSettled). Each pixel goes to the plane its
// neighbourhood (the listed pixels within kSmoothRadius listed steps) lies
// nearest on average: by its own distance alone (k-planes) the noise near a
// shallow crease picks a side at random, each plane takes the points that
// happen to lie near it from the other side and turns towards it, and planes a
// few degrees apart collapse into one. False if a part loses its plane.
constexpr int kSmoothRadius = 2;
// The planes stand once fewer than one pixel in kSettled changes sides, or
// after kMaxRounds (the borders have settled within a pixel or two; a
// lattice, which only screens, after kMaxLatticeRounds).
constexpr size_t kSettled = 200;
constexpr int kMaxRounds = 12;
constexpr int kMaxLatticeRounds = 6;
// (And after the pieces are settled, kMaxSettleRounds more.)
constexpr int kMaxSettleRounds = 2;

bool RefineByDistance(const PointGrid& grid, const std::vector<int>& pixels,
                      const std::vector<int>& listed, int stride, int k,
                      std::vector<uint8_t>* in_part, PartFit* fits,
                      int max_rounds = 0) {
  auto fitted = [&] {
    FitParts(grid, pixels, listed, *in_part, k, fits);
    for (int part = 0; part < k; ++part) {
      if (!fits[part].ok) return false;
    }
    return true;
  };
  // The listed pixels on a grid of their own (stride apart), over their
  // bounding box, framed by the radius so window sums need no bounds tests.
  int u0 = grid.width, v0 = grid.height, u1 = 0, v1 = 0;
  for (int idx : listed) {
    const int p = pixels[idx];
    u0 = std::min(u0, p % grid.width / stride);
    u1 = std::max(u1, p % grid.width / stride);
    v0 = std::min(v0, p / grid.width / stride);
    v1 = std::max(v1, p / grid.width / stride);
  }
  if (listed.empty()) return false;
  // About kSmoothRadius pixels (at least one listed step).
  const int r = std::max(1, kSmoothRadius / stride);
  const int bw = u1 - u0 + 1 + 2 * r, bh = v1 - v0 + 1 + 2 * r;
  std::vector<int> cell(listed.size());
  for (size_t j = 0; j < listed.size(); ++j) {
    const int p = pixels[listed[j]];
    cell[j] = (p / grid.width / stride - v0 + r) * bw +
              (p % grid.width / stride - u0 + r);
  }
  // Per plane: squared distances on the grid, then their summed-area table.
  std::vector<double> table(static_cast<size_t>(k) * (bw + 1) * (bh + 1));
  std::vector<double> d2(static_cast<size_t>(bw) * bh);
  auto at = [&](int part, int x, int y) -> double& {
    return table[(static_cast<size_t>(part) * (bh + 1) + y) * (bw + 1) + x];
  };
  if (max_rounds == 0) max_rounds = stride > 1 ? kMaxLatticeRounds : kMaxRounds;
  for (int iteration = 0; iteration < max_rounds; ++iteration) {
    if (!fitted()) return false;
    for (int part = 0; part < k; ++part) {
      // (Unlisted cells stay 0: only listed ones are ever written.)
      for (size_t j = 0; j < listed.size(); ++j) {
        const double d =
            fits[part].plane.SignedDistance(grid.point_cam[pixels[listed[j]]]);
        d2[cell[j]] = d * d;
      }
      for (int y = 0; y < bh; ++y) {
        double row = 0.0;
        for (int x = 0; x < bw; ++x) {
          row += d2[static_cast<size_t>(y) * bw + x];
          at(part, x + 1, y + 1) = at(part, x + 1, y) + row;
        }
      }
    }
    size_t changed = 0;
    for (size_t j = 0; j < listed.size(); ++j) {
      const int x = cell[j] % bw, y = cell[j] / bw;
      uint8_t best = 0;
      double best_sum = 0.0;
      for (int part = 0; part < k; ++part) {
        // Unlisted cells add 0 to every plane's sum alike.
        const double sum = at(part, x + r + 1, y + r + 1) -
                           at(part, x - r, y + r + 1) -
                           at(part, x + r + 1, y - r) + at(part, x - r, y - r);
        if (part == 0 || sum < best_sum) {
          best = static_cast<uint8_t>(part);
          best_sum = sum;
        }
      }
      changed += best != (*in_part)[listed[j]];
      (*in_part)[listed[j]] = best;
    }
    // Settled: the last few pixels along a shallow crease may swap sides
    // round after round.
    if (changed * kSettled <= listed.size()) return true;
  }
  return fitted();
}

// k parts of the listed pixels from their normals: spherical k-means seeded
// by the farthest normals, on the four fifths of the normals nearest the
// region's mean (those along its border are mixed with the neighbours' by
// the window and would seed a part of their own), then refined by distance,
// each part one piece (its other pieces to the side around them), and
// refined again.
bool SplitK(const PointGrid& grid, const NormalMap& normals, int reach,
            const std::vector<int>& pixels, const std::vector<int>& listed,
            int stride, int k, std::vector<int>* scratch,
            std::vector<uint8_t>* in_part, PartFit* fits) {
  auto normal = [&](int idx) -> const Eigen::Vector3f& {
    return normals.normal_cam[pixels[idx]];
  };
  // The normals whose window lies in the region (its pixels reach pixels
  // in each direction) are its faces' own; along its border they are mixed
  // with the neighbours'. The interior ones when there are enough.
  for (size_t j = 0; j < pixels.size(); ++j) (*scratch)[pixels[j]] = 0;
  const int w = grid.width, h = grid.height;
  auto interior = [&](int p) {
    const int u = p % w, v = p / w;
    return u >= reach && u + reach < w && v >= reach && v + reach < h &&
           (*scratch)[p - reach] >= 0 && (*scratch)[p + reach] >= 0 &&
           (*scratch)[p - reach * w] >= 0 && (*scratch)[p + reach * w] >= 0;
  };
  std::vector<std::pair<float, int>> by_distance, inner;
  Eigen::Vector3f mean = Eigen::Vector3f::Zero(), inner_mean = mean;
  for (int idx : listed) {
    if (!normals.has_normal[pixels[idx]]) continue;
    by_distance.push_back({0.0f, idx});
    mean += normal(idx);
    if (interior(pixels[idx])) {
      inner.push_back({0.0f, idx});
      inner_mean += normal(idx);
    }
  }
  for (size_t j = 0; j < pixels.size(); ++j) (*scratch)[pixels[j]] = -1;
  if (static_cast<int>(inner.size()) >= 16 * k) {
    by_distance.swap(inner);
    mean = inner_mean;
  }
  if (static_cast<int>(by_distance.size()) < 4 * k) return false;
  mean.normalize();
  for (auto& [d, idx] : by_distance) d = 1.0f - normal(idx).dot(mean);
  const size_t keep = by_distance.size() * 4 / 5;
  std::nth_element(by_distance.begin(), by_distance.begin() + keep,
                   by_distance.end());
  by_distance.resize(keep);
  // Bisecting k-means: from one cluster, split the widest along its
  // principal axis and refine all by k-means, until there are k (a few
  // stray normals sway neither an axis nor a mean, as they would seed a
  // cluster of their own if the farthest normals did).
  Eigen::Vector3f centre[kMaxParts];
  centre[0] = mean;
  auto nearest_centre = [&](const Eigen::Vector3f& n, int clusters) {
    uint8_t best = 0;
    for (int c = 1; c < clusters; ++c) {
      if (n.dot(centre[c]) > n.dot(centre[best])) {
        best = static_cast<uint8_t>(c);
      }
    }
    return best;
  };
  for (int clusters = 1; clusters < k; ++clusters) {
    // Each cluster's spread about its centre, and the widest one's axis.
    Eigen::Matrix3d scatter[kMaxParts];
    double spread[kMaxParts] = {};
    for (int c = 0; c < clusters; ++c) scatter[c].setZero();
    for (const auto& [d, idx] : by_distance) {
      const int c = nearest_centre(normal(idx), clusters);
      const Eigen::Vector3d off = (normal(idx) - centre[c]).cast<double>();
      scatter[c] += off * off.transpose();
      spread[c] += off.squaredNorm();
    }
    const int widest =
        static_cast<int>(std::max_element(spread, spread + clusters) - spread);
    const Eigen::Vector3f axis =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter[widest])
            .eigenvectors()
            .col(2)
            .cast<float>();
    Eigen::Vector3f side[2] = {Eigen::Vector3f::Zero(),
                               Eigen::Vector3f::Zero()};
    for (const auto& [d, idx] : by_distance) {
      if (nearest_centre(normal(idx), clusters) != widest) continue;
      side[(normal(idx) - centre[widest]).dot(axis) > 0] += normal(idx);
    }
    if (side[0].squaredNorm() == 0 || side[1].squaredNorm() == 0) {
      return false;
    }
    centre[widest] = side[0].normalized();
    centre[clusters] = side[1].normalized();
    for (int iteration = 0; iteration < 4; ++iteration) {
      Eigen::Vector3f sum[kMaxParts];
      for (int c = 0; c <= clusters; ++c) sum[c].setZero();
      for (const auto& [d, idx] : by_distance) {
        sum[nearest_centre(normal(idx), clusters + 1)] += normal(idx);
      }
      for (int c = 0; c <= clusters; ++c) {
        if (sum[c].squaredNorm() == 0) return false;
        centre[c] = sum[c].normalized();
      }
    }
  }
  // The first planes from the pixels whose normals clustered (away from
  // the creases, where the windows mix the faces' normals), then every
  // listed pixel to its nearest plane.
  std::vector<int> core;
  core.reserve(by_distance.size());
  for (const auto& [d, idx] : by_distance) {
    core.push_back(idx);
    (*in_part)[idx] = nearest_centre(normal(idx), k);
  }
  FitParts(grid, pixels, core, *in_part, k, fits);
  for (int c = 0; c < k; ++c) {
    if (!fits[c].ok) return false;
  }
  for (int idx : listed) {
    (*in_part)[idx] = NearestPlane(fits, k, grid.point_cam[pixels[idx]]);
  }
  if (!RefineByDistance(grid, pixels, listed, stride, k, in_part, fits))
    return false;
  // Noise alone splits by distance into interleaved specks; creases into
  // pieces.
  KeepLargestPieces(grid, pixels, listed, stride, k, fits, in_part, scratch);
  return RefineByDistance(grid, pixels, listed, stride, k, in_part, fits,
                          kMaxSettleRounds);
}

// The first look at a region takes a lattice of about kLatticePoints of
// its pixels (every second, third, ... pixel of every second, third, ...
// row).
constexpr int kLatticePoints = 600;
// More than two planes are tried when two remove this share of one's excess.
constexpr double kMinExcessRemoved = 0.10;

// Whether (and how) a region's pixels split into 2 to max_parts planes
// (in_part per pixel; the count returned, 0 = no split). One plane must not
// explain the pixels within the noise; the fewest planes that each explain
// their part, leave significantly less residual (min_gain noise variances a
// plane more) and each meet their nearest other at min_angle_deg or more,
// split it. First on a lattice of the pixels (most regions stop there),
// then on all, from the lattice's planes.
int FindSplit(const PointGrid& grid,
              const std::vector<const SurfaceScale*>& seeds,
              const std::vector<int>& pixels, const NoiseModel& noise,
              const CreaseSplitOptions& options, std::vector<int>* scratch,
              std::vector<uint8_t>* in_part, PartFit* fits) {
  if (static_cast<int>(pixels.size()) < 2 * options.min_part_pixels) return 0;
  // Whether a part's plane explains it within the noise (after ScoreParts):
  // few points far off it (mixed pixels, outliers) and the rest no farther
  // than the noise puts them; stride: the listed pixels' spacing (the
  // extent counts every pixel they stand for, the chi-square slack only the
  // listed ones).
  // Outliers count against a split while a further plane might still
  // explain them (a small face within a part); once no number of planes
  // does, those the parts leave are the data's own (a patch of scanner
  // noise by a crease), and the fewest planes that explain the rest win.
  bool outliers_count = true;
  // The k whose split failed on its outliers alone (then worth a second
  // try without them).
  std::vector<uint8_t> outliers_only(options.max_parts + 1, 0);
  auto planar = [&](const PartFit& fit, int stride) {
    return fit.trimmed_ms <=
           noise.PlanarLimit(fit.noise_sigma,
                             std::sqrt(fit.count * stride * stride), fit.count,
                             options.significance);
  };
  auto few_outliers = [&](const PartFit& fit) {
    return !outliers_count || fit.outlier_share <= options.max_outlier_share;
  };
  in_part->assign(pixels.size(), 0);
  std::vector<int> everyone(pixels.size());
  for (size_t j = 0; j < pixels.size(); ++j) everyone[j] = static_cast<int>(j);
  // One plane on all the pixels (the region is a candidate: Candidates).
  PartFit one;
  FitParts(grid, pixels, everyone, *in_part, 1, &one);
  if (!one.ok) return 0;
  ScoreParts(grid, noise, pixels, everyone, *in_part, 1, 1, &one);
  const int stride = std::max(
      1, static_cast<int>(std::lround(
             std::sqrt(static_cast<double>(pixels.size()) / kLatticePoints))));
  std::vector<int> lattice;
  lattice.reserve(pixels.size() / (stride * stride) + 16);
  for (size_t j = 0; j < pixels.size(); ++j) {
    const int p = pixels[j];
    if ((p % grid.width) % stride == 0 && (p / grid.width) % stride == 0) {
      lattice.push_back(static_cast<int>(j));
    }
  }
  // One plane on the lattice, for the lattice's parts to beat; the one on
  // all the pixels (one) for theirs.
  PartFit one_lattice;
  FitParts(grid, pixels, lattice, *in_part, 1, &one_lattice);
  if (!one_lattice.ok) return 0;
  const double sigma = one.noise_sigma;
  // The planarity the image shows at this extent (NoiseModel::Planarity)
  // hides bends: a V of angle t over L leaves an rms of t L / (8 sqrt 3)
  // about its plane, so planes nearer than the bend that rms allows are not
  // told apart (ABW's wall, 300 pixels wide, bends by 2 degrees; ideal
  // planes by none).
  const double extent_px = std::sqrt(static_cast<double>(pixels.size()));
  const double rho = noise.Planarity(extent_px);
  const double bend_deg =
      std::atan(8.0 * std::sqrt(3.0) * sigma *
                std::sqrt(std::max(0.0, rho * rho - 1.0)) /
                (extent_px * grid.camera.Footprint(one.centroid.z()))) *
      180.0 / M_PI;
  const double min_angle_deg = std::max(options.min_angle_deg, bend_deg);
  // The k planes each explain their part and leave significantly less
  // residual than base, the one plane on the same pixels (listed_stride
  // apart), each at an angle to the nearest other.
  auto passes = [&](int k, const PartFit& base, int listed_stride) {
    double rss = 0.0, nearest_deg = 180.0;
    bool all_planar = true, all_few_outliers = true;
    for (int part = 0; part < k; ++part) {
      const PartFit& fit = fits[part];
      if (fit.count * listed_stride * listed_stride < options.min_part_pixels) {
        return false;
      }
      all_planar &= planar(fit, listed_stride);
      all_few_outliers &= few_outliers(fit);
      for (int other = part + 1; other < k; ++other) {
        const double c = std::min(
            1.0,
            std::abs(fit.plane.normal_cam.dot(fits[other].plane.normal_cam)));
        nearest_deg = std::min(nearest_deg, std::acos(c) * 180.0 / M_PI);
      }
      rss += fit.rss;
    }
    // What one plane leaves over the k planes, in its noise variances. (On
    // a lattice the sums stand for listed_stride^2 times as many pixels: the
    // lattice screens, the full test decides.)
    const bool rest =
        all_planar && nearest_deg >= min_angle_deg &&
        (base.rss - rss) / (sigma * sigma) * listed_stride * listed_stride >=
            options.min_gain * (k - 1);
    if (rest && !all_few_outliers) outliers_only[k] = 1;
    return rest && all_few_outliers;
  };
  // How far the points spread beyond what the noise allows, summed (what
  // the planes must remove to explain them).
  auto excess = [&](const PartFit& fit, int listed_stride) {
    const double limit = noise.PlanarLimit(
        fit.noise_sigma, std::sqrt(fit.count * listed_stride * listed_stride),
        fit.count, options.significance);
    return std::max(0.0, fit.rss - limit * fit.count);
  };
  ScoreParts(grid, noise, pixels, lattice, *in_part, 1, stride, &one_lattice);
  const double excess_one = excess(one_lattice, stride);
  // Seeded from each scale's normals in turn: the coarse windows tell faces
  // a degree or two apart, the fine ones see faces a few pixels wide. More
  // planes are tried only when two leave significantly less residual than
  // one and remove a good part of its excess (a hipped roof's two halves
  // remove about half; two planes on a rough face, outliers or a warp, hardly
  // any).
  double best_gain = 0.0, best_removed = 0.0;
  auto split_lattice = [&](int k) {
    for (const SurfaceScale* scale : seeds) {
      // (Faces a few pixels wide are one side of a split in two.)
      if (k > 2 && scale != seeds.front()) continue;
      if (!SplitK(grid, scale->normals, scale->window / 2, pixels, lattice,
                  stride, k, scratch, in_part, fits)) {
        continue;
      }
      ScoreParts(grid, noise, pixels, lattice, *in_part, k, stride, fits);
      double rss = 0.0;
      for (int part = 0; part < k; ++part) rss += fits[part].rss;
      best_gain = std::max(best_gain, (one_lattice.rss - rss) /
                                          (sigma * sigma) * stride * stride);
      if (k == 2 && excess_one > 0.0) {
        const double left = excess(fits[0], stride) + excess(fits[1], stride);
        best_removed = std::max(best_removed, 1.0 - left / excess_one);
      }
      if (passes(k, one_lattice, stride)) return true;
    }
    return false;
  };
  // The full test of the lattice's split of k: all the pixels, from its
  // planes, refined; every part one piece.
  auto split_all = [&](int k) {
    for (size_t j = 0; j < pixels.size(); ++j) {
      (*in_part)[j] = NearestPlane(fits, k, grid.point_cam[pixels[j]]);
    }
    if (!RefineByDistance(grid, pixels, everyone, 1, k, in_part, fits)) {
      return false;
    }
    // Specks of noise across the borders go to the side around them (specks
    // within specks take a few rounds).
    bool whole = false;
    for (int round = 0; round < 16 && !whole; ++round) {
      whole = KeepLargestPieces(grid, pixels, everyone, 1, k, fits, in_part,
                                scratch);
    }
    if (!whole) return false;
    FitParts(grid, pixels, everyone, *in_part, k, fits);
    ScoreParts(grid, noise, pixels, everyone, *in_part, k, 1, fits);
    return passes(k, one, 1);
  };
  for (int k = 2; k <= options.max_parts; ++k) {
    if (split_lattice(k)) {
      if (split_all(k)) return k;
    } else if (k == 2 && (best_gain < options.min_gain ||
                          best_removed < kMinExcessRemoved)) {
      return 0;
    }
  }
  outliers_count = false;
  for (int k = 2; k <= options.max_parts; ++k) {
    if (outliers_only[k] && split_lattice(k) && split_all(k)) return k;
  }
  return 0;
}

}  // namespace

void CreaseSplitOptions::Check() const {
  if (min_part_pixels < 3) {
    throw std::invalid_argument("crease split: min_part_pixels must be >= 3");
  }
  if (!(min_angle_deg >= 0 && min_angle_deg < 90)) {
    throw std::invalid_argument("crease split: min_angle_deg not in [0, 90)");
  }
  if (!(max_outlier_share >= 0 && max_outlier_share <= 1)) {
    throw std::invalid_argument(
        "crease split: max_outlier_share not in [0, 1]");
  }
  if (!(significance >= 0) || !(min_gain >= 0)) {
    throw std::invalid_argument(
        "crease split: significance and min_gain must be >= 0");
  }
  if (max_parts < 2 || max_parts > kMaxParts) {
    throw std::invalid_argument("crease split: max_parts must be 2 to 4");
  }
  if (rounds < 1 || rounds > 10) {
    throw std::invalid_argument("crease split: rounds must be 1 to 10");
  }
}

namespace {

// Which regions (by label; those marked in tried, large enough) to try: one
// plane leaves the points within three noise limits of it spread more than
// the noise does, or all of them (a shallow crease), or leaves many beyond
// (a steep one); a few beyond are mixed pixels and outliers, which no split
// explains. One pass over the labels lists the pixels of the regions large
// enough; the candidates keep theirs in pixels (by label - 1).
std::vector<uint8_t> Candidates(const PointGrid& grid, const NoiseModel& noise,
                                const CreaseSplitOptions& options,
                                const std::vector<uint8_t>& tried,
                                const Segmentation& segmentation,
                                std::vector<std::vector<int>>* pixels) {
  const std::vector<Region>& regions = segmentation.regions;
  const std::vector<int>& labels = segmentation.labels;
  const size_t count = regions.size();
  std::vector<uint8_t> large(count + 1, 0);
  for (size_t r = 0; r < count; ++r) {
    large[r + 1] =
        tried[r + 1] && regions[r].pixel_count >= 2 * options.min_part_pixels;
  }
  std::vector<MomentSums> sums(count + 1);
  std::vector<NoiseSums> noise_sums(count + 1);
  pixels->assign(count, {});
  for (size_t r = 0; r < count; ++r) {
    sums[r + 1].origin = regions[r].centroid_cam;
    if (large[r + 1]) (*pixels)[r].reserve(regions[r].pixel_count);
  }
  for (size_t i = 0; i < labels.size(); ++i) {
    const int l = labels[i];
    if (l <= 0 || !large[l] || !grid.valid[i]) continue;
    sums[l].Add(grid.point_cam[i]);
    noise_sums[l].Add(grid.point_cam[i].z());
    (*pixels)[l - 1].push_back(static_cast<int>(i));
  }
  std::vector<Plane> plane(count + 1);
  std::vector<double> limit(count + 1, 0.0), sigma(count + 1, 0.0);
  for (size_t l = 1; l <= count; ++l) {
    if (!large[l]) continue;
    const PointMoments moments = sums[l].Moments();
    double rms = 0.0;
    if (moments.count() < 3 || !moments.Fit(grid.camera, &plane[l], &rms)) {
      large[l] = 0;
      continue;
    }
    sigma[l] = noise.NormalSigma(grid.camera, noise_sums[l], moments.Centroid(),
                                 plane[l].normal_cam);
    limit[l] = 3.0 * sigma[l] * noise.Planarity(std::sqrt(moments.count()));
  }
  std::vector<uint8_t> candidate(count + 1, 0);
  for (size_t l = 1; l <= count; ++l) {
    if (!large[l]) {
      std::vector<int>().swap((*pixels)[l - 1]);
      continue;
    }
    double all = 0.0, within = 0.0;
    int outliers = 0;
    for (int i : (*pixels)[l - 1]) {
      const double d = std::abs(plane[l].SignedDistance(grid.point_cam[i]));
      all += d * d;
      if (d <= limit[l]) {
        within += d * d;
      } else {
        ++outliers;
      }
    }
    const int n = sums[l].count;
    const double planar =
        noise.PlanarLimit(sigma[l], std::sqrt(n), n, options.significance);
    const int inliers = n - outliers;
    candidate[l] =
        outliers > options.candidate_outlier_share * n || all / n > planar ||
        (inliers > 0 && within / inliers / kTrimmedVariance > planar);
    if (!candidate[l]) std::vector<int>().swap((*pixels)[l - 1]);
  }
  return candidate;
}

// One round: each region (of those marked in tried, by label) split once
// where it has a crease; tried is then 1 for the labels of the parts.
int SplitRound(const PointGrid& grid,
               const std::vector<const SurfaceScale*>& seeds,
               const NoiseModel& noise, const CreaseSplitOptions& options,
               std::vector<uint8_t>& tried, std::vector<int>& scratch,
               Segmentation* segmentation) {
  std::vector<Region>& regions = segmentation->regions;
  std::vector<int>& labels = segmentation->labels;
  // The regions to try, and their pixels.
  std::vector<std::vector<int>> pixels;
  const std::vector<uint8_t> candidate =
      Candidates(grid, noise, options, tried, *segmentation, &pixels);
  std::vector<uint8_t> in_part;
  int splits = 0;
  const size_t count = regions.size();
  for (size_t r = 0; r < count; ++r) {
    PartFit fits[kMaxParts];
    const int parts = candidate[r + 1]
                          ? FindSplit(grid, seeds, pixels[r], noise, options,
                                      &scratch, &in_part, fits)
                          : 0;
    if (parts == 0) {
      tried[r + 1] = 0;
      continue;
    }
    // Part 0 keeps the region's label, the others get new ones.
    int label_of[kMaxParts];
    for (int p = 0; p < parts; ++p) {
      Region part = regions[r];
      if (p > 0) {
        part.label = static_cast<int>(regions.size()) + 1;
        tried.push_back(1);
      }
      part.plane = fits[p].plane;
      part.rms_residual = std::sqrt(fits[p].rss / fits[p].count);
      part.fit_count = fits[p].count;
      part.centroid_cam = fits[p].centroid;
      label_of[p] = part.label;
      if (p == 0) {
        regions[r] = part;
      } else {
        regions.push_back(part);
      }
    }
    for (size_t k = 0; k < pixels[r].size(); ++k) {
      labels[pixels[r][k]] = label_of[in_part[k]];
    }
    splits += parts - 1;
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
  std::vector<uint8_t> renumbered_tried(ordered.size() + 1, 0);
  for (size_t l = 1; l < renumber.size(); ++l) {
    if (renumber[l] > 0) renumbered_tried[renumber[l]] = tried[l];
  }
  tried = std::move(renumbered_tried);
  // Pixel counts from the labels (invalid pixels the region held stay with
  // its first part).
  for (Region& region : ordered) region.pixel_count = 0;
  for (int l : labels) {
    if (l > 0) ++ordered[l - 1].pixel_count;
  }
  regions = std::move(ordered);
  return splits;
}

}  // namespace

int SplitCreasedRegions(const PointGrid& grid,
                        const std::vector<SurfaceScale>& scales,
                        const NoiseModel& noise,
                        const CreaseSplitOptions& options,
                        Segmentation* segmentation) {
  options.Check();
  if (!options.enabled) return 0;
  // Every region first; then only the parts of those split (a hipped roof's
  // four faces in one region take two rounds).
  if (scales.empty()) return 0;
  std::vector<const SurfaceScale*> seeds = {&scales.front()};
  if (scales.size() > 1) seeds.push_back(&scales.back());
  std::vector<uint8_t> tried(segmentation->regions.size() + 1, 1);
  tried[0] = 0;
  std::vector<int> scratch(segmentation->labels.size(), -1);
  int splits = 0;
  for (int round = 0; round < options.rounds; ++round) {
    const int split =
        SplitRound(grid, seeds, noise, options, tried, scratch, segmentation);
    if (split == 0) break;
    splits += split;
  }
  return splits;
}

}  // namespace rangebrep
