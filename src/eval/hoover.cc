// The region metric of Hoover et al., "An experimental comparison of range
// image segmentation algorithms", IEEE PAMI 18(7), 1996, section 2.
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rangebrep/eval.h"

namespace rangebrep {
namespace {

// O >= T * P, with a relative slack far below one pixel so that exactly
// T * P (e.g. 8 of 10 at T = 0.8) counts whatever the rounding of T.
bool AtLeast(int64_t overlap, double tolerance, int64_t size) {
  const double bound = tolerance * static_cast<double>(size);
  return static_cast<double>(overlap) >= bound - 1e-12 * bound;
}

// The regions of one image, numbered 0..n-1 in label order.
struct Regions {
  std::vector<int> labels;  // dense index -> label
  std::vector<int64_t> sizes;
  std::unordered_map<int, int> index;  // label -> dense index
};

void CheckLabels(const std::vector<int>& labels, const char* what) {
  for (int label : labels) {
    if (label < 0) {
      throw std::invalid_argument(std::string("CompareRegions: negative ") +
                                  what + " label " + std::to_string(label));
    }
  }
}

Regions CountRegions(const std::vector<int>& labels,
                     const std::vector<uint8_t>& counted) {
  std::map<int, int64_t> sizes;
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] > 0 && (counted.empty() || counted[i])) ++sizes[labels[i]];
  }
  Regions regions;
  for (const auto& [label, size] : sizes) {
    regions.index[label] = static_cast<int>(regions.labels.size());
    regions.labels.push_back(label);
    regions.sizes.push_back(size);
  }
  return regions;
}

}  // namespace

void HooverOptions::Check() const {
  if (!(tolerance > 0.5 && tolerance <= 1.0)) {
    throw std::invalid_argument(
        "tolerance must be in (0.5, 1] (Hoover et al. 1996), got " +
        std::to_string(tolerance));
  }
}

HooverResult CompareRegions(const std::vector<int>& truth,
                            const std::vector<int>& machine,
                            const std::vector<uint8_t>& counted,
                            const HooverOptions& options) {
  options.Check();
  if (truth.size() != machine.size()) {
    throw std::invalid_argument(
        "CompareRegions: truth has " + std::to_string(truth.size()) +
        " pixels, machine " + std::to_string(machine.size()));
  }
  if (!counted.empty() && counted.size() != truth.size()) {
    throw std::invalid_argument(
        "CompareRegions: counted mask has " + std::to_string(counted.size()) +
        " pixels, the images " + std::to_string(truth.size()));
  }
  CheckLabels(truth, "truth");
  CheckLabels(machine, "machine");
  const double t = options.tolerance;

  const Regions tr = CountRegions(truth, counted);
  const Regions mr = CountRegions(machine, counted);
  const int nt = static_cast<int>(tr.labels.size());
  const int nm = static_cast<int>(mr.labels.size());

  // Overlap O_mn of every pair that shares a pixel, keyed by dense indices.
  std::unordered_map<int64_t, int64_t> overlap_of;
  for (size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] <= 0 || machine[i] <= 0 || (!counted.empty() && !counted[i]))
      continue;
    const int64_t key =
        int64_t{mr.index.at(machine[i])} * nt + tr.index.at(truth[i]);
    ++overlap_of[key];
  }
  // Per region, its overlapping partners, in label order for determinism.
  std::vector<std::vector<std::pair<int, int64_t>>> by_truth(nt),
      by_machine(nm);
  for (const auto& [key, o] : overlap_of) {
    const int m = static_cast<int>(key / nt);
    const int n = static_cast<int>(key % nt);
    by_truth[n].push_back({m, o});
    by_machine[m].push_back({n, o});
  }
  for (auto& list : by_truth) std::sort(list.begin(), list.end());
  for (auto& list : by_machine) std::sort(list.begin(), list.end());

  HooverResult result;
  result.truth_regions = nt;
  result.machine_regions = nm;
  for (int n = 0; n < nt; ++n) result.truth_sizes[tr.labels[n]] = tr.sizes[n];
  for (int m = 0; m < nm; ++m) result.machine_sizes[mr.labels[m]] = mr.sizes[m];
  std::vector<bool> truth_done(nt, false), machine_done(nm, false);

  // 1. Correct detection: O_mn >= T P_m and O_mn >= T P_n.
  for (int n = 0; n < nt; ++n) {
    for (const auto& [m, o] : by_truth[n]) {
      if (machine_done[m] || truth_done[n]) continue;
      if (AtLeast(o, t, mr.sizes[m]) && AtLeast(o, t, tr.sizes[n])) {
        truth_done[n] = machine_done[m] = true;
        result.correct_pairs.push_back({mr.labels[m], tr.labels[n], o});
      }
    }
  }
  // 2. Over-segmentation of true region n into x >= 2 machine regions, each
  // O_mi,n >= T P_mi, together sum O >= T P_n. Taking every qualifying
  // machine region maximises the sum, so no subset can do better.
  for (int n = 0; n < nt; ++n) {
    if (truth_done[n]) continue;
    std::vector<int> parts;
    int64_t sum = 0;
    for (const auto& [m, o] : by_truth[n]) {
      if (!machine_done[m] && AtLeast(o, t, mr.sizes[m])) {
        parts.push_back(m);
        sum += o;
      }
    }
    if (parts.size() < 2 || !AtLeast(sum, t, tr.sizes[n])) continue;
    truth_done[n] = true;
    RegionGroup group{tr.labels[n], {}};
    for (int m : parts) {
      machine_done[m] = true;
      group.others.push_back(mr.labels[m]);
    }
    result.over_segmented.push_back(std::move(group));
  }
  // 3. Under-segmentation: machine region m covering x >= 2 true regions,
  // each O_m,ni >= T P_ni, together sum O >= T P_m.
  for (int m = 0; m < nm; ++m) {
    if (machine_done[m]) continue;
    std::vector<int> parts;
    int64_t sum = 0;
    for (const auto& [n, o] : by_machine[m]) {
      if (!truth_done[n] && AtLeast(o, t, tr.sizes[n])) {
        parts.push_back(n);
        sum += o;
      }
    }
    if (parts.size() < 2 || !AtLeast(sum, t, mr.sizes[m])) continue;
    machine_done[m] = true;
    RegionGroup group{mr.labels[m], {}};
    for (int n : parts) {
      truth_done[n] = true;
      group.others.push_back(tr.labels[n]);
    }
    result.under_segmented.push_back(std::move(group));
  }
  // 4, 5. Missed and noise: the rest.
  for (int n = 0; n < nt; ++n) {
    if (!truth_done[n]) result.missed_labels.push_back(tr.labels[n]);
  }
  for (int m = 0; m < nm; ++m) {
    if (!machine_done[m]) result.noise_labels.push_back(mr.labels[m]);
  }
  result.correct = static_cast<int>(result.correct_pairs.size());
  result.over = static_cast<int>(result.over_segmented.size());
  result.under = static_cast<int>(result.under_segmented.size());
  result.missed = static_cast<int>(result.missed_labels.size());
  result.noise = static_cast<int>(result.noise_labels.size());
  return result;
}

}  // namespace rangebrep
