#include "rangebrep/segcomp.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "rangebrep/point_grid.h"

namespace rangebrep {

SegcompSummary RunSegcomp(const std::string& dir,
                          const SegmentationOptions& segmentation,
                          const EvalOptions& eval) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "not a folder");
  // ABW images (abw.test.N.range with N.gt-seg) and labelled range images
  // (NAME.depth.png with NAME.labels.png and no NAME.gt.json).
  static const std::regex kAbw(R"(abw\.test\.\d+\.range)");
  static const std::regex kLabelled(R"((.+)\.depth\.png)");
  std::vector<std::string> inputs;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    std::smatch m;
    if (std::regex_match(name, kAbw)) {
      fs::path truth = entry.path();
      truth.replace_extension(".gt-seg");
      if (fs::exists(truth)) inputs.push_back(entry.path().string());
    } else if (std::regex_match(name, m, kLabelled)) {
      const fs::path prefix = entry.path().parent_path() / m[1].str();
      if (fs::exists(prefix.string() + ".labels.png") &&
          !fs::exists(prefix.string() + ".gt.json")) {
        inputs.push_back(entry.path().string());
      }
    }
  }
  if (inputs.empty()) {
    throw InputError(dir,
                     "no abw.test.*.range with a .gt-seg beside it, nor a "
                     "NAME.depth.png with NAME.labels.png");
  }
  std::sort(inputs.begin(), inputs.end());

  SegcompSummary summary;
  double angle_sum = 0.0;
  int angle_count = 0;
  for (const std::string& path : inputs) {
    const DepthInput input = ReadDepthInput(path);
    const PointGrid grid = MakePointGrid(input.image, input.camera);
    const SegmentationResult result = SegmentPointGrid(grid, segmentation);
    const EvalScene scene = LoadEvalScene(path, eval);
    // The angles of the planes the segmentation fitted (what the next stage
    // uses), not of planes refitted to its label image.
    std::vector<Eigen::Vector3d> normals_cam;
    for (const Region& region : result.segmentation.regions) {
      normals_cam.push_back(region.plane.normal_cam);
    }
    const EvalReport report =
        EvaluateLabels(result.segmentation.labels, normals_cam, scene, eval);
    SegcompImage image;
    image.name = fs::path(path).filename().string();
    image.noise_model = result.noise.Describe();
    image.gt_regions = report.hoover.truth_regions;
    image.correct = report.hoover.correct;
    image.over = report.hoover.over;
    image.under = report.hoover.under;
    image.missed = report.hoover.missed;
    image.noise = report.hoover.noise;
    image.angle_mean_deg = report.angle_mean_deg.value_or(0.0);
    image.segment_ms = result.timings.TotalMs();
    for (double a : report.pair_angles_deg) {
      if (a == a) angle_sum += a, ++angle_count;
    }
    summary.images.push_back(image);
  }
  const double n = static_cast<double>(summary.images.size());
  for (const SegcompImage& image : summary.images) {
    summary.gt_regions += image.gt_regions / n;
    summary.correct += image.correct / n;
    summary.over += image.over / n;
    summary.under += image.under / n;
    summary.missed += image.missed / n;
    summary.noise += image.noise / n;
    summary.segment_ms += image.segment_ms / n;
  }
  summary.angle_mean_deg = angle_count > 0 ? angle_sum / angle_count : 0.0;
  return summary;
}

std::string SegcompTable(const SegcompSummary& summary) {
  std::string out =
      "| image | true regions | correct | angle (deg) | over | under | missed "
      "| noise | ms |\n|---|---|---|---|---|---|---|---|---|\n";
  char line[256];
  for (const SegcompImage& i : summary.images) {
    std::snprintf(line, sizeof line,
                  "| %s | %d | %d | %.2f | %d | %d | %d | %d | %.1f |\n",
                  i.name.c_str(), i.gt_regions, i.correct, i.angle_mean_deg,
                  i.over, i.under, i.missed, i.noise, i.segment_ms);
    out += line;
  }
  std::snprintf(line, sizeof line,
                "| mean | %.1f | %.1f | %.2f | %.1f | %.1f | %.1f | %.1f | "
                "%.1f |\n",
                summary.gt_regions, summary.correct, summary.angle_mean_deg,
                summary.over, summary.under, summary.missed, summary.noise,
                summary.segment_ms);
  out += line;
  out += "\n| image | noise model (rangebrep info) |\n|---|---|\n";
  for (const SegcompImage& i : summary.images) {
    out += "| " + i.name + " | " + i.noise_model + " |\n";
  }
  return out;
}

}  // namespace rangebrep
