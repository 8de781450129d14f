// rangebrep segment INPUT --labels OUT.png [--ms-seg OUT.ms-seg]: the planar
// regions of a range image (thesis 3.2.1-3.2.6).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "rangebrep/debug_images.h"
#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/reconstruction.h"
#include "rangebrep/segmentation.h"

namespace rangebrep::cli {

void RegisterSegment(CLI::App& app) {
  struct Args {
    std::string input;
    DepthInputOptions read;
    std::string labels;
    std::string ms_seg;
    std::string debug;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "segment", "Planar regions of a range image as a label image");
  AddDepthInputOptions(sub, &args->input, &args->read);
  sub->add_option("--labels", args->labels,
                  "region labels, 16-bit PNG (0 = unlabelled)");
  sub->add_option("--ms-seg", args->ms_seg,
                  "SegComp machine segmentation (Sun rasterfile, regions "
                  "from 10)");
  sub->add_option("--debug", args->debug,
                  "write a PNG of every intermediate map into this folder");
  sub->callback([args] {
    args->read.Check();
    if (args->labels.empty() && args->ms_seg.empty() && args->debug.empty()) {
      throw std::invalid_argument(
          "segment: give --labels, --ms-seg or --debug");
    }
    for (const std::string* path : {&args->labels, &args->ms_seg}) {
      CheckOutputFolder(*path);
    }
    std::string depth_path;
    const PointGrid grid =
        ReadUsablePointGrid(args->input, args->read, &depth_path);
    const SegmentationResult result = SegmentPointGrid(grid);
    const Segmentation& seg = result.segmentation;
    const int regions = static_cast<int>(seg.regions.size());
    if (regions == 0) throw Failure(depth_path + ": no planar region found");
    if (!args->ms_seg.empty() && regions > 245) {
      throw Failure("segment: " + std::to_string(regions) +
                    " regions do not fit an 8-bit .ms-seg (at most 245)");
    }
    if (regions > 65535) {
      throw Failure("segment: too many regions for a 16-bit label image");
    }
    // Each file is written whole (temporary file, rename); if a later one
    // fails, the earlier ones are removed again.
    std::vector<std::string> written;
    try {
      if (!args->labels.empty()) {
        WriteLabelPng(args->labels, seg);
        written.push_back(args->labels);
      }
      if (!args->ms_seg.empty()) {
        std::vector<uint8_t> pixels(seg.labels.size());
        for (size_t i = 0; i < pixels.size(); ++i) {
          pixels[i] =
              seg.labels[i] > 0 ? static_cast<uint8_t>(seg.labels[i] + 9) : 0;
        }
        WriteSunRaster(args->ms_seg, seg.width, seg.height, pixels);
        written.push_back(args->ms_seg);
      }
      if (!args->debug.empty()) {
        WriteSegmentationDebug(args->debug, grid, result);
      }
    } catch (...) {
      RemoveWritten(written);
      throw;
    }
    // The noise model's depth noise over the image's depths.
    const PointGrid::DepthRange depths = grid.Depths();
    std::printf(
        "%s: %d regions, %zu jump lines (depth noise %.3g to %.3g), %.1f ms\n",
        depth_path.c_str(), regions, result.jump_lines.size(),
        result.noise.DepthSigma(depths.nearest),
        result.noise.DepthSigma(depths.deepest), result.timings.TotalMs());
  });
}

}  // namespace rangebrep::cli
