// Planar regions (thesis 3.2.5): reference-normal seeds grown over smooth
// pixels, region shrinking, total least squares plane fits with one robust
// refit, growth back to the boundaries by distance to the planes, the merge
// of adjacent regions whose planes agree (region_merge.cc) and the last
// pixels.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

#include "rangebrep/segment.h"
#include "segment/pixel_bits.h"
#include "segment/plane_fit.h"
#include "segment/region_merge.h"
#include "segment/seeded_growth.h"

namespace rangebrep {
namespace {

using segment_internal::ForNeighbours;
using segment_internal::GrowthPlane;
using segment_internal::kEachByte;
using segment_internal::kHole;
using segment_internal::kOpen;
using segment_internal::kUsable;
using segment_internal::Load8;
using segment_internal::LowestBit;
using segment_internal::MergeCoplanarRegions;
using segment_internal::MomentSums;
using segment_internal::PointMoments;
using segment_internal::RegionFit;
using segment_internal::SeededGrowth;
using segment_internal::UnionFind;

// The first open pixel (kOpen in bits) at or after from, or n: skips eight
// closed ones at a time.
int NextOpen(const uint8_t* bits, int n, int from) {
  int p = from;
  for (; p + 8 <= n; p += 8) {
    if (Load8(bits + p) & (kEachByte * kOpen)) break;
  }
  while (p < n && !(bits[p] & kOpen)) ++p;
  return p;
}

// Pixels, with room for every pixel of the image, allocated once and never
// zeroed: only the part in use is ever touched.
class PixelList {
 public:
  explicit PixelList(int capacity) : data_(new int[capacity]) {}
  size_t size() const { return size_; }
  void resize(size_t size) { size_ = size; }
  void push_back(int pixel) { data_[size_++] = pixel; }
  int operator[](size_t k) const { return data_[k]; }
  int* data() { return data_.get(); }
  const int* data() const { return data_.get(); }
  int* begin() { return data(); }
  int* end() { return data() + size_; }
  const int* begin() const { return data(); }
  const int* end() const { return data() + size_; }

