// rangebrep synth SCENE.json -o PREFIX: renders a scene description into
// the file set of scenes/FORMAT.md (depth, camera, labels, ground truth).
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "rangebrep/synth.h"

namespace rangebrep::cli {

void RegisterSynth(CLI::App& app) {
  struct Args {
    std::string scene;
    std::string prefix;
    SynthOptions options;
    bool clean = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "synth", "Render a scene file into a range image with ground truth");
  sub->add_option("SCENE", args->scene, "scene description (.scene.json)")
      ->required();
  sub->add_option("-o,--output", args->prefix,
                  "output prefix: writes PREFIX.depth.png, .camera.json, "
                  ".labels.png, .gt.json, .gt.off (and .mask.png)")
      ->required();
  sub->add_option("--seed", args->options.seed,
                  "random seed, replacing the scene's (>= 0)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--clean", args->clean,
                "no noise: only quantisation by the camera's depth_scale");
  sub->callback([args] {
    args->options.add_noise = !args->clean;
    const Scene scene = ReadSceneJson(args->scene);
    const SynthResult result = RenderScene(scene, args->options);
    WriteSynthResult(args->prefix, result);
    std::printf(
        "%s: %zu objects, %d faces, %zu seen, %zu visible corners -> "
        "%s.*\n",
        args->scene.c_str(), result.objects.size(), result.face_count,
        result.face_labels.size(), result.visible_corners.size(),
        args->prefix.c_str());
  });
}

}  // namespace rangebrep::cli
