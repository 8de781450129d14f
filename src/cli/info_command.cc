// rangebrep info INPUT: reads a range image and its camera and describes
// them, the first check a user makes of a new scanner's files.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "rangebrep/io.h"
#include "rangebrep/noise_model.h"
#include "rangebrep/point_grid.h"

namespace rangebrep::cli {

void RegisterInfo(CLI::App& app) {
  struct Args {
    std::string input;
    DepthInputOptions read;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "info", "Describe a range image and its camera (size, model, depths)");
  sub->add_option("INPUT", args->input,
                  "NAME.depth.png|.pgm|.tif (camera beside it) or ABW .range")
      ->required();
  sub->add_option("--camera", args->read.camera_path,
                  "camera JSON (default: NAME.camera.json beside INPUT)");
  sub->add_option(
      "--mask", args->read.mask_path,
      "region-of-interest mask (default: NAME.mask.png if present)");
  sub->callback([args] {
    args->read.Check();
    const DepthInput input = ReadDepthInput(args->input, args->read);
    const PointGrid grid = MakePointGrid(input.image, input.camera);
    const Camera& c = input.camera;
    const PointGrid::DepthRange depths = grid.Depths();
    const double z_min = depths.nearest, z_max = depths.deepest;
    const int valid = grid.CountValid();
    std::printf("%s: %dx%d, %s camera", input.depth_path.c_str(), c.width,
                c.height, CameraModelName(c.model));
    if (c.IsPinhole()) {
      std::printf(" (fx %.6g, fy %.6g, cx %.6g, cy %.6g)\n", c.fx, c.fy, c.cx,
                  c.cy);
    } else {
      std::printf(" (pixel size %.6g, cx %.6g, cy %.6g)\n", c.pixel_size, c.cx,
                  c.cy);
    }
    std::printf("  camera: %s\n", input.camera_path.empty()
                                      ? "USF ABW calibration (by file name)"
                                      : input.camera_path.c_str());
    if (!input.mask_path.empty()) {
      std::printf("  mask: %s\n", input.mask_path.c_str());
    }
    std::printf("  usable pixels: %d of %d (%.1f%%)\n", valid,
                c.width * c.height, 100.0 * valid / (c.width * c.height));
    if (valid > 0) {
      std::printf("  depth: %.6g to %.6g; pixel footprint %.4g to %.4g\n",
                  z_min, z_max, c.Footprint(z_min), c.Footprint(z_max));
      const NoiseModel noise = EstimateNoiseModel(grid);
      std::printf("  noise: %s\n", noise.Describe().c_str());
      std::printf("  noise at depth %.6g: %.4g; at %.6g: %.4g\n", z_min,
                  noise.DepthSigma(z_min), z_max, noise.DepthSigma(z_max));
    }
  });
}

}  // namespace rangebrep::cli