 private:
  std::unique_ptr<int[]> data_;
  size_t size_ = 0;
};

// Raw arrays, so that no store through one forces the others to be
// reloaded in the hot loops.
struct PixelMaps {
  int width;
  int count;      // pixels
  uint8_t* bits;  // PixelBits, kOpen where a seeding may still take a pixel
  int* labels;
};

// Seeds grown over candidate pixels: 4-connected, each pixel's normal within
// the angle of both the seed's normal and the region's running mean
// (thesis 3.2.5.1, with connectivity instead of a whole-image scan). Open
// pixels: the candidates not yet labelled or tried, closed as they are. The
// new labels go into labels and their pixels onto added (the queue of each
// growth is its tail).
int GrowSeeds(const NormalMap& normals, const PixelMaps& maps, double cos_angle,
              int min_seed_pixels, int last_label, PixelList& added) {
  const int w = maps.width, n = maps.count;
  uint8_t* bits = maps.bits;
  int* labels = maps.labels;
  const Eigen::Vector3f* normal = normals.normal_cam.data();
  int next = last_label + 1;
  for (int start = NextOpen(bits, n, 0); start < n;
       start = NextOpen(bits, n, start + 1)) {
    const Eigen::Vector3f seed = normal[start];
    Eigen::Vector3f sum = seed;
    const size_t from = added.size();
    int* queue = added.data() + from;
    int size = 0;
    queue[size++] = start;
    labels[start] = next;
    bits[start] &= ~kOpen;
    for (int head = 0; head < size; ++head) {
      const int p = queue[head];
      // The mean as it is before p's neighbours join, computed only once one
      // of them is close enough to the seed to need it.
      Eigen::Vector3f mean;
      bool have_mean = false;
      ForNeighbours(p, w, bits[p], [&](int q) {
        if (!(bits[q] & kOpen)) return;
        const Eigen::Vector3f& nq = normal[q];
        if (nq.dot(seed) < cos_angle) return;
        if (!have_mean) mean = sum.normalized(), have_mean = true;
        if (nq.dot(mean) < cos_angle) return;
        labels[q] = next;
        bits[q] &= ~kOpen;
        sum += nq;
        queue[size++] = q;
      });
    }
    if (size < min_seed_pixels) {
      // Too small to seed; its pixels stay closed (tried) here but may still
      // join a region later.
      for (int k = 0; k < size; ++k) labels[queue[k]] = 0;
      added.resize(from);
    } else {
      added.resize(from + size);
      ++next;
    }
  }
  return next - 1;
}

// Collects in queue (room for every pixel) the open pixels 4-connected to
// start, closing them; returns how many.
int ConnectedOpen(const PixelMaps& maps, int start, int* queue) {
  const int w = maps.width;
  uint8_t* bits = maps.bits;
  int size = 0;
  queue[size++] = start;
  bits[start] &= ~kOpen;
  for (int head = 0; head < size; ++head) {
    const int p = queue[head];
    ForNeighbours(p, w, bits[p], [&](int q) {
      if (!(bits[q] & kOpen)) return;
      bits[q] &= ~kOpen;
      queue[size++] = q;
    });
  }
  return size;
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

// out[i] = whether pixel i is usable and unlabelled (restrict, so the byte
// stores do not stop the loop vectorising).
void UsableFree(const uint8_t* __restrict bits, const int* __restrict labels,
                int n, uint8_t* __restrict out) {
  for (int i = 0; i < n; ++i) {
    out[i] = ((bits[i] & kUsable) != 0) & (labels[i] == 0);
  }
}

// kOpen in bits[i] exactly where pixel i is usable and unlabelled.
void OpenUsableFree(const int* __restrict labels, int n,
                    uint8_t* __restrict bits) {
  for (int i = 0; i < n; ++i) {
    const int open = ((bits[i] & kUsable) != 0) & (labels[i] == 0);
    bits[i] = static_cast<uint8_t>((bits[i] & ~kOpen) | open * kOpen);
  }
}

// The same, only where the pixel has a normal and is no roof edge.
void OpenSmoothFree(const int* __restrict labels,
                    const uint8_t* __restrict has_normal,
                    const uint8_t* __restrict is_roof, int n,
                    uint8_t* __restrict bits) {
  for (int i = 0; i < n; ++i) {
    const int open = ((bits[i] & kUsable) != 0) & (labels[i] == 0) &
                     (has_normal[i] != 0) & (is_roof[i] == 0);
    bits[i] = static_cast<uint8_t>((bits[i] & ~kOpen) | open * kOpen);
  }
}

// Part of a list of pixels.
struct PixelRange {
  const int* first;
  const int* last;
  const int* begin() const { return first; }
  const int* end() const { return last; }
};

// Adds the points of pixels (ascending, labelled >= first_label) to
// sums[label - first_label] where take says so. The sums of a run of one
// label stay in registers.
template <typename Take>
void Accumulate(const PointGrid& grid, const std::vector<int>& labels,
                PixelRange pixels, int first_label,
                std::vector<MomentSums>& sums, Take& take) {
  const Eigen::Vector3d* points = grid.point_cam.data();
  const int* label = labels.data();
  int current = 0;
  MomentSums run;
  for (int p : pixels) {
    const int l = label[p];
    const Eigen::Vector3d& point = points[p];
    if (l != current) {
      if (current != 0) sums[current - first_label] = run;
      current = l;
      run = sums[l - first_label];
      take.Begin(l, point, run);
    }
    if (take(point)) run.Add(point);
  }
  if (current != 0) sums[current - first_label] = run;
}

// The first pass: every point, each label's origin its first point.
struct TakeAll {
  void Begin(int, const Eigen::Vector3d& point, MomentSums& run) const {
    if (run.count == 0) run.origin = point;
  }
  bool operator()(const Eigen::Vector3d&) const { return true; }
};

// The refit: the points near the first plane.
struct TakeInliers {
  TakeInliers(const std::vector<RegionFit>& fits, double refit_sigmas,
              double noise_sigma)
      : fits(fits), refit_sigmas(refit_sigmas), noise_sigma(noise_sigma) {}

  const std::vector<RegionFit>& fits;
  const double refit_sigmas, noise_sigma;
  bool ok = false;  // of the label being summed
  Plane plane;
  double limit = 0.0;

  void Begin(int l, const Eigen::Vector3d&, MomentSums&) {
    const RegionFit& fit = fits[l - 1];
    ok = fit.ok;
    plane = fit.plane;
    limit = refit_sigmas * std::max(fit.rms, 0.1 * noise_sigma);
  }
  bool operator()(const Eigen::Vector3d& point) const {
    return ok && std::abs(plane.SignedDistance(point)) <= limit;
  }
};

// The fit of each region's pixels (pixels: those labelled first_label to
// last_label, ascending), then one refit without the points farther than
// refit_sigmas rms from the first plane.
void FitRegions(const PointGrid& grid, const std::vector<int>& labels,
                PixelRange pixels, int first_label, int last_label,
                double refit_sigmas, double noise_sigma,
                std::vector<RegionFit>& fits) {
  fits.resize(last_label);
  const int count = last_label - first_label + 1;
  if (count <= 0) return;
  std::vector<MomentSums> sums(count);
  TakeAll all;
  Accumulate(grid, labels, pixels, first_label, sums, all);
  for (int l = first_label; l <= last_label; ++l) {
    RegionFit& fit = fits[l - 1];
    fit.moments = sums[l - first_label].Moments();
    fit.ok = fit.moments.Fit(grid.camera, &fit.plane, &fit.rms);
    sums[l - first_label] = MomentSums();
    if (fit.ok) sums[l - first_label].origin = fit.moments.Centroid();
  }
  TakeInliers inliers(fits, refit_sigmas, noise_sigma);
  Accumulate(grid, labels, pixels, first_label, sums, inliers);
  for (int l = first_label; l <= last_label; ++l) {
    RegionFit refit;
    refit.moments = sums[l - first_label].Moments();
    if (fits[l - 1].ok &&
        refit.moments.Fit(grid.camera, &refit.plane, &refit.rms)) {
      refit.ok = true;
      fits[l - 1] = refit;
    }
  }
}

// The last pixels: valid ones within fill_passes of a region that no plane
// took (mixed pixels at jumps, outliers) go to the neighbouring region with
// the nearest plane, and one-pixel holes of no data inside a region (dropped
// measurements) to that region, so label images describe faces, not only
// the pixels that fit them. Counts the pixels it gives each region.
void FillGaps(const PointGrid& grid, const std::vector<uint8_t>& bits,
              int fill_passes, std::vector<Region>& regions,
              std::vector<int>& labels) {
  const int w = grid.width, h = grid.height;
  std::vector<std::pair<int, int>> decided;
  auto apply = [&] {
    for (const auto& [p, l] : decided) {
      labels[p] = l;
      ++regions[l - 1].pixel_count;
    }
  };
  for (int pass = 0; pass < fill_passes; ++pass) {
    decided.clear();
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const int p = v * w + u;
        if (labels[p] != 0 || !grid.valid[p]) continue;
        const int around[4] = {u > 0 ? p - 1 : -1, u + 1 < w ? p + 1 : -1,
                               v > 0 ? p - w : -1, v + 1 < h ? p + w : -1};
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
    }
    if (decided.empty()) break;
    apply();
  }
  // Holes: only invalid pixels with 3 valid neighbours can have 3 labelled
  // ones (labels lie on valid pixels), and few have; 8 at a time.
  decided.clear();
  const int n = w * h;
  for (int start = 0; start < n; start += 8) {
    if (start + 8 <= n && !(Load8(bits.data() + start) & (kEachByte * kHole))) {
      continue;
    }
    for (int p = start; p < std::min(start + 8, n); ++p) {
      if (!(bits[p] & kHole) || labels[p] != 0) continue;
      int around[4] = {0, 0, 0, 0};  // the neighbours' labels, 0 if none
      int k = 0;
      ForNeighbours(p, w, bits[p], [&](int q) { around[k++] = labels[q]; });
      for (int l : around) {
        if (l <= 0) continue;
        int same = 0;
        for (int m : around) same += m == l;
        if (same >= 3) {
          decided.emplace_back(p, l);
          break;
        }
      }
    }
  }
  apply();
}

// Puts the pixels of the image (of n pixels) that pixels lists from index
// from on in scan order, calling visit(p) for each in that order.
template <typename Visit>
void ToScanOrder(int n, size_t from, PixelList& pixels, Visit&& visit) {
  const size_t count = pixels.size() - from;
  // A bitmap costs a word per 64 pixels of the image, a sort some per pixel
  // listed and level.
  if (count * 256 < static_cast<size_t>(n)) {
    std::sort(pixels.begin() + from, pixels.end());
    for (const int* p = pixels.begin() + from; p != pixels.end(); ++p) {
      visit(*p);
    }
    return;
  }
  // Many: mark them in a bitmap, read it back in order.
  std::vector<uint64_t> marked((n + 63) / 64, 0);
  for (const int* p = pixels.begin() + from; p != pixels.end(); ++p) {
    marked[*p >> 6] |= uint64_t{1} << (*p & 63);
  }
  int* out = pixels.data() + from;
  for (size_t word = 0; word < marked.size(); ++word) {
    for (uint64_t bits = marked[word]; bits != 0; bits &= bits - 1) {
      const int p = static_cast<int>(word * 64) + LowestBit(bits);
      *out++ = p;
      visit(p);
    }
  }
}

// One SegmentRegions call. grown_ is always seeds_ plus the pixels the last
// growth labelled, and the stages share their buffers, so no label image is
// copied or allocated more than once.
class Segmenter {
 public:
  Segmenter(const PointGrid& grid, const JumpEdgeMap& jumps,
            const NoiseModel& noise, const RegionOptions& options)
      : grid_(grid),
        jumps_(jumps),
        noise_(noise),
        options_(options),
        n_(grid.width * grid.height),
        min_pixels_(options.min_region_pixels > 0 ? options.min_region_pixels
                                                  : std::max(10, n_ / 10000)),
        cos_angle_(std::cos(options.angle_deg * M_PI / 180.0)),
        bits_(segment_internal::PixelBits(grid, jumps.is_jump)),
        seeds_(n_, 0),
        grown_(n_, 0),
        seed_counts_(1, 0),
        seed_pixels_(n_),
        growth_(grid) {}

