// The image decoders behind ReadGreyImage, each working on a whole file in
// memory; path only names the file in messages.
#ifndef RANGEBREP_IO_DECODERS_H_
#define RANGEBREP_IO_DECODERS_H_

#include <cstdint>
#include <string>

#include "rangebrep/io.h"

namespace rangebrep::io_internal {

bool HasPngMagic(const std::string& bytes);
bool HasPgmMagic(const std::string& bytes);
bool HasTiffMagic(const std::string& bytes);
bool HasSunRasterMagic(const std::string& bytes);

GreyImage DecodePng(const std::string& bytes, const std::string& path,
                    int64_t max_pixels);
GreyImage DecodePgm(const std::string& bytes, const std::string& path,
                    int64_t max_pixels);
GreyImage DecodeTiff(const std::string& bytes, const std::string& path,
                     int64_t max_pixels);
GreyImage DecodeSunRaster(const std::string& bytes, const std::string& path,
                          int64_t max_pixels);

// Any of the formats above, chosen by the first bytes.
GreyImage DecodeGreyImage(const std::string& bytes, const std::string& path,
                          int64_t max_pixels);

// Refuses non-positive sizes and more than max_pixels pixels (before anything
// is allocated for them).
void CheckImageSize(const std::string& path, const std::string& what,
                    int64_t width, int64_t height, int64_t max_pixels);

}  // namespace rangebrep::io_internal

#endif  // RANGEBREP_IO_DECODERS_H_
