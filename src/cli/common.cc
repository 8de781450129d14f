// Helpers shared by the subcommands (commands.h).
#include <filesystem>

#include "cli/commands.h"
#include "rangebrep/errors.h"

namespace rangebrep::cli {

void AddDepthInputOptions(CLI::App* sub, std::string* input,
                          DepthInputOptions* read) {
  sub->add_option("INPUT", *input,
                  "NAME.depth.png|.pgm|.tif (camera beside it) or ABW .range")
      ->required();
  sub->add_option("--camera", read->camera_path, "camera JSON");
  sub->add_option("--mask", read->mask_path, "region-of-interest mask");
}

void CheckOutputFolder(const std::string& path) {
  if (path.empty()) return;
  const std::filesystem::path folder =
      std::filesystem::absolute(path).parent_path();
  if (!std::filesystem::is_directory(folder)) {
    throw InputError(path, "its folder does not exist");
  }
}

void RemoveWritten(const std::vector<std::string>& written) {
  for (const std::string& path : written) {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
}

}  // namespace rangebrep::cli