  // The usable pixels no region has grown over: where the next scale's
  // maps are read.
  std::vector<uint8_t> Uncovered() const {
    std::vector<uint8_t> needed(n_);
    UsableFree(bits_.data(), grown_.data(), n_, needed.data());
    return needed;
  }

  // Seeds regions where the regions so far, grown, leave pixels uncovered
  // (narrow faces have no normal at a coarse scale).
  void SeedScale(const SurfaceScale& scale, bool first_scale) {
    OpenFree(scale.normals.has_normal.data(), scale.roofs.is_roof.data());
    const int first_label = last_label_ + 1;
    last_label_ =
        GrowSeeds(scale.normals, Maps(), cos_angle_,
                  std::max(3, min_pixels_ / 2), last_label_, seed_pixels_);
    if (first_scale) seg_.labels_before_shrink = grown_;
    AddSeeds(first_label);
  }

  // What no scale could seed (faces whose normals are all noise, e.g.
  // scanner column artefacts): connected leftovers that one plane fits
  // within the noise become regions of their own.
  void SeedLeftovers() {
    if (!(options_.leftover_rms_sigmas > 0.0)) return;
    OpenFree(nullptr, nullptr);
    const int first_label = last_label_ + 1;
    const PixelMaps maps = Maps();
    for (int start = NextOpen(maps.bits, n_, 0); start < n_;
         start = NextOpen(maps.bits, n_, start + 1)) {
      const size_t from = seed_pixels_.size();
      int* queue = seed_pixels_.data() + from;  // the list's tail
      const int size = ConnectedOpen(maps, start, queue);
      if (size < min_pixels_) continue;
      MomentSums sums;
      sums.origin = grid_.point_cam[start];
      for (int k = 0; k < size; ++k) sums.Add(grid_.point_cam[queue[k]]);
      Plane plane;
      double rms;
      if (!sums.Moments().Fit(grid_.camera, &plane, &rms)) continue;
      // At the noise model's noise there, as the growth (at least the
      // image's robust estimate).
      const double sigma =
          std::max(jumps_.noise_sigma,
                   noise_.NormalSigma(grid_.camera, sums.Moments().Centroid(),
                                      plane.normal_cam));
      if (rms > options_.leftover_rms_sigmas * sigma) continue;
      ++last_label_;
      for (int k = 0; k < size; ++k) grown_[queue[k]] = last_label_;
      seed_pixels_.resize(from + size);
    }
    AddSeeds(first_label);
  }

