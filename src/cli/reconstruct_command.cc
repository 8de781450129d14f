// rangebrep reconstruct INPUT -o OUT.off|OUT.ply [--json OUT.json]
// [--thesis-table OUT.txt] [--labels OUT.png] [--debug DIR] [--solid
// OUT.off|OUT.ply [--nef OUT.nef3] [--far Z] [--no-support]]: the B-rep of
// the visible faces of a range image (the main job, thesis chapter 3), and
// the closed solid of what is an object or hidden behind one (issue 5).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "rangebrep/brep.h"
#include "rangebrep/debug_images.h"
#include "rangebrep/errors.h"
#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/reconstruction.h"
#include "rangebrep/solid.h"
#include "rangebrep/step.h"

namespace rangebrep::cli {
void RegisterReconstruct(CLI::App& app) {
  struct Args {
    std::string input;
    DepthInputOptions read;
    std::string output;
    std::string json;
    std::string thesis_table;
    std::string labels;
    std::string debug;
    bool triangulate = false;
    std::string solid;
    std::string nef;
    ViewSolidOptions solid_options;
    ViewSolidFlags flags;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "reconstruct", "The exact B-rep of the visible faces of a range image");
  AddDepthInputOptions(sub, &args->input, &args->read);
  sub->add_option(
      "-o,--output", args->output,
      "the B-rep as a polygon mesh, .off or .ply, or as STEP, .step "
      "(camera frame)");
  sub->add_option("--json", args->json,
                  "the B-rep as JSON: vertices (exact too), faces, edges");
  sub->add_flag("--triangulate", args->triangulate,
                "write every face as triangles (exact constrained "
                "triangulation), for readers that take only triangles");
  sub->add_option("--thesis-table", args->thesis_table,
                  "the B-rep as the text of the thesis's Table 1.1");
  sub->add_option("--labels", args->labels,
                  "the B-rep's faces rendered back: 16-bit PNG, face index + "
                  "1 (0 = none)");
  sub->add_option("--debug", args->debug,
                  "write a PNG of every intermediate map into this folder");
  sub->add_option(
      "--solid", args->solid,
      "the closed solid of what is an object or hidden behind one from this "
      "view (faces swept along the rays to the far bound, closed by the "
      "support plane), .off, .ply or .step (camera frame)");
  sub->add_option("--nef", args->nef,
                  "with --solid: the exact solid as a CGAL Nef_polyhedron_3 "
                  "file");
  sub->add_option("--far", args->solid_options.far_z,
                  "with --solid: the far bound's depth (default: past the "
                  "deepest measured point by the objects' extent)");
  sub->add_option("--jump-margin", args->solid_options.jump_margin_px,
                  "with --solid: widen faces by this many pixels beyond their "
                  "jump edges (where the true outline may lie)")
      ->capture_default_str();
  sub->add_flag("--no-support", args->flags.no_support,
                "with --solid: sweep every face; no support plane (floor, "
                "table) closes the objects");
  sub->add_option("--unexplained-min-pixels",
                  args->flags.unexplained_min_pixels,
                  "with --solid: sweep measured pixels no face explains, in "
                  "groups of at least this many (0: not at all)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->callback([args, sub] {
    args->read.Check();
    if (args->output.empty() && args->json.empty() &&
        args->thesis_table.empty() && args->solid.empty()) {
      throw std::invalid_argument(
          "reconstruct: give -o OUT.off|.ply, --json, --thesis-table or "
          "--solid");
    }
    for (const std::string* path : {&args->output, &args->solid}) {
      CheckStepAvailable(*path);
      if (!path->empty() && !IsMeshPath(*path)) {
        throw std::invalid_argument(
            "reconstruct: -o and --solid must end in .off, .ply or .step");
      }
    }
    if (args->solid.empty() &&
        (!args->nef.empty() || args->solid_options.far_z != 0.0 ||
         args->flags.no_support || sub->count("--jump-margin") > 0 ||
         sub->count("--unexplained-min-pixels") > 0)) {
      throw std::invalid_argument(
          "reconstruct: --nef, --far, --jump-margin, --no-support and "
          "--unexplained-min-pixels need --solid");
    }
    args->flags.ApplyTo(&args->solid_options);
    args->solid_options.keep_nef = !args->nef.empty();
    args->solid_options.Check();
    if (!(args->solid_options.far_z >= 0.0)) {
      throw std::invalid_argument("reconstruct: --far must be positive");
    }
    for (const std::string* path :
         {&args->output, &args->json, &args->thesis_table, &args->labels,
          &args->solid, &args->nef}) {
      CheckOutputFolder(*path);
    }
    const CheckedReconstruction file =
        ReconstructFile(args->input, args->read, {}, args->triangulate);
    const std::string& depth_path = file.source;
    const PointGrid& grid = file.grid;
    const ReconstructionResult& result = file.result;
    const BRep& brep = result.exact.brep;
    const PolygonMesh& mesh = file.mesh;
    const std::vector<int>& face_of_polygon = file.face_of_polygon;
    for (const std::string& warning : file.warnings) {
      std::fprintf(stderr, "%s\n", warning.c_str());
    }
    if (!args->labels.empty() && brep.faces.size() > 65535) {
      throw Failure(depth_path + ": too many faces for a 16-bit label image");
    }
    ViewSolid solid;
    if (!args->solid.empty()) {
      try {
        solid = BuildViewSolid(brep, grid, args->solid_options);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(depth_path + ": " + e.what());
      }
      if (solid.mesh.faces.empty()) {
        throw Failure(depth_path +
                      ": no object to make a solid of (only a support plane)");
      }
    }
    // Each file is written whole (temporary file, rename); if a later one
    // fails, the earlier ones are removed again.
    std::vector<std::string> written;
    try {
      if (!args->output.empty()) {
        WriteFileAtomic(args->output,
                        IsStepPath(args->output)
                            ? BRepToStep(brep, StepName(args->output))
                        : EndsWith(args->output, ".ply")
                            ? BRepToPly(brep, mesh, face_of_polygon)
                            : MeshToOffText(mesh));
        written.push_back(args->output);
      }
      if (!args->json.empty()) {
        WriteFileAtomic(args->json, BRepToJson(brep));
        written.push_back(args->json);
      }
      if (!args->thesis_table.empty()) {
        WriteFileAtomic(args->thesis_table, BRepToThesisTable(brep));
        written.push_back(args->thesis_table);
      }
      if (!args->labels.empty()) {
        const std::vector<int> faces = RenderBRepLabels(brep, grid.camera);
        WritePng16(args->labels, grid.width, grid.height,
                   std::vector<uint16_t>(faces.begin(), faces.end()));
        written.push_back(args->labels);
      }
      if (!args->solid.empty()) {
        WriteMeshFile(args->solid, solid.mesh);
        written.push_back(args->solid);
      }
      if (!args->nef.empty()) {
        WriteFileAtomic(args->nef, solid.nef);
        written.push_back(args->nef);
      }
      if (!args->debug.empty()) {
        WriteReconstructionDebug(args->debug, grid, result);
      }
    } catch (...) {
      RemoveWritten(written);
      throw;
    }
    std::printf(
        "%s: %zu faces, %zu edges, %zu vertices; segmentation %.1f ms, exact "
        "stage %.1f ms\n",
        depth_path.c_str(), brep.faces.size(), brep.edges.size(),
        brep.vertices.size(), result.segmentation.timings.TotalMs(),
        result.exact.milliseconds);
    if (!args->solid.empty()) {
      std::printf(
          "%s: solid of %d object(s), %d faces and %d patches of %d "
          "unexplained pixels swept to z = %.6g%s; volume %.6g\n",
          depth_path.c_str(), solid.objects.objects, solid.swept_faces,
          solid.unexplained_patches, solid.unexplained_pixels, solid.far_z,
          solid.objects.support_face >= 0 ? ", closed by the support plane"
                                          : "",
          solid.volume);
    }
  });
}

}  // namespace rangebrep::cli
