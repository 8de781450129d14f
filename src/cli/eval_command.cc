// rangebrep eval RESULT SCENE: score a mesh or label image against a scene's
// ground truth and print one JSON object (scenes/FORMAT.md, scoring).
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "rangebrep/errors.h"
#include "rangebrep/eval.h"
#include "rangebrep/mesh.h"
#include "rangebrep/solid.h"

namespace rangebrep::cli {

void RegisterEval(CLI::App& app) {
  struct Args {
    std::string result;
    std::string scene;
    EvalOptions options;
    bool solid = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Score a result against ground truth: Hoover et al. (1996) region "
      "metric, normal angles, coverage, depth and corner errors, mesh "
      "structure; prints one JSON object");
  cmd->add_option("RESULT", args->result,
                  "polygon mesh (OFF or PLY) or label image (16-bit PNG, "
                  "0 = unlabelled; or a SegComp Sun rasterfile)")
      ->required();
  cmd->add_option("SCENE_PREFIX", args->scene,
                  "synthetic scene prefix (PREFIX.labels.png, .gt.json, "
                  ".gt.off, .camera.json, .depth.png) or a SegComp "
                  "NAME.range with NAME.gt-seg beside it")
      ->required();
  cmd->add_option("--tolerance", args->options.hoover.tolerance,
                  "Hoover overlap tolerance T, 0.5 < T <= 1")
      ->capture_default_str();
  cmd->add_option("--corner-radius", args->options.corner_radius_px,
                  "a visible corner is found within this many pixel "
                  "footprints of a result vertex")
      ->capture_default_str();
  cmd->add_flag("--solid", args->solid,
                "RESULT is a closed solid: score it against the true objects "
                "(SCENE_PREFIX's gt.json objects but the floor, camera "
                "frame; or a closed mesh file, .off or .ply, in RESULT's "
                "frame) by exact volumes: closed, volume, IoU, share of the "
                "truth inside");
  cmd->callback([args] {
    if (args->solid) {
      const std::string& t = args->scene;
      const bool mesh_file =
          t.size() > 4 && (t.compare(t.size() - 4, 4, ".off") == 0 ||
                           t.compare(t.size() - 4, 4, ".ply") == 0);
      const PolygonMesh truth =
          mesh_file ? ReadMesh(t)
                    : LoadTrueObjects(t.size() > 8 && t.compare(t.size() - 8, 8,
                                                                ".gt.json") == 0
                                          ? t
                                          : t + ".gt.json");
      const PolygonMesh solid = ReadMesh(args->result);
      SolidScore score;
      try {
        score = ScoreSolid(solid, truth);
      } catch (const std::invalid_argument& e) {
        // Which of the two bounds no solid is not told apart here.
        throw InputError(args->result + " or " + t,
                         std::string("cannot be scored: ") + e.what());
      }
      std::printf(
          "{\"closed\": %s, \"volume\": %.17g, \"true_volume\": %.17g, "
          "\"common_volume\": %.17g, \"iou\": %.6f, \"contained\": "
          "%.6f}\n",
          score.closed ? "true" : "false", score.volume, score.true_volume,
          score.common_volume, score.iou, score.contained);
      return;
    }
    const EvalReport report =
        Evaluate(args->result, args->scene, args->options);
    std::cout << EvalReportToJson(report) << "\n";
  });
}

}  // namespace rangebrep::cli