  // Merges adjacent regions whose planes agree, grows the merged regions
  // again from their seeds and numbers the final ones in scan order.
  Segmentation Finish() {
    const int seed_count = last_label_;
    UnionFind sets(seed_count + 1);
    MergeCoplanarRegions(grid_, grown_, noise_, options_, fits_, sets);
    // Regions too small to keep, counted as merged, give their pixels to
    // their neighbours when all grow once more from their seeds.
    std::vector<int> size = seed_counts_;
    for (int p : growth_.grown()) ++size[grown_[p]];
    std::vector<int> merged_size(seed_count + 1, 0);
    for (int l = 1; l <= seed_count; ++l) merged_size[sets.Find(l)] += size[l];
    std::vector<int> relabel(seed_count + 1, 0);
    std::vector<int> count(seed_count + 1, 0);  // after the last growth
    for (int l = 1; l <= seed_count; ++l) {
      const int root = sets.Find(l);
      if (merged_size[root] >= min_pixels_ && fits_[root - 1].ok) {
        relabel[l] = root;
        count[root] += seed_counts_[l];
      }
    }
    // Back to the seeds, relabelled.
    for (int p : growth_.grown()) grown_[p] = 0;
    for (int p : seed_pixels_) {
      grown_[p] = relabel[seeds_[p]];
      if (grown_[p] == 0) growth_.Unseed(p);
    }
    seg_.labels_shrunk = std::move(seeds_);
    growth_.Run(bits_, GrowthPlanes(), grown_);
    SettleBorders();
    for (int p : growth_.grown()) ++count[grown_[p]];
    Renumber(count);
    FillGaps(grid_, bits_, options_.fill_passes, seg_.regions, grown_);
    seg_.width = grid_.width;
    seg_.height = grid_.height;
    seg_.labels = std::move(grown_);
    return std::move(seg_);
  }

