// This build has no OpenCASCADE (found by CMake when it was configured):
// STEP is not available, and says so.
#include "rangebrep/errors.h"
#include "rangebrep/step.h"

namespace rangebrep {
namespace {

[[noreturn]] void Unavailable() {
  throw Failure(
      "STEP is not available: rangebrep was built without OpenCASCADE "
      "(install libocct-data-exchange-dev and build again)");
}

}  // namespace

bool StepAvailable() { return false; }

std::string FacesToStep(const std::vector<Eigen::Vector3d>&,
                        const std::vector<StepFace>&, const std::string&) {
  Unavailable();
}

StepContents ReadStepContents(const std::string&) { Unavailable(); }

}  // namespace rangebrep
