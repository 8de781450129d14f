// The mesh decoders behind ReadMesh, each working on a whole file in memory.
#ifndef RANGEBREP_IO_MESH_DECODERS_H_
#define RANGEBREP_IO_MESH_DECODERS_H_

#include <cstdint>
#include <string>

#include "rangebrep/mesh.h"

namespace rangebrep::io_internal {

bool HasPlyMagic(const std::string& bytes);
// True if the first token (after comments) is an OFF keyword.
bool HasOffMagic(const std::string& bytes);

PolygonMesh DecodeOff(const std::string& bytes, const std::string& path,
                      int64_t max_elements);
PolygonMesh DecodePly(const std::string& bytes, const std::string& path,
                      int64_t max_elements);

}  // namespace rangebrep::io_internal

#endif  // RANGEBREP_IO_MESH_DECODERS_H_
