#include "segment/region_merge.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <queue>
#include <tuple>
#include <unordered_map>

namespace rangebrep::segment_internal {
namespace {

// How well one plane fits two point sets: the larger, over the two, of the
// mean squared distance to the joint plane relative to what the rougher of
// the two fits (or the noise there) allows. <= 1 means one plane explains
// both. Pieces of one warped face fit themselves more or less well by
// chance, so the smoother piece is held to the rougher one's standard, but
// only when that piece has at least peer_share of its pixels: a small rough
// blob must not loosen the test for a large smooth face. The noise is the
// model's at each region (it grows with depth on a Kinect, with the slope
// on ABW).
double MergeCost(const RegionFit& a, const RegionFit& b,
                 const NoiseModel& noise, const RegionOptions& options,
                 const Camera& camera, RegionFit* merged) {
  merged->moments = a.moments;
  merged->moments.Merge(b.moments);
  merged->ok = merged->moments.Fit(camera, &merged->plane, &merged->rms);
  if (!merged->ok) return std::numeric_limits<double>::infinity();
  const double share = options.merge_peer_share;
  const int count_a = a.moments.count(), count_b = b.moments.count();
  auto sigma = [&](const RegionFit& f) {
    return noise.NormalSigma(camera, f.moments.Centroid(),
                             merged->plane.normal_cam);
  };
  const double sigma_a = sigma(a), sigma_b = sigma(b);
  // A peer rougher than a face can be is two faces merged already: capped,
  // so that merges do not snowball.
  const double peer_a =
      count_a >= share * count_b
          ? std::min(a.rms, options.merge_peer_max_sigmas * sigma_a)
          : 0.0;
  const double peer_b =
      count_b >= share * count_a
          ? std::min(b.rms, options.merge_peer_max_sigmas * sigma_b)
          : 0.0;
  auto relative = [&](const RegionFit& f, double peer_rms, double sigma_f) {
    const double allowed =
        options.merge_rms_factor * std::max({f.rms, peer_rms, sigma_f});
    return f.moments.MeanSquaredDistance(merged->plane) / (allowed * allowed);
  };
  return std::max(relative(a, peer_b, sigma_a), relative(b, peer_a, sigma_b));
}

// Whether the 16 pixels from row[0], the one after them and the 16 below
// carry one label. Not inlined: alone, the compiler vectorises it.
[[gnu::noinline]] bool OneLabel(const int* row, const int* below) {
  int differ = 0;
  for (int k = 0; k < 16; ++k) {
    differ |= (row[k] ^ row[k + 1]) | (row[k] ^ below[k]);
  }
  return differ == 0;
}

// Which labels touch which, as 4-neighbours: for each label, the others,
// ascending.
std::vector<std::vector<int>> TouchingLabels(const std::vector<int>& labels,
                                             int w, int h, size_t label_count) {
  std::vector<std::vector<int>> neighbours(label_count + 1);
  // Borders run along rows and columns: a pair just seen is not looked up.
  int last[2][2] = {{0, 0}, {0, 0}};
  auto touch = [&](int dir, int a, int b) {
    if (b <= 0 || b == a || (last[dir][0] == a && last[dir][1] == b)) return;
    last[dir][0] = a, last[dir][1] = b;
    neighbours[a].push_back(b);
    neighbours[b].push_back(a);
  };
  for (int v = 0; v < h; ++v) {
    const int* row = labels.data() + static_cast<size_t>(v) * w;
    // The last row is its own row below, so it finds no vertical pairs.
    const int* below = v + 1 < h ? row + w : row;
    auto pixel = [&](int u) {
      const int l = row[u];
      if (l <= 0) return;
      if (u + 1 < w) touch(0, l, row[u + 1]);
      touch(1, l, below[u]);
    };
    int u = 0;
    for (; u + 16 < w; u += 16) {
      // Most blocks lie inside one region.
      if (OneLabel(row + u, below + u)) continue;
      for (int k = 0; k < 16; ++k) pixel(u + k);
    }
    for (; u < w; ++u) pixel(u);
  }
  for (std::vector<int>& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return neighbours;
}

// Adds x to the ascending list, if not there.
void InsertSorted(std::vector<int>& list, int x) {
  const auto at = std::lower_bound(list.begin(), list.end(), x);
  if (at == list.end() || *at != x) list.insert(at, x);
}

// Removes x from the ascending list, if there.
void EraseSorted(std::vector<int>& list, int x) {
  const auto at = std::lower_bound(list.begin(), list.end(), x);
  if (at != list.end() && *at == x) list.erase(at);
}

}  // namespace

// Agglomerative merging over the region adjacency graph: the pair with the
// lowest cost merges first, costs of pairs touching a merged region are
// recomputed, until no pair has cost <= 1.
void MergeCoplanarRegions(const PointGrid& grid, const std::vector<int>& labels,
                          const NoiseModel& noise, const RegionOptions& options,
                          std::vector<RegionFit>& fits, UnionFind& sets) {
  std::vector<std::vector<int>> neighbours =
      TouchingLabels(labels, grid.width, grid.height, fits.size());
  struct Candidate {
    double cost;
    int a, b;  // a < b
    bool operator>(const Candidate& o) const {
      return std::tie(cost, a, b) > std::tie(o.cost, o.a, o.b);
    }
  };
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
  std::vector<int> version(fits.size() + 1, 0);
  // The versions of a and b when the pair was last queued, by a << 32 | b.
  std::unordered_map<uint64_t, std::pair<int, int>> seen_versions;
  auto pair_key = [](int a, int b) {
    return static_cast<uint64_t>(a) << 32 | static_cast<uint32_t>(b);
  };
  RegionFit merged;
  auto push = [&](int a, int b) {
    if (a > b) std::swap(a, b);
    if (!fits[a - 1].ok || !fits[b - 1].ok) return;
    const double cost = MergeCost(fits[a - 1], fits[b - 1], noise, options,
                                  grid.camera, &merged);
    if (cost > 1.0) return;
    seen_versions[pair_key(a, b)] = {version[a], version[b]};
    queue.push({cost, a, b});
  };
  for (size_t a = 1; a < neighbours.size(); ++a) {
    for (int b : neighbours[a]) {
      if (static_cast<int>(a) < b) push(static_cast<int>(a), b);
    }
  }
  std::vector<int> roots;
  while (!queue.empty()) {
    const Candidate c = queue.top();
    queue.pop();
    if (sets.Find(c.a) != c.a || sets.Find(c.b) != c.b) continue;
    if (seen_versions[pair_key(c.a, c.b)] !=
        std::make_pair(version[c.a], version[c.b])) {
      continue;  // a newer cost for this pair is queued, or none is valid
    }
    if (MergeCost(fits[c.a - 1], fits[c.b - 1], noise, options, grid.camera,
                  &merged) > 1.0) {
      continue;
    }
    const int root = sets.Union(c.a, c.b);
    const int other = root == c.a ? c.b : c.a;
    fits[root - 1] = merged;
    ++version[root];
    // The neighbours of both, as roots, but for root itself.
    roots.clear();
    for (int n : neighbours[root]) roots.push_back(sets.Find(n));
    for (int n : neighbours[other]) roots.push_back(sets.Find(n));
    std::sort(roots.begin(), roots.end());
    roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
    EraseSorted(roots, root);
    neighbours[root] = roots;
    std::vector<int>().swap(neighbours[other]);
    for (int n : roots) {
      EraseSorted(neighbours[n], other);
      InsertSorted(neighbours[n], root);
      push(root, n);
    }
  }
}

}  // namespace rangebrep::segment_internal
