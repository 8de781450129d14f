// The subcommands of the rangebrep CLI. Each Register* adds one subcommand
// to app; its callback parses nothing itself beyond CLI11's options, calls
// the library, and throws InputError (exit 2) or Failure (exit 1).
#ifndef RANGEBREP_CLI_COMMANDS_H_
#define RANGEBREP_CLI_COMMANDS_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "rangebrep/io.h"
#include "rangebrep/mesh.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/segment.h"
#include "rangebrep/solid.h"

namespace rangebrep::cli {

void RegisterInfo(CLI::App& app);         // info_command.cc
void RegisterSynth(CLI::App& app);        // synth_command.cc
void RegisterEval(CLI::App& app);         // eval_command.cc
void RegisterSegment(CLI::App& app);      // segment_command.cc
void RegisterSegcomp(CLI::App& app);      // segcomp_command.cc
void RegisterReconstruct(CLI::App& app);  // reconstruct_command.cc
void RegisterFuse(CLI::App& app);         // fuse_command.cc
void RegisterBatch(CLI::App& app);        // batch_command.cc

// Shared by the commands that read one range image (common.cc): INPUT,
// --camera and --mask.
void AddDepthInputOptions(CLI::App* sub, std::string* input,
                          DepthInputOptions* read);
// The region labels as a 16-bit PNG (Failure if there are too many).
void WriteLabelPng(const std::string& path, const Segmentation& segmentation);
// Throws InputError naming path when its folder does not exist ("" passes):
// refuse unwritable outputs before the work, not after half of it.
void CheckOutputFolder(const std::string& path);
// Removes the files already written when a later output fails, so the
// outputs of one run are all or nothing.
void RemoveWritten(const std::vector<std::string>& written);
// A polygon mesh to path: STEP if it ends in .step or .stp, PLY if in .ply,
// else OFF (whole or not at all); and whether path ends in one of those.
void WriteMeshFile(const std::string& path, const PolygonMesh& mesh);
bool IsMeshPath(const std::string& path);
// Whether path ends in .step or .stp, and the name a STEP file's product
// gets (its file name less the extension).
bool IsStepPath(const std::string& path);
// Throws std::invalid_argument (exit 2, before any work) when path asks for
// STEP and this build has no OpenCASCADE.
void CheckStepAvailable(const std::string& path);
std::string StepName(const std::string& path);
bool EndsWith(const std::string& s, const std::string& suffix);

// The view-solid flags reconstruct --solid and fuse share.
struct ViewSolidFlags {
  bool no_support = false;
  int unexplained_min_pixels = ViewSolidOptions().unexplained_min_pixels;
  // Into options: --no-support, and 0 unexplained pixels for none swept.
  void ApplyTo(ViewSolidOptions* options) const;
};

}  // namespace rangebrep::cli

#endif  // RANGEBREP_CLI_COMMANDS_H_
