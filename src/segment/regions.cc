// Planar regions (thesis 3.2.5): reference-normal seeds grown over smooth
// pixels, region shrinking, total least squares plane fits with one robust
// refit, growth back to the boundaries by distance to the planes, and the
// merge of adjacent regions whose planes agree.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <set>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "rangebrep/segment.h"
#include "segment/plane_fit.h"

namespace rangebrep {
namespace {

using segment_internal::PointMoments;

struct RegionFit {
  PointMoments moments;
  Plane plane;
  double rms = 0.0;
  bool ok = false;
};

class UnionFind {
 public:
  explicit UnionFind(int n) : parent_(n) {
    std::iota(parent_.begin(), parent_.end(), 0);
  }
  int Find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  // The smaller index stays the root, so results do not depend on order.
  int Union(int a, int b) {
    a = Find(a), b = Find(b);
    if (a > b) std::swap(a, b);
    parent_[b] = a;
    return a;
  }

 private:
  std::vector<int> parent_;
};

// Seeds grown over candidate pixels: 4-connected, each pixel's normal within
// the angle of both the seed's normal and the region's running mean
// (thesis 3.2.5.1, with connectivity instead of a whole-image scan).
int GrowSeeds(const PointGrid& grid, const NormalMap& normals,
              const std::vector<uint8_t>& candidate, double cos_angle,
              int min_seed_pixels, int last_label, std::vector<int>& labels) {
  const int w = grid.width, h = grid.height;
  const int n = w * h;
  std::vector<uint8_t> tried(n, 0);
  std::vector<int> queue;
  queue.reserve(n);
  int next = last_label + 1;
  for (int start = 0; start < n; ++start) {
    if (!candidate[start] || labels[start] != 0 || tried[start]) continue;
    const Eigen::Vector3f seed = normals.normal_cam[start];
    Eigen::Vector3f sum = seed;
    queue.clear();
    queue.push_back(start);
    labels[start] = next;
    for (size_t head = 0; head < queue.size(); ++head) {
      const int p = queue[head];
      const int u = p % w, v = p / w;
      const Eigen::Vector3f mean = sum.normalized();
      const int neighbours[4] = {u > 0 ? p - 1 : -1, u + 1 < w ? p + 1 : -1,
                                 v > 0 ? p - w : -1, v + 1 < h ? p + w : -1};
      for (int q : neighbours) {
        if (q < 0 || !candidate[q] || labels[q] != 0 || tried[q]) continue;
        const Eigen::Vector3f& nq = normals.normal_cam[q];
        if (nq.dot(seed) < cos_angle || nq.dot(mean) < cos_angle) continue;
        labels[q] = next;
        sum += nq;
        queue.push_back(q);
      }
    }
    if (static_cast<int>(queue.size()) < min_seed_pixels) {
      // Too small to seed; its pixels may still join a region later.
      for (int p : queue) labels[p] = 0, tried[p] = 1;
    } else {
      ++next;
    }
  }
  return next - 1;
}

// One 3x3 erosion (thesis 3.2.5.2): a pixel stays when its 8 neighbours all
// carry its label.
std::vector<int> Shrink(const std::vector<int>& labels, int w, int h) {
  std::vector<int> out(labels.size(), 0);
  for (int v = 1; v + 1 < h; ++v) {
    for (int u = 1; u + 1 < w; ++u) {
      const int i = v * w + u;
      const int l = labels[i];
      if (l == 0) continue;
      bool inner = true;
      for (int dv = -1; dv <= 1 && inner; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          if (labels[i + dv * w + du] != l) {
            inner = false;
            break;
          }
        }
      }
      if (inner) out[i] = l;
    }
  }
  return out;
}

// The fit of each region's pixels, then one refit without the points
// farther than refit_sigmas rms from the first plane.
void FitRegions(const PointGrid& grid, const std::vector<int>& labels,
                int first_label, int last_label, double refit_sigmas,
                double noise_sigma, std::vector<RegionFit>& fits) {
  fits.resize(last_label);
  const int count = last_label - first_label + 1;
  if (count <= 0) return;
  std::vector<bool> started(count, false);
  auto index = [&](int l) { return l - first_label; };
  for (size_t i = 0; i < labels.size(); ++i) {
    const int l = labels[i];
    if (l < first_label) continue;
    if (!started[index(l)]) {
      fits[l - 1].moments = PointMoments(grid.point_cam[i]);
      started[index(l)] = true;
    }
    fits[l - 1].moments.Add(grid.point_cam[i]);
  }
  std::vector<PointMoments> inliers(count);
  for (int l = first_label; l <= last_label; ++l) {
    RegionFit& fit = fits[l - 1];
    fit.ok = fit.moments.Fit(grid.camera, &fit.plane, &fit.rms);
    if (fit.ok) inliers[index(l)] = PointMoments(fit.moments.Centroid());
  }
  for (size_t i = 0; i < labels.size(); ++i) {
    const int l = labels[i];
    if (l < first_label || !fits[l - 1].ok) continue;
    const RegionFit& fit = fits[l - 1];
    const double limit = refit_sigmas * std::max(fit.rms, 0.1 * noise_sigma);
    if (std::abs(fit.plane.SignedDistance(grid.point_cam[i])) <= limit) {
      inliers[index(l)].Add(grid.point_cam[i]);
    }
  }
  for (int l = first_label; l <= last_label; ++l) {
    RegionFit refit;
    refit.moments = inliers[index(l)];
    if (fits[l - 1].ok &&
        refit.moments.Fit(grid.camera, &refit.plane, &refit.rms)) {
      refit.ok = true;
      fits[l - 1] = refit;
    }
  }
}

// Seeded region growing (Adams and Bischof 1994) by distance to the
// planes: from the seed pixels, every valid pixel next to a region is queued
// with its distance to that region's plane, relative to the region's
// tolerance (set along the ray, where a range sensor's errors lie, at the
// region's centroid), and pixels are taken nearest first. So where two
// regions meet each pixel goes to the plane it lies on, whichever seed is
// nearer in the image, and no pixel joins a plane farther than tolerated.
std::vector<int> SeededGrowth(const PointGrid& grid,
                              const std::vector<RegionFit>& fits,
                              const std::vector<double>& tolerance,
                              const std::vector<int>& seeds) {
  const int w = grid.width, h = grid.height;
  constexpr int kBuckets = 64;
  struct Entry {
    int pixel;
    int label;
  };
  std::vector<std::vector<Entry>> buckets(kBuckets);
  std::vector<int> labels = seeds;
  std::vector<double> inverse_tolerance(tolerance.size());
  for (size_t k = 0; k < tolerance.size(); ++k) {
    inverse_tolerance[k] = tolerance[k] > 0.0 ? 1.0 / tolerance[k] : 0.0;
  }
  int lowest = kBuckets;
  auto offer = [&](int p) {
    const int u = p % w, v = p / w;
    const int l = labels[p];
    if (l <= 0 || !fits[l - 1].ok) return;
    for (int q : {u > 0 ? p - 1 : -1, u + 1 < w ? p + 1 : -1,
                  v > 0 ? p - w : -1, v + 1 < h ? p + w : -1}) {
      if (q < 0 || labels[q] != 0 || !grid.valid[q]) continue;
      const double relative =
          std::abs(fits[l - 1].plane.SignedDistance(grid.point_cam[q])) *
          inverse_tolerance[l - 1];
      if (!(relative <= 1.0)) continue;
      const int key =
          std::min(kBuckets - 1, static_cast<int>(relative * kBuckets));
      buckets[key].push_back({q, l});
      lowest = std::min(lowest, key);
    }
  };
  for (int p = 0; p < w * h; ++p) offer(p);
  while (lowest < kBuckets) {
    std::vector<Entry>& bucket = buckets[lowest];
    if (bucket.empty()) {
      ++lowest;
      continue;
    }
    // Take the bucket whole (FIFO), then look again from the lowest.
    std::vector<Entry> taking;
    taking.swap(bucket);
    const int level = lowest;
    for (const Entry& e : taking) {
      if (labels[e.pixel] != 0) continue;
      labels[e.pixel] = e.label;
      offer(e.pixel);
    }
    if (lowest == level && buckets[level].empty()) ++lowest;
  }
  return labels;
}

// How well one plane fits two point sets: the larger, over the two, of the
// mean squared distance to the joint plane relative to what the set's own
// fit (or the noise) allows. <= 1 means one plane explains both.
double MergeCost(const RegionFit& a, const RegionFit& b, double noise,
                 double factor, const Camera& camera, RegionFit* merged) {
  merged->moments = a.moments;
  merged->moments.Merge(b.moments);
  merged->ok = merged->moments.Fit(camera, &merged->plane, &merged->rms);
  if (!merged->ok) return std::numeric_limits<double>::infinity();
  auto relative = [&](const RegionFit& f) {
    const double allowed = factor * std::max(f.rms, noise);
    return f.moments.MeanSquaredDistance(merged->plane) / (allowed * allowed);
  };
  return std::max(relative(a), relative(b));
}

// Agglomerative merging over the region adjacency graph: the pair with the
// lowest cost merges first, costs of pairs touching a merged region are
// recomputed, until no pair has cost <= 1.
void MergeCoplanarRegions(const PointGrid& grid, const std::vector<int>& labels,
                          double noise, const RegionOptions& options,
                          std::vector<RegionFit>& fits, UnionFind& sets) {
  const int w = grid.width, h = grid.height;
  std::vector<std::set<int>> neighbours(fits.size() + 1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      const int l = labels[i];
      if (l <= 0) continue;
      for (int j : {u + 1 < w ? i + 1 : -1, v + 1 < h ? i + w : -1}) {
        if (j < 0 || labels[j] <= 0 || labels[j] == l) continue;
        neighbours[l].insert(labels[j]);
        neighbours[labels[j]].insert(l);
      }
    }
  }
  struct Candidate {
    double cost;
    int a, b;  // a < b
    bool operator>(const Candidate& o) const {
      return std::tie(cost, a, b) > std::tie(o.cost, o.a, o.b);
    }
  };
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
  std::vector<int> version(fits.size() + 1, 0);
  std::map<std::pair<int, int>, std::pair<int, int>> seen_versions;
  RegionFit merged;
  auto push = [&](int a, int b) {
    if (a > b) std::swap(a, b);
    if (!fits[a - 1].ok || !fits[b - 1].ok) return;
    const double cost =
        MergeCost(fits[a - 1], fits[b - 1], noise, options.merge_rms_factor,
                  grid.camera, &merged);
    if (cost > 1.0) return;
    seen_versions[{a, b}] = {version[a], version[b]};
    queue.push({cost, a, b});
  };
  for (size_t a = 1; a < neighbours.size(); ++a) {
    for (int b : neighbours[a]) {
      if (static_cast<int>(a) < b) push(static_cast<int>(a), b);
    }
  }
  while (!queue.empty()) {
    const Candidate c = queue.top();
    queue.pop();
    if (sets.Find(c.a) != c.a || sets.Find(c.b) != c.b) continue;
    if (seen_versions[{c.a, c.b}] !=
        std::make_pair(version[c.a], version[c.b])) {
      continue;  // a newer cost for this pair is queued, or none is valid
    }
    if (MergeCost(fits[c.a - 1], fits[c.b - 1], noise, options.merge_rms_factor,
                  grid.camera, &merged) > 1.0) {
      continue;
    }
    const int root = sets.Union(c.a, c.b);
    const int other = root == c.a ? c.b : c.a;
    fits[root - 1] = merged;
    ++version[root];
    for (int n : neighbours[other]) {
      if (n != root) neighbours[root].insert(n);
    }
    neighbours[root].erase(other);
    std::set<int> roots;
    for (int n : neighbours[root]) roots.insert(sets.Find(n));
    roots.erase(root);
    neighbours[root] = roots;
    for (int n : roots) {
      neighbours[n].erase(other);
      neighbours[n].insert(root);
      push(root, n);
    }
  }
}

