// Helpers shared by the tests: temporary folders, the shared data folder,
// running the CLI.
#ifndef RANGEBREP_TESTS_TEST_UTIL_H_
#define RANGEBREP_TESTS_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "rangebrep/errors.h"

namespace rangebrep::testing {

// A fresh folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir() {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / "rangebrep-test-XXXXXX")
            .string();
    char* made = mkdtemp(tmpl.data());
    if (made == nullptr) std::abort();
    path_ = made;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const {
    return (path_ / name).string();
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// ../shared beside the checkout, or "" when it is absent.
inline std::string SharedDir() {
  std::filesystem::path dir = RANGEBREP_SHARED_DIR;
  return std::filesystem::is_directory(dir) ? dir.string() : std::string();
}

// The data/ folder of the checkout.
inline std::string DataDir() {
  return (std::filesystem::path(RANGEBREP_SOURCE_DIR) / "data").string();
}

// Use as: RANGEBREP_REQUIRE_SHARED(dir, "abw"); skips the test, saying so,
// when ../shared/<sub> is missing.
#define RANGEBREP_REQUIRE_SHARED(var, sub)                             \
  std::string var = ::rangebrep::testing::SharedDir();                 \
  if (var.empty() || !std::filesystem::exists(var + "/" + sub)) {      \
    GTEST_SKIP() << "../shared/" << sub                                \
                 << " is absent: this test needs the shared data set"; \
  }                                                                    \
  var += "/";                                                          \
  var += sub

// The message of the InputError that f() throws, or "" if it throws none.
template <typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const ::rangebrep::InputError& e) {
    return e.what();
  }
  return "";
}

// Passes when text contains part, and shows both when it does not.
inline ::testing::AssertionResult Has(const std::string& text,
                                      const std::string& part) {
  if (text.find(part) != std::string::npos) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "\"" << text << "\" lacks \"" << part << "\"";
}

struct CommandResult {
  int status = -1;     // exit status, or -1 if it did not exit normally
  std::string output;  // stdout and stderr together
};

// s in single quotes, for a shell command line (test paths have no quote).
inline std::string Quote(const std::string& s) { return "'" + s + "'"; }

// Runs a shell command line, stderr with stdout.
inline CommandResult RunShell(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) {
    result.output.append(buffer, n);
  }
  int status = pclose(pipe);
  if (WIFEXITED(status)) result.status = WEXITSTATUS(status);
  return result;
}

// Runs the rangebrep CLI with the given arguments (already shell-quoted).
inline CommandResult RunCli(const std::string& args) {
  return RunShell(std::string(RANGEBREP_CLI) + " " + args);
}

}  // namespace rangebrep::testing

#endif  // RANGEBREP_TESTS_TEST_UTIL_H_