 private:
  // Opens the usable pixels no region has grown over, those with a normal
  // and no roof edge only where has_normal and is_roof are given.
  void OpenFree(const uint8_t* has_normal, const uint8_t* is_roof) {
    if (has_normal == nullptr) {
      OpenUsableFree(grown_.data(), n_, bits_.data());
    } else {
      OpenSmoothFree(grown_.data(), has_normal, is_roof, n_, bits_.data());
    }
  }

  // The growth hands a pixel near a crease to whichever region reaches it
  // first; a grown pixel beside another region goes to the one whose plane
  // it lies nearer, all of a pass's moves at once, for border_passes
  // passes (seeds never move).
  void SettleBorders() {
    const int w = grid_.width;
    // One byte per label (0: none) for the test of every neighbour.
    std::vector<uint8_t> has_plane(fits_.size() + 1, 0);
    for (size_t k = 0; k < fits_.size(); ++k) has_plane[k + 1] = fits_[k].ok;
    const uint8_t* bits = bits_.data();
    const Eigen::Vector3d* points = grid_.point_cam.data();
    int* label = grown_.data();
    std::vector<std::pair<int, int>> moves;
    // Where p goes (its own label if it stays): a function of its label and
    // its neighbours' only.
    auto destination = [&](int p) {
      const int l = label[p];
      if (l <= 0 || !has_plane[l]) return l;
      double nearest = -1.0;
      int nearest_label = l;
      ForNeighbours(p, w, bits[p], [&](int q) {
        const int m = label[q];
        if (m <= 0 || m == l || m == nearest_label || !has_plane[m]) return;
        if (nearest < 0.0) {
          nearest = std::abs(fits_[l - 1].plane.SignedDistance(points[p]));
        }
        const double d = std::abs(fits_[m - 1].plane.SignedDistance(points[p]));
        if (d < nearest) nearest = d, nearest_label = m;
      });
      return nearest_label;
    };
    auto consider = [&](int p) {
      const int m = destination(p);
      if (m != label[p]) moves.push_back({p, m});
    };
    // The first pass looks at every grown pixel; a later one only where a
    // label changed in the pass before, at the moved pixels and their
    // neighbours (elsewhere nothing it depends on changed, and it stayed).
    std::vector<int> changed;
    for (int pass = 0; pass < options_.border_passes; ++pass) {
      moves.clear();
      if (pass == 0) {
        for (int p : growth_.grown()) consider(p);
      } else {
        for (int p : changed) {
          // Seeds never move (labelled pixels that are not grown ones).
          if (!growth_.Seeded(p)) consider(p);
          ForNeighbours(p, w, bits[p], [&](int q) {
            if (!growth_.Seeded(q)) consider(q);
          });
        }
      }
      if (moves.empty()) break;
      changed.clear();
      for (const auto& [p, m] : moves) label[p] = m, changed.push_back(p);
    }
  }

