// Helpers shared by the subcommands (commands.h).
#include <filesystem>

#include "cli/commands.h"
#include "rangebrep/errors.h"
#include "rangebrep/step.h"

namespace rangebrep::cli {

void AddDepthInputOptions(CLI::App* sub, std::string* input,
                          DepthInputOptions* read) {
  sub->add_option("INPUT", *input,
                  "NAME.depth.png|.pgm|.tif (camera beside it) or ABW .range")
      ->required();
  sub->add_option("--camera", read->camera_path, "camera JSON");
  sub->add_option("--mask", read->mask_path, "region-of-interest mask");
  sub->add_option("--max-pixels", read->max_pixels,
                  "refuse an image of more pixels than this (read from its "
                  "header, before anything is allocated)")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 40))
      ->capture_default_str();
}

void WriteLabelPng(const std::string& path, const Segmentation& seg) {
  if (seg.regions.size() > 65535) {
    throw Failure("too many regions for a 16-bit label image");
  }
  const std::vector<uint16_t> pixels(seg.labels.begin(), seg.labels.end());
  WritePng16(path, seg.width, seg.height, pixels);
}

void CheckOutputFolder(const std::string& path) {
  if (path.empty()) return;
  const std::filesystem::path folder =
      std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(folder)) {
    throw InputError(path, "its folder does not exist");
  }
}

void RemoveWritten(const std::vector<std::string>& written) {
  for (const std::string& path : written) {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool IsMeshPath(const std::string& path) {
  return EndsWith(path, ".off") || EndsWith(path, ".ply") || IsStepPath(path);
}

bool IsStepPath(const std::string& path) {
  return EndsWith(path, ".step") || EndsWith(path, ".stp");
}

void CheckStepAvailable(const std::string& path) {
  if (IsStepPath(path) && !StepAvailable()) {
    throw std::invalid_argument(
        path +
        ": STEP is not available: rangebrep was built without "
        "OpenCASCADE");
  }
}

std::string StepName(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

void WriteMeshFile(const std::string& path, const PolygonMesh& mesh) {
  if (IsStepPath(path)) {
    WriteFileAtomic(path, MeshToStep(mesh, StepName(path)));
  } else if (EndsWith(path, ".ply")) {
    WritePly(path, mesh);
  } else {
    WriteOff(path, mesh);
  }
}

void ViewSolidFlags::ApplyTo(ViewSolidOptions* options) const {
  options->find_support = !no_support;
  options->sweep_unexplained = unexplained_min_pixels > 0;
  if (unexplained_min_pixels > 0) {
    options->unexplained_min_pixels = unexplained_min_pixels;
  }
}

}  // namespace rangebrep::cli
