// libFuzzer's entry point for one target (RANGEBREP_FUZZ_TARGET, a function
// of fuzz_targets.h), built per target by fuzz/CMakeLists.txt.
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return rangebrep::fuzz::RANGEBREP_FUZZ_TARGET(data, size);
}