  PixelMaps Maps() { return {grid_.width, n_, bits_.data(), grown_.data()}; }

  // Makes the new labels (first_label on, pixels listed in seed_pixels_
  // after the seeds) seeds, fits their planes and grows all regions again
  // from their seeds.
  void AddSeeds(int first_label) {
    // Nothing new: seeds, planes and hence the growth stay as they are.
    if (first_label > last_label_) return;
    seed_counts_.resize(last_label_ + 1, 0);
    const size_t from = seed_count_;
    const std::vector<int>* fit_labels = &grown_;
    std::vector<int> core;
    if (options_.shrink_passes == 0) {
      int* seed = seeds_.data();
      const int* grown = grown_.data();
      int* seed_counts = seed_counts_.data();
      ToScanOrder(n_, from, seed_pixels_, [&](int p) {
        seed[p] = grown[p];
        ++seed_counts[grown[p]];
        growth_.Seed(p);
      });
    } else {
      core = ShrunkSeeds(first_label);
      fit_labels = &core;
    }
    seed_count_ = seed_pixels_.size();
    const PixelRange added = {seed_pixels_.data() + from,
                              seed_pixels_.data() + seed_count_};
    FitRegions(grid_, *fit_labels, added, first_label, last_label_,
               options_.refit_sigmas, jumps_.noise_sigma, fits_);
    for (int p : growth_.grown()) grown_[p] = 0;  // back to the seeds
    growth_.Run(bits_, GrowthPlanes(), grown_);
  }

