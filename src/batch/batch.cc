#include "rangebrep/batch.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <new>
#include <stdexcept>
#include <system_error>

#include "rangebrep/brep.h"
#include "rangebrep/errors.h"
#include "rangebrep/step.h"

namespace rangebrep {
namespace {

namespace fs = std::filesystem;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A file a folder contributes: a .range file, or a depth image with its
// camera beside it (ReadDepthInput's convention).
bool IsFolderInput(const fs::path& file) {
  const std::string name = file.filename().string();
  if (EndsWith(name, ".range")) return true;
  for (const char* suffix :
       {".depth.png", ".depth.pgm", ".depth.tif", ".depth.tiff"}) {
    if (EndsWith(name, suffix)) {
      return fs::is_regular_file(ScenePrefix(file.string()) + ".camera.json");
    }
  }
  return false;
}

std::vector<BatchInput> FolderInputs(const std::string& folder) {
  std::vector<BatchInput> inputs;
  std::error_code error;
  fs::recursive_directory_iterator it(folder, error), end;
  for (; !error && it != end; it.increment(error)) {
    if (!it->is_regular_file(error) || !IsFolderInput(it->path())) continue;
    const fs::path relative =
        fs::path(ScenePrefix(it->path().string())).lexically_relative(folder);
    inputs.push_back({it->path().string(), relative.generic_string()});
  }
  if (error) throw InputError(folder, "cannot list it: " + error.message());
  if (inputs.empty()) {
    throw InputError(folder,
                     "no input in this folder (NAME.depth.png, .pgm, .tif or "
                     ".tiff with NAME.camera.json beside it, or NAME.range)");
  }
  return inputs;
}

// The outputs' bytes for one reconstruction, by file extension.
std::vector<std::pair<std::string, std::string>> OutputFiles(
    const CheckedReconstruction& file, const std::vector<std::string>& formats,
    const std::string& name) {
  std::vector<std::pair<std::string, std::string>> files;
  const BRep& brep = file.result.exact.brep;
  for (const std::string& format : formats) {
    if (format == "off") {
      files.emplace_back(format, MeshToOffText(file.mesh));
    } else if (format == "ply") {
      files.emplace_back(format,
                         BRepToPly(brep, file.mesh, file.face_of_polygon));
    } else if (format == "json") {
      files.emplace_back(format, BRepToJson(brep));
    } else if (format == "step") {
      files.emplace_back(format, BRepToStep(brep, name));
    }
  }
  return files;
}

// One input, start to end; every error becomes the row's status.
BatchRow RunOne(const BatchInput& input, const BatchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BatchRow row;
  row.file = input.path;
  std::vector<std::string> written;
  try {
    DepthInputOptions read;
    read.max_pixels = options.max_pixels;
    const CheckedReconstruction file =
        ReconstructFile(input.path, read, options.reconstruction);
    const BRep& brep = file.result.exact.brep;
    const fs::path stem = fs::path(options.output_folder) / input.output_stem;
    std::error_code error;
    fs::create_directories(stem.parent_path(), error);
    if (error) {
      throw InputError(stem.parent_path().string(),
                       "cannot make the folder: " + error.message());
    }
    // All of an input's files or none of them.
    for (const auto& [extension, bytes] :
         OutputFiles(file, options.formats, stem.filename().string())) {
      const std::string path = stem.string() + "." + extension;
      WriteFileAtomic(path, bytes);
      written.push_back(path);
    }
    row.status = "ok";
    row.faces = static_cast<int>(brep.faces.size());
    row.edges = static_cast<int>(brep.edges.size());
    row.vertices = static_cast<int>(brep.vertices.size());
    for (const std::string& warning : file.warnings) {
      row.message += (row.message.empty() ? "" : "; ") + warning;
    }
  } catch (const InputError& e) {
    row.status = "bad input";
    row.message = e.what();
  } catch (const std::invalid_argument& e) {
    row.status = "bad input";
    row.message = input.path + ": " + e.what();
  } catch (const Failure& e) {
    row.status = "failed";
    row.message = e.what();
  } catch (const std::bad_alloc&) {
    row.status = "failed";
    row.message = input.path + ": out of memory";
  } catch (const std::exception& e) {
    row.status = "failed";
    row.message = input.path + ": internal error: " + e.what();
  }
  if (row.status != "ok") {
    for (const std::string& path : written) {
      std::error_code ignored;
      fs::remove(path, ignored);
    }
  }
  row.milliseconds = std::chrono::duration<double, std::milli>(
                         std::chrono::steady_clock::now() - start)
                         .count();
  return row;
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

std::vector<BatchInput> ListBatchInputs(const std::vector<std::string>& paths) {
  std::vector<BatchInput> inputs;
  for (const std::string& path : paths) {
    std::error_code error;
    const fs::file_status status = fs::status(path, error);
    if (fs::is_directory(status)) {
      for (BatchInput& input : FolderInputs(path)) {
        inputs.push_back(std::move(input));
      }
    } else if (fs::is_regular_file(status)) {
      inputs.push_back({path, ScenePrefix(fs::path(path).filename().string())});
    } else if (fs::exists(status)) {
      throw InputError(path, "neither a file nor a folder");
    } else {
      throw InputError(path, "not found");
    }
  }
  std::sort(inputs.begin(), inputs.end(),
            [](const BatchInput& a, const BatchInput& b) {
              return a.output_stem != b.output_stem
                         ? a.output_stem < b.output_stem
                         : a.path < b.path;
            });
  for (size_t k = 1; k < inputs.size(); ++k) {
    if (inputs[k].output_stem == inputs[k - 1].output_stem) {
      throw std::invalid_argument(
          "batch: " + inputs[k - 1].path + " and " + inputs[k].path +
          " would both write the outputs " + inputs[k].output_stem + ".*");
    }
  }
  return inputs;
}

std::vector<BatchInput> ShardOf(const std::vector<BatchInput>& inputs,
                                int index, int count) {
  if (count < 1 || index < 0 || index >= count) {
    throw std::invalid_argument("batch: shard " + std::to_string(index) + "/" +
                                std::to_string(count) +
                                " is not one of 0/N to N-1/N");
  }
  std::vector<BatchInput> part;
  for (size_t k = index; k < inputs.size(); k += count) {
    part.push_back(inputs[k]);
  }
  return part;
}

void BatchOptions::Check() const {
  if (jobs < 1) throw std::invalid_argument("BatchOptions: jobs must be >= 1");
  if (max_pixels <= 0) {
    throw std::invalid_argument("BatchOptions: max_pixels must be positive");
  }
  if (formats.empty()) {
    throw std::invalid_argument("BatchOptions: no output format");
  }
  for (const std::string& format : formats) {
    if (format != "off" && format != "ply" && format != "json" &&
        format != "step") {
      throw std::invalid_argument("BatchOptions: unknown format '" + format +
                                  "' (off, ply, json, step)");
    }
    if (format == "step" && !StepAvailable()) {
      throw std::invalid_argument(
          "BatchOptions: STEP is not available: rangebrep was built without "
          "OpenCASCADE");
    }
    if (std::count(formats.begin(), formats.end(), format) > 1) {
      throw std::invalid_argument("BatchOptions: format '" + format +
                                  "' given twice");
    }
  }
  if (output_folder.empty()) {
    throw std::invalid_argument("BatchOptions: no output folder");
  }
  reconstruction.Check();
}

std::vector<BatchRow> RunBatch(
    const std::vector<BatchInput>& inputs, const BatchOptions& options,
    const std::function<void(const BatchRow& row, size_t done)>& progress) {
  options.Check();
  if (!fs::is_directory(options.output_folder)) {
    throw InputError(options.output_folder, "output folder does not exist");
  }
  std::vector<BatchRow> rows(inputs.size());
  std::mutex progress_mutex;
  size_t done = 0;
  auto run = [&](size_t k) {
    rows[k] = RunOne(inputs[k], options);
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    if (progress) progress(rows[k], done);
  };
  if (options.jobs == 1) {
    for (size_t k = 0; k < inputs.size(); ++k) run(k);
  } else {
    // One image a task: images differ in cost by orders of magnitude.
    tbb::task_arena arena(options.jobs);
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<size_t>(0, inputs.size(), 1),
          [&](const tbb::blocked_range<size_t>& range) {
            for (size_t k = range.begin(); k != range.end(); ++k) run(k);
          },
          tbb::simple_partitioner());
    });
  }
  return rows;
}

std::string BatchSummaryCsv(const std::vector<BatchRow>& rows) {
  std::string csv = "file,status,faces,edges,vertices,milliseconds,message\n";
  char number[32];
  for (const BatchRow& row : rows) {
    std::snprintf(number, sizeof(number), "%.1f", row.milliseconds);
    csv += CsvField(row.file) + "," + row.status + "," +
           std::to_string(row.faces) + "," + std::to_string(row.edges) + "," +
           std::to_string(row.vertices) + "," + number + "," +
           CsvField(row.message) + "\n";
  }
  return csv;
}

}  // namespace rangebrep
