// rangebrep batch INPUT... -o OUTDIR [-j N] [--shard K/N] [--formats
// off,ply,json,step] [--summary OUT.csv]: the B-reps of many range images
// (issue 7), their outputs under OUTDIR with the inputs' names, and a
// summary row per image. Exit status 1 if any image failed.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "rangebrep/batch.h"
#include "rangebrep/errors.h"
#include "rangebrep/io.h"

namespace rangebrep::cli {
namespace {

// "K/N" to (K, N); std::invalid_argument unless 0 <= K < N.
void ParseShard(const std::string& text, int* index, int* count) {
  const size_t slash = text.find('/');
  size_t used_index = 0, used_count = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument(text);
    *index = std::stoi(text.substr(0, slash), &used_index);
    *count = std::stoi(text.substr(slash + 1), &used_count);
  } catch (const std::exception&) {
    used_index = 0;
  }
  if (used_index != slash || used_count != text.size() - slash - 1 ||
      *count < 1 || *index < 0 || *index >= *count) {
    throw std::invalid_argument("batch: --shard " + text +
                                ": give K/N with 0 <= K < N, e.g. 0/4");
  }
}

std::string Clock(double seconds) {
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof(text), "%ld:%02ld:%02ld", s / 3600, s / 60 % 60,
                  s % 60);
  } else {
    std::snprintf(text, sizeof(text), "%ld:%02ld", s / 60, s % 60);
  }
  return text;
}

// Progress on stderr: a bar redrawn in place on a terminal, with failures
// printed above it; one line per image otherwise (logs, pipes).
class Progress {
 public:
  explicit Progress(size_t total)
      : total_(total),
        terminal_(isatty(fileno(stderr)) == 1),
        start_(std::chrono::steady_clock::now()) {}

  void Update(const BatchRow& row, size_t done) {
    failed_ += row.status != "ok";
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
            .count();
    const double left = elapsed / done * (total_ - done);
    if (!terminal_) {
      if (row.status == "ok") {
        std::fprintf(stderr, "[%zu/%zu] %s: ok, %d faces (%.0f ms)\n", done,
                     total_, row.file.c_str(), row.faces, row.milliseconds);
      } else {
        // The message names the file.
        std::fprintf(stderr, "[%zu/%zu] %s: %s\n", done, total_,
                     row.status.c_str(), row.message.c_str());
      }
      return;
    }
    if (row.status != "ok") {
      std::fprintf(stderr, "\r\033[K%s: %s\n", row.status.c_str(),
                   row.message.c_str());
    }
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / total_);
    std::fprintf(stderr, "\r\033[K[%s%s] %zu/%zu images, %d failed, %s left",
                 std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, ' ').c_str(), done, total_,
                 failed_, Clock(left).c_str());
    if (done == total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  size_t total_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
  int failed_ = 0;
};

}  // namespace

void RegisterBatch(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string output;
    std::string shard = "0/1";
    std::vector<std::string> formats = {"off", "json"};
    std::string summary;
    BatchOptions options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "batch",
      "The B-reps of many range images: files, or folders of NAME.depth.png "
      "(.pgm, .tif) with NAME.camera.json beside it and NAME.range files");
  sub->add_option("INPUT", args->inputs,
                  "depth files and folders (searched at any depth)")
      ->required();
  sub->add_option("-o,--output", args->output,
                  "output folder (made if missing); each input's outputs "
                  "under it with the input's name and path under its folder")
      ->required();
  sub->add_option("-j,--jobs", args->options.jobs,
                  "images reconstructed at once (the outputs do not depend "
                  "on it)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  sub->add_option("--shard", args->shard,
                  "K/N: only every N-th input from the K-th (0 <= K < N), "
                  "of the sorted inputs: run N of these, anywhere, for all")
      ->capture_default_str();
  sub->add_option("--formats", args->formats,
                  "the outputs of each image: off, ply, json, step")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--summary", args->summary,
                  "the summary CSV (file, status, faces, edges, vertices, "
                  "milliseconds, message); default OUTDIR/summary.csv, or "
                  "OUTDIR/summary.K-of-N.csv for a shard");
  sub->add_option("--max-pixels", args->options.max_pixels,
                  "refuse an image of more pixels than this")
      ->check(CLI::Range(int64_t{1}, int64_t{1} << 40))
      ->capture_default_str();
  sub->callback([args] {
    int index = 0, count = 1;
    ParseShard(args->shard, &index, &count);
    args->options.formats = args->formats;
    args->options.output_folder = args->output;
    std::string summary = args->summary;
    if (summary.empty()) {
      summary = (std::filesystem::path(args->output) /
                 (count == 1 ? std::string("summary.csv")
                             : "summary." + std::to_string(index) + "-of-" +
                                   std::to_string(count) + ".csv"))
                    .string();
    }
    args->options.Check();
    const std::vector<BatchInput> inputs =
        ShardOf(ListBatchInputs(args->inputs), index, count);
    // Nothing is made before the arguments and inputs are known good.
    std::error_code error;
    std::filesystem::create_directories(args->output, error);
    if (error) {
      throw InputError(args->output,
                       "cannot make the output folder: " + error.message());
    }
    CheckOutputFolder(summary);
    Progress progress(inputs.size());
    const std::vector<BatchRow> rows = RunBatch(
        inputs, args->options,
        [&](const BatchRow& row, size_t done) { progress.Update(row, done); });
    WriteFileAtomic(summary, BatchSummaryCsv(rows));
    size_t failed = 0;
    for (const BatchRow& row : rows) failed += row.status != "ok";
    std::printf("batch: %zu images, %zu ok, %zu failed; summary %s\n",
                rows.size(), rows.size() - failed, failed, summary.c_str());
    if (failed > 0) {
      throw Failure("batch: " + std::to_string(failed) + " of " +
                    std::to_string(rows.size()) + " images failed (" + summary +
                    ")");
    }
  });
}

}  // namespace rangebrep::cli
