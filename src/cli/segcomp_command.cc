// rangebrep segcomp DIR [--report OUT.md]: Hoover et al.'s table for every
// SegComp ABW image, or labelled range image (the NYU frames), in a folder.
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "rangebrep/io.h"
#include "rangebrep/segcomp.h"

namespace rangebrep::cli {

void RegisterSegcomp(CLI::App& app) {
  struct Args {
    std::string dir;
    std::string report;
    double tolerance = 0.8;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "segcomp",
      "Segment every abw.test.*.range of a folder (or NAME.depth.png with "
      "NAME.labels.png) and score it against its truth (Hoover et al. "
      "1996)");
  sub->add_option("DIR", args->dir,
                  "folder of SegComp ABW images or of labelled range images")
      ->required();
  sub->add_option("--report", args->report,
                  "also write the table here (Markdown)");
  sub->add_option("--tolerance", args->tolerance, "overlap tolerance")
      ->capture_default_str();
  sub->callback([args] {
    EvalOptions eval;
    eval.hoover.tolerance = args->tolerance;
    eval.Check();
    const SegcompSummary summary = RunSegcomp(args->dir, {}, eval);
    const std::string table = SegcompTable(summary);
    std::fputs(table.c_str(), stdout);
    if (!args->report.empty()) WriteFileAtomic(args->report, table);
  });
}

}  // namespace rangebrep::cli