// The last pixels: valid ones within fill_passes of a region that no plane
// took (mixed pixels at jumps, outliers) go to the neighbouring region with
// the nearest plane, and one-pixel holes of no data inside a region (dropped
// measurements) to that region, so label images describe faces, not only
// the pixels that fit them.
void FillGaps(const PointGrid& grid, const std::vector<Region>& regions,
              int fill_passes, std::vector<int>& labels) {
  const int w = grid.width, h = grid.height;
  auto neighbours = [&](int p, int out[4]) {
    const int u = p % w, v = p / w;
    out[0] = u > 0 ? p - 1 : -1;
    out[1] = u + 1 < w ? p + 1 : -1;
    out[2] = v > 0 ? p - w : -1;
    out[3] = v + 1 < h ? p + w : -1;
  };
  std::vector<std::pair<int, int>> decided;
  int around[4];
  for (int pass = 0; pass < fill_passes; ++pass) {
    decided.clear();
    for (int p = 0; p < w * h; ++p) {
      if (labels[p] != 0 || !grid.valid[p]) continue;
      neighbours(p, around);
      int best = 0;
      double best_distance = 0.0;
      for (int q : around) {
        if (q < 0 || labels[q] <= 0) continue;
        const double distance = std::abs(
            regions[labels[q] - 1].plane.SignedDistance(grid.point_cam[p]));
        if (best == 0 || distance < best_distance) {
          best = labels[q];
          best_distance = distance;
        }
      }
      if (best > 0) decided.emplace_back(p, best);
    }
    if (decided.empty()) break;
    for (const auto& [p, l] : decided) labels[p] = l;
  }
  decided.clear();
  for (int p = 0; p < w * h; ++p) {
    if (labels[p] != 0 || grid.valid[p]) continue;
    neighbours(p, around);
    for (int a = 0; a < 4; ++a) {
      if (around[a] < 0 || labels[around[a]] <= 0) continue;
      int same = 0;
      for (int q : around) same += q >= 0 && labels[q] == labels[around[a]];
      if (same >= 3) {
        decided.emplace_back(p, labels[around[a]]);
        break;
      }
    }
  }
  for (const auto& [p, l] : decided) labels[p] = l;
}

}  // namespace