  // The new regions shrunk away from their boundaries, where normals and
  // depths are least reliable (small regions whole), become the seeds; the
  // rest of their pixels are freed. Returns the shrunk label image.
  std::vector<int> ShrunkSeeds(int first_label) {
    const int w = grid_.width, h = grid_.height;
    std::vector<int> core(n_, 0);
    for (int i = 0; i < n_; ++i) {
      if (grown_[i] >= first_label) core[i] = grown_[i];
    }
    for (int pass = 0; pass < options_.shrink_passes; ++pass) {
      core = Shrink(core, w, h);
    }
    std::vector<int> core_count(last_label_ + 1, 0);
    for (int l : core) ++core_count[l];
    seed_pixels_.resize(seed_count_);
    for (int i = 0; i < n_; ++i) {
      const int l = grown_[i];
      if (l >= first_label && core_count[l] < 3) core[i] = l;
      if (core[i] > 0) {
        seeds_[i] = core[i];
        ++seed_counts_[core[i]];
        growth_.Seed(i);
        seed_pixels_.push_back(i);
      } else if (l >= first_label) {
        grown_[i] = 0;
      }
    }
    return core;
  }

  // Each plane with its growth tolerance, set along the ray (where a range
  // sensor's errors lie) at the region's centroid.
  std::vector<GrowthPlane> GrowthPlanes() const {
    std::vector<GrowthPlane> planes(fits_.size());
    for (size_t k = 0; k < fits_.size(); ++k) {
      const RegionFit& f = fits_[k];
      if (!f.ok) continue;
      const Eigen::Vector3d c = f.moments.Centroid();
      const Eigen::Vector3d ray = grid_.camera.IsPinhole()
                                      ? Eigen::Vector3d(c.normalized())
                                      : Eigen::Vector3d::UnitZ();
      const double cosine =
          std::max(0.05, std::abs(f.plane.normal_cam.dot(ray)));
      // Along the ray at the centroid, then as a distance from the plane.
      // The fit's rms along the ray counts up to grow_max_rough_sigmas noise
      // sigmas: an edge-on face's rms (its mixed pixels) over a cosine near
      // 0 would otherwise let it reach across every face beside its line.
      // The depth noise there: the noise model's at the centroid's depth (a
      // Kinect's grows tenfold across a room), at least the image's robust
      // estimate.
      const double sigma =
          std::max(jumps_.noise_sigma, noise_.DepthSigma(c.z()));
      const double rough_ray =
          std::min(f.rms / cosine, options_.grow_max_rough_sigmas * sigma);
      const double tolerance =
          options_.grow_distance_sigmas * std::max(rough_ray, sigma) * cosine;
      // Rough regions (warped faces, or two faces no merge should have
      // joined) reach farther, but do not rank their pixels nearer for
      // it: a pixel joins first the region it lies nearest to, measured
      // against at most a noise-level region's tolerance.
      const double rank_distance =
          std::min(tolerance, options_.grow_distance_sigmas * sigma);
      planes[k].plane = f.plane;
      planes[k].inverse_tolerance = tolerance > 0.0 ? 1.0 / tolerance : 0.0;
      planes[k].inverse_rank_distance =
          rank_distance > 0.0 ? 1.0 / rank_distance : 0.0;
      planes[k].ok = true;
    }
    return planes;
  }

  // Final labels, numbered in scan order; regions with fewer than
  // min_pixels_ pixels (count) or no plane are dropped.
  void Renumber(const std::vector<int>& count) {
    constexpr int kUnseen = -1;
    std::vector<int> renumber(count.size(), kUnseen);  // 0: dropped
    renumber[0] = 0;
    int* label = grown_.data();
    const int n = n_;
    // Labels come in runs along the rows: a run's new label is looked up once.
    int last = 0, last_renumbered = 0;
    for (int i = 0; i < n; ++i) {
      const int l = label[i];
      if (l != last) {
        if (renumber[l] == kUnseen) {
          renumber[l] = count[l] < min_pixels_ || !fits_[l - 1].ok
                            ? 0
                            : NewRegion(l, count[l]);
        }
        last = l, last_renumbered = renumber[l];
      }
      label[i] = last_renumbered;
    }
  }

