// rangebrep fuse POSES.json -o OUT.off|OUT.ply [--nef OUT.nef3] [--json
// OUT.json]: several posed views fused into one closed solid of the object,
// in the world frame (issue 5).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "rangebrep/errors.h"
#include "rangebrep/fuse.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"

namespace rangebrep::cli {
void RegisterFuse(CLI::App& app) {
  struct Args {
    std::string poses;
    std::string output;
    std::string nef;
    std::string json;
    FuseOptions options;
    ViewSolidFlags flags;
    bool no_merge = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "fuse",
      "Several posed views fused into one closed solid of the object (world "
      "frame): each view's occupied-or-hidden solid, intersected");
  sub->add_option("POSES", args->poses,
                  "POSES.json: views, each a depth file (its camera file "
                  "beside it) and its camera-to-world pose R, t")
      ->required();
  sub->add_option("-o,--output", args->output,
                  "the fused solid, .off, .ply or .step (world frame)");
  sub->add_option("--nef", args->nef,
                  "the exact solid as a CGAL Nef_polyhedron_3 file");
  sub->add_option("--json", args->json,
                  "the fused B-rep as JSON: vertices (exact too), faces with "
                  "the views that saw them, edges with their faces");
  sub->add_option("--jump-margin", args->options.solid.jump_margin_px,
                  "widen each view's faces by this many pixels beyond their "
                  "jump edges")
      ->capture_default_str();
  sub->add_flag("--no-support", args->flags.no_support,
                "no support plane (floor) closes the views' solids");
  sub->add_option("--disagreement", args->options.disagreement_sigmas,
                  "a view whose shared faces lie off the other views' planes "
                  "by more than this many times their noise disagrees: it is "
                  "reported and left out")
      ->capture_default_str();
  sub->add_flag("--keep-disagreeing", args->options.keep_disagreeing,
                "keep views that disagree in the solid (still reported)");
  sub->add_flag("--no-merge", args->no_merge,
                "leave the faces of one plane seen from several views as the "
                "intersection makes them (one facet per view's plane)");
  sub->add_option("--merge-angle", args->options.merge_max_angle_deg,
                  "facets sharing an edge whose normals are within this many "
                  "degrees of their group's are made one face")
      ->check(CLI::Range(0.0, 89.0))
      ->capture_default_str();
  sub->add_option("--unexplained-min-pixels",
                  args->flags.unexplained_min_pixels,
                  "sweep measured pixels no face explains, in groups of at "
                  "least this many (0: not at all)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->callback([args] {
    if (args->output.empty() && args->nef.empty() && args->json.empty()) {
      throw std::invalid_argument(
          "fuse: give -o OUT.off|.ply|.step, --nef or --json");
    }
    CheckStepAvailable(args->output);
    if (!args->output.empty() && !IsMeshPath(args->output)) {
      throw std::invalid_argument("fuse: -o must end in .off, .ply or .step");
    }
    args->flags.ApplyTo(&args->options.solid);
    args->options.merge_faces = !args->no_merge;
    args->options.solid.keep_nef = !args->nef.empty();
    args->options.Check();
    for (const std::string* path : {&args->output, &args->nef, &args->json}) {
      CheckOutputFolder(*path);
    }
    const std::vector<PosedView> views = ReadPosesJson(args->poses);
    const FusedSolid solid = Fuse(views, args->options);
    if (solid.faces.empty()) {
      throw Failure(args->poses + ": the views' solids have nothing in common");
    }
    std::vector<std::string> written;
    try {
      if (!args->output.empty()) {
        if (IsStepPath(args->output)) {
          WriteFileAtomic(args->output,
                          FusedSolidToStep(solid, StepName(args->output)));
        } else {
          WriteMeshFile(args->output, solid.Mesh());
        }
        written.push_back(args->output);
      }
      if (!args->nef.empty()) {
        WriteFileAtomic(args->nef, solid.nef);
        written.push_back(args->nef);
      }
      if (!args->json.empty()) {
        WriteFileAtomic(args->json, FusedSolidToJson(solid));
        written.push_back(args->json);
      }
    } catch (...) {
      RemoveWritten(written);
      throw;
    }
    double views_ms = 0.0;
    for (const FusedView& view : solid.views) views_ms += view.milliseconds;
    std::printf(
        "%s: %zu views fused: %zu faces, %zu edges, %zu vertices, volume "
        "%.6g; views %.0f ms, intersection %.0f ms\n",
        args->poses.c_str(), solid.views.size(), solid.faces.size(),
        solid.edges.size(), solid.vertices.size(), solid.volume, views_ms,
        solid.fuse_milliseconds);
    if (solid.unmerged_parts > 0) {
      std::fprintf(stderr,
                   "rangebrep: warning: %d part(s) of the solid left with "
                   "their faces unmerged: merging would change their volume "
                   "by more than 1%%\n",
                   solid.unmerged_parts);
    }
    for (const FusedView& view : solid.views) {
      if (!view.disagrees) continue;
      std::fprintf(
          stderr,
          "rangebrep: warning: %s disagrees with the other views: "
          "its %d shared faces lie %.1f times their noise off the "
          "others' planes (median); %s\n",
          view.depth_path.c_str(), view.shared_faces, view.offset_sigmas,
          view.used ? "kept (--keep-disagreeing)" : "left out of the solid");
    }
  });
}

}  // namespace rangebrep::cli
