// The eval report as one JSON object: what `rangebrep eval` prints.
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rangebrep/eval.h"

namespace rangebrep {
namespace {

// Keys in the order a reader wants them, not sorted.
using json = nlohmann::ordered_json;

json OrNull(const std::optional<double>& value) {
  if (!value || !std::isfinite(*value)) return nullptr;
  return *value;
}

json HooverToJson(const EvalReport& report) {
  const HooverResult& h = report.hoover;
  json pairs = json::array();
  for (size_t k = 0; k < h.correct_pairs.size(); ++k) {
    const RegionPair& p = h.correct_pairs[k];
    const double angle = k < report.pair_angles_deg.size()
                             ? report.pair_angles_deg[k]
                             : std::nan("");
    pairs.push_back({{"machine", p.machine},
                     {"truth", p.truth},
                     {"overlap", p.overlap},
                     {"truth_pixels", h.truth_sizes.at(p.truth)},
                     {"machine_pixels", h.machine_sizes.at(p.machine)},
                     {"angle_deg", OrNull(angle)}});
  }
  json over = json::array();
  for (const RegionGroup& g : h.over_segmented) {
    over.push_back({{"truth", g.label}, {"machine", g.others}});
  }
  json under = json::array();
  for (const RegionGroup& g : h.under_segmented) {
    under.push_back({{"machine", g.label}, {"truth", g.others}});
  }
  return {{"tolerance", report.tolerance},
          {"gt_regions", h.truth_regions},
          {"machine_regions", h.machine_regions},
          {"correct", h.correct},
          {"over", h.over},
          {"under", h.under},
          {"missed", h.missed},
          {"noise", h.noise},
          {"angle_mean_deg", OrNull(report.angle_mean_deg)},
          {"angle_max_deg", OrNull(report.angle_max_deg)},
          {"correct_pairs", pairs},
          {"over_segmented", over},
          {"under_segmented", under},
          {"missed_labels", h.missed_labels},
          {"noise_labels", h.noise_labels}};
}

}  // namespace

std::string EvalReportToJson(const EvalReport& report, int indent) {
  json j;
  j["result"] = report.result_path;
  j["result_kind"] = ResultKindName(report.result_kind);
  j["scene"] = report.scene_name;
  j["scene_kind"] = SceneKindName(report.scene_kind);
  j["hoover"] = HooverToJson(report);
  j["coverage"] = OrNull(report.coverage);
  j["true_pixels"] = report.true_pixels;
  j["depth_pixels"] = report.depth_pixels;
  j["depth_err_median_px"] = OrNull(report.depth_err_median_px);
  j["depth_err_p95_px"] = OrNull(report.depth_err_p95_px);
  j["gt_corners"] = report.gt_corners;
  const bool mesh = report.mesh.has_value();
  j["corners_found"] = mesh ? json(report.corners_found) : json(nullptr);
  j["corner_recall"] = OrNull(report.corner_recall);
  j["corner_err_mean_px"] = OrNull(report.corner_err_mean_px);
  // Mesh structure: null for a label image, so the keys are always there.
  const MeshStructure s = report.mesh.value_or(MeshStructure{});
  auto count = [mesh](int value) { return mesh ? json(value) : json(nullptr); };
  j["vertices"] = count(s.vertices);
  j["faces"] = count(s.faces);
  j["edges"] = count(s.edges);
  j["boundary_edges"] = count(s.boundary_edges);
  j["nonmanifold_edges"] = count(s.nonmanifold_edges);
  j["misoriented_edges"] = count(s.misoriented_edges);
  j["degenerate_faces"] = count(s.degenerate_faces);
  j["max_nonplanarity"] = mesh ? json(s.max_nonplanarity) : json(nullptr);
  // Replace, not throw, on file names that are not UTF-8.
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

}  // namespace rangebrep
