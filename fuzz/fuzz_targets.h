// The fuzz targets (issue 6): one entry point per reader, and one that runs
// the whole reconstruction on a small depth image. Each takes any bytes and
// returns 0; what a reader is expected to do with bad bytes (InputError,
// rangebrep::Failure, std::invalid_argument) is caught, anything else is a
// finding and aborts. The same functions run under libFuzzer (fuzz_main.cc,
// `make fuzz`) and over the saved inputs in the test suite
// (tests/fuzz_regression_test.cc).
#ifndef RANGEBREP_FUZZ_FUZZ_TARGETS_H_
#define RANGEBREP_FUZZ_FUZZ_TARGETS_H_

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rangebrep::fuzz {

// First byte: 0 PNG, 1 PGM, 2 TIFF (mod 3); the rest, the file.
int DepthImage(const uint8_t* data, size_t size);
int AbwRange(const uint8_t* data, size_t size);    // SegComp .range
int CameraJson(const uint8_t* data, size_t size);  // NAME.camera.json
int SceneJson(const uint8_t* data, size_t size);   // synth's scene file
int PosesJson(const uint8_t* data, size_t size);   // fuse's POSES.json
int Mesh(const uint8_t* data, size_t size);        // first byte: OFF or PLY
// 24 x 18 depths, two bytes each (little-endian raw values, 0 = none), as
// a fixed orthographic camera saw them: reconstructed, and the B-rep's mesh
// checked.
int Reconstruction(const uint8_t* data, size_t size);

struct Target {
  const char* name;  // as the folder of its corpus: tests/fuzz/corpus/NAME
  int (*run)(const uint8_t* data, size_t size);
};
const std::vector<Target>& Targets();

}  // namespace rangebrep::fuzz

#endif  // RANGEBREP_FUZZ_FUZZ_TARGETS_H_
