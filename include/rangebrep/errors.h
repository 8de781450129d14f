// Error types shared by every stage. The CLI maps InputError to exit status 2
// and Failure to exit status 1 (DESIGN.md, "Command line").
#ifndef RANGEBREP_ERRORS_H_
#define RANGEBREP_ERRORS_H_

#include <stdexcept>
#include <string>

namespace rangebrep {

// Bad input: a file that is missing, unreadable, of the wrong format,
// truncated, absurd, or inconsistent with another. what() names the file and
// the problem, "FILE: PROBLEM".
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& problem)
      : std::runtime_error(file.empty() ? problem : file + ": " + problem),
        file_(file),
        problem_(problem) {}
  const std::string& file() const { return file_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string problem_;
};

// The input was fine but the job could not be done (e.g. no plane found).
class Failure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rangebrep

#endif  // RANGEBREP_ERRORS_H_
