// Batch runs (issue 7): the B-reps of a collection of range images, each
// reconstructed as `reconstruct` does, in parallel on one machine and in
// shards across machines, with one summary row per image.
#ifndef RANGEBREP_BATCH_H_
#define RANGEBREP_BATCH_H_

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "rangebrep/io.h"
#include "rangebrep/reconstruction.h"

namespace rangebrep {

struct BatchInput {
  std::string path;         // the depth image or .range file
  std::string output_stem;  // its outputs' path under the output folder,
                            // less the extension ("scans/a" for a.depth.png)
};

// Files and folders to inputs, sorted by output_stem (the same list on every
// machine, which --shard relies on). A file is taken as it is, named by its
// file name. A folder gives, at any depth, every depth image
// (NAME.depth.png, .pgm, .tif or .tiff) with NAME.camera.json beside it and
// every .range file, named by its path under the folder. Throws InputError
// for a path that does not exist or a folder with no input in it, and
// std::invalid_argument when two inputs would write the same outputs.
std::vector<BatchInput> ListBatchInputs(const std::vector<std::string>& paths);

// The shard's part of inputs: every count-th one, from the index-th
// (0 <= index < count).
std::vector<BatchInput> ShardOf(const std::vector<BatchInput>& inputs,
                                int index, int count);

struct BatchOptions {
  std::string output_folder;  // must exist when RunBatch starts
  // Any of "off", "ply", "json" and "step" (if StepAvailable()); written as
  // NAME.off, NAME.ply, NAME.json, NAME.step.
  std::vector<std::string> formats = {"off", "json"};
  int jobs = 1;  // images reconstructed at once
  int64_t max_pixels = kDefaultMaxPixels;
  ReconstructionOptions reconstruction;
  void Check() const;  // throws std::invalid_argument naming the field
};

struct BatchRow {
  std::string file;    // the input's path
  std::string status;  // "ok", "failed" (exit 1 class) or "bad input" (2)
  int faces = 0, edges = 0, vertices = 0;
  double milliseconds = 0;  // reading, reconstruction and writing
  std::string message;      // why it failed; warnings when ok
};

// Reconstructs every input and writes its formats under output_folder
// (subfolders made as needed, each file whole or not at all; InputError if
// the folder does not exist). An input that
// fails gets its row and no output, and the rest go on. progress(row, done)
// is called once per input as it finishes, from one thread at a time.
// Returns the rows in the inputs' order. Every output file is the same for
// any jobs (the rows' milliseconds are not).
std::vector<BatchRow> RunBatch(
    const std::vector<BatchInput>& inputs, const BatchOptions& options,
    const std::function<void(const BatchRow& row, size_t done)>& progress = {});

// The rows as CSV (RFC 4180): file, status, faces, edges, vertices,
// milliseconds, message.
std::string BatchSummaryCsv(const std::vector<BatchRow>& rows);

}  // namespace rangebrep

#endif  // RANGEBREP_BATCH_H_