void RegionOptions::Check() const {
  if (!(angle_deg > 0.0 && angle_deg < 90.0)) {
    throw std::invalid_argument("regions: angle_deg must be in (0, 90)");
  }
  if (shrink_passes < 0 || shrink_passes > 20) {
    throw std::invalid_argument("regions: shrink_passes must be 0 to 20");
  }
  if (!(merge_rms_factor >= 1.0) || !(grow_distance_sigmas >= 0.0) ||
      !(refit_sigmas > 0.0)) {
    throw std::invalid_argument(
        "regions: merge_rms_factor must be >= 1, grow and refit sigmas >= 0");
  }
  if (min_region_pixels < 0) {
    throw std::invalid_argument("regions: min_region_pixels must be >= 0");
  }
}

Segmentation SegmentRegions(const PointGrid& grid, const JumpEdgeMap& jumps,
                            const std::vector<SurfaceScale>& scales,
                            const RegionOptions& options) {
  options.Check();
  const int w = grid.width, h = grid.height;
  const int n = w * h;
  Segmentation seg;
  seg.width = w;
  seg.height = h;
  const int min_pixels = options.min_region_pixels > 0
                             ? options.min_region_pixels
                             : std::max(10, n / 10000);
  const double cos_angle = std::cos(options.angle_deg * M_PI / 180.0);
  auto tolerances = [&](const std::vector<RegionFit>& f) {
    std::vector<double> t(f.size(), 0.0);
    for (size_t k = 0; k < f.size(); ++k) {
      if (!f[k].ok) continue;
      const Eigen::Vector3d c = f[k].moments.Centroid();
      const Eigen::Vector3d ray = grid.camera.IsPinhole()
                                      ? Eigen::Vector3d(c.normalized())
                                      : Eigen::Vector3d::UnitZ();
      const double cosine =
          std::max(0.05, std::abs(f[k].plane.normal_cam.dot(ray)));
      // Along the ray at the centroid, then as a distance from the plane.
      t[k] = options.grow_distance_sigmas *
             std::max(f[k].rms / cosine, jumps.noise_sigma) * cosine;
    }
    return t;
  };

  // Coarse to fine: each scale seeds regions where the regions so far,
  // grown, leave pixels uncovered (narrow faces have no normal at a coarse
  // scale); each plane is fitted to its seed pixels.
  std::vector<int> seeds(n, 0);  // the seed pixels of every region
  std::vector<int> grown(n, 0);
  std::vector<RegionFit> fits;
  int last_label = 0;
  std::vector<uint8_t> candidate(n);
  auto add_seeds = [&](const std::vector<int>& labels, int first_label) {
    // Fit each new plane to its seed region, shrunk away from its boundary
    // where normals and depths are least reliable (small regions whole).
    std::vector<int> core(n, 0);
    for (int i = 0; i < n; ++i) {
      if (labels[i] >= first_label) core[i] = labels[i];
    }
    for (int pass = 0; pass < options.shrink_passes; ++pass) {
      core = Shrink(core, w, h);
    }
    std::vector<int> core_count(last_label + 1, 0);
    for (int l : core) ++core_count[l];
    for (int i = 0; i < n; ++i) {
      const int l = labels[i];
      if (l >= first_label && core_count[l] < 3) core[i] = l;
      if (core[i] > 0) seeds[i] = core[i];
    }
    FitRegions(grid, core, first_label, last_label, options.refit_sigmas,
               jumps.noise_sigma, fits);
    grown = SeededGrowth(grid, fits, tolerances(fits), seeds);
  };
  for (const SurfaceScale& scale : scales) {
    for (int i = 0; i < n; ++i) {
      candidate[i] = grid.valid[i] && grown[i] == 0 &&
                     scale.normals.has_normal[i] && !jumps.is_jump[i] &&
                     !scale.roofs.is_roof[i];
    }
    const int first_label = last_label + 1;
    std::vector<int> seeded = grown;
    last_label = GrowSeeds(grid, scale.normals, candidate, cos_angle,
                           std::max(3, min_pixels / 2), last_label, seeded);
    if (&scale == &scales.front()) seg.labels_before_shrink = seeded;
    add_seeds(seeded, first_label);
  }
  // Last, what no scale could seed (faces whose normals are all noise, e.g.
  // scanner column artefacts): connected leftovers that one plane fits
  // within the noise become regions of their own.
  {
    std::vector<int> leftover(n, 0);
    std::vector<int> queue;
    const int first_label = last_label + 1;
    for (int start = 0; options.leftover_rms_sigmas > 0.0 && start < n;
         ++start) {
      if (!grid.valid[start] || jumps.is_jump[start] || grown[start] != 0 ||
          leftover[start] != 0) {
        continue;
      }
      queue.assign(1, start);
      leftover[start] = -1;
      for (size_t head = 0; head < queue.size(); ++head) {
        const int p = queue[head];
        const int u = p % w, v = p / w;
        for (int q : {u > 0 ? p - 1 : -1, u + 1 < w ? p + 1 : -1,
                      v > 0 ? p - w : -1, v + 1 < h ? p + w : -1}) {
          if (q < 0 || !grid.valid[q] || jumps.is_jump[q] || grown[q] != 0 ||
              leftover[q] != 0) {
            continue;
          }
          leftover[q] = -1;
          queue.push_back(q);
        }
      }
      if (static_cast<int>(queue.size()) < min_pixels) continue;
      PointMoments moments(grid.point_cam[start]);
      for (int p : queue) moments.Add(grid.point_cam[p]);
      Plane plane;
      double rms;
      if (!moments.Fit(grid.camera, &plane, &rms)) continue;
      if (rms > options.leftover_rms_sigmas * jumps.noise_sigma) continue;
      ++last_label;
      for (int p : queue) leftover[p] = last_label;
    }
    if (last_label >= first_label) add_seeds(leftover, first_label);
  }
  seg.labels_shrunk = seeds;
  std::vector<int> labels = grown;
  const int seed_count = last_label;

  // Merge adjacent regions whose planes agree, best pairs first, and grow
  // the merged regions again from their seeds.
  UnionFind sets(seed_count + 1);
  MergeCoplanarRegions(grid, labels, jumps.noise_sigma, options, fits, sets);
  // Regions too small to keep, counted as merged, give their pixels to
  // their neighbours when all grow once more from their seeds.
  std::vector<int> count(seed_count + 1, 0);
  for (int l : labels) {
    if (l > 0) ++count[sets.Find(l)];
  }
  for (int& l : seeds) {
    if (l <= 0) continue;
    l = sets.Find(l);
    if (count[l] < min_pixels || !fits[l - 1].ok) l = 0;
  }
  labels = SeededGrowth(grid, fits, tolerances(fits), seeds);
  count.assign(seed_count + 1, 0);
  for (int l : labels) ++count[l];

  // Final labels, numbered in scan order.
  std::vector<int> renumber(seed_count + 1, 0);
  for (int i = 0; i < n; ++i) {
    const int l = labels[i];
    if (l <= 0) continue;
    if (count[l] < min_pixels || !fits[l - 1].ok) {
      labels[i] = 0;
      continue;
    }
    if (renumber[l] == 0) {
      renumber[l] = static_cast<int>(seg.regions.size()) + 1;
      Region region;
      region.label = renumber[l];
      region.plane = fits[l - 1].plane;
      region.rms_residual = fits[l - 1].rms;
      region.fit_count = fits[l - 1].moments.count();
      region.centroid_cam = fits[l - 1].moments.Centroid();
      seg.regions.push_back(region);
    }
    labels[i] = renumber[l];
    ++seg.regions[labels[i] - 1].pixel_count;
  }
  FillGaps(grid, seg.regions, options.fill_passes, labels);
  for (Region& region : seg.regions) region.pixel_count = 0;
  for (int l : labels) {
    if (l > 0) ++seg.regions[l - 1].pixel_count;
  }
  seg.labels = std::move(labels);
  return seg;
}

}  // namespace rangebrep