  int NewRegion(int l, int pixel_count) {
    const RegionFit& fit = fits_[l - 1];
    Region region;
    region.label = static_cast<int>(seg_.regions.size()) + 1;
    region.pixel_count = pixel_count;
    region.plane = fit.plane;
    region.rms_residual = fit.rms;
    region.fit_count = fit.moments.count();
    region.centroid_cam = fit.moments.Centroid();
    seg_.regions.push_back(region);
    return region.label;
  }

  const PointGrid& grid_;
  const JumpEdgeMap& jumps_;
  const NoiseModel& noise_;
  const RegionOptions& options_;
  const int n_;
  const int min_pixels_;
  const double cos_angle_;
  std::vector<uint8_t> bits_;  // PixelBits, and kOpen while seeding
  std::vector<int> seeds_;     // the seed pixels of every region
  std::vector<int> grown_;
  std::vector<int> seed_counts_;  // seed pixels per label
  // The seed pixels (in scan order for each seeding), then those of the
  // regions the seeding under way found.
  PixelList seed_pixels_;
  size_t seed_count_ = 0;  // of seed_pixels_
  std::vector<RegionFit> fits_;
  int last_label_ = 0;
  SeededGrowth growth_;
  Segmentation seg_;
};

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
  if (!(grow_max_rough_sigmas >= 1.0)) {
    throw std::invalid_argument("regions: grow_max_rough_sigmas must be >= 1");
  }
  if (!(merge_peer_share >= 0.0) || !(merge_peer_max_sigmas >= 0.0)) {
    throw std::invalid_argument(
        "regions: merge_peer_share and merge_peer_max_sigmas must be >= 0");
  }
  if (border_passes < 0 || border_passes > 100) {
    throw std::invalid_argument("regions: border_passes must be 0 to 100");
  }
  if (min_region_pixels < 0 || fill_passes < 0 || fill_passes > 100) {
    throw std::invalid_argument(
        "regions: min_region_pixels must be >= 0, fill_passes 0 to 100");
  }
  if (!(leftover_rms_sigmas >= 0.0)) {
    throw std::invalid_argument("regions: leftover_rms_sigmas must be >= 0");
  }
}

Segmentation SegmentRegions(const PointGrid& grid, const JumpEdgeMap& jumps,
                            const NoiseModel& noise,
                            const std::vector<SurfaceScale>& scales,
                            const RegionOptions& options) {
  return SegmentRegions(
      grid, jumps, noise, static_cast<int>(scales.size()),
      [&](int k, const std::vector<uint8_t>&) -> const SurfaceScale& {
        return scales[k];
      },
      options);
}

Segmentation SegmentRegions(const PointGrid& grid, const JumpEdgeMap& jumps,
                            const NoiseModel& noise, int scale_count,
                            const ScaleMaker& make,
                            const RegionOptions& options) {
  options.Check();
  // Coarse to fine: each scale seeds regions where the regions so far leave
  // pixels uncovered; each plane is fitted to its seed pixels.
  Segmenter segmenter(grid, jumps, noise, options);
  for (int k = 0; k < scale_count; ++k) {
    // (Before the first scale every usable pixel is uncovered.)
    const std::vector<uint8_t> needed =
        k == 0 ? std::vector<uint8_t>() : segmenter.Uncovered();
    segmenter.SeedScale(make(k, needed), k == 0);
  }
  segmenter.SeedLeftovers();
  return segmenter.Finish();
}

}  // namespace rangebrep
