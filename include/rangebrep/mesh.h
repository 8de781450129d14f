// Polygon meshes: the format results are exchanged and scored in.
#ifndef RANGEBREP_MESH_H_
#define RANGEBREP_MESH_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rangebrep/io.h"

namespace rangebrep {

struct PolygonMesh {
  std::vector<Eigen::Vector3d> vertices;
  // Each face a loop of vertex indices, CCW seen from outside.
  std::vector<std::vector<int>> faces;
};

// OFF (plain, also "COFF"/"NOFF" headers with the extra columns ignored) or
// PLY (ascii, binary_little_endian, binary_big_endian; vertex x y z, face
// vertex_indices/vertex_index), chosen by content. InputError on bad input:
// wrong magic, truncated, index out of range, non-finite coordinate, absurd
// counts (refused before allocating: each element count is checked against
// max_elements and against what the file can hold), faces with fewer than 3
// vertices. Other PLY properties and elements are skipped.
PolygonMesh ReadMesh(const std::string& path,
                     int64_t max_elements = kDefaultMaxPixels);

// Coordinates printed with 17 significant digits, so they read back exactly.
// The writers throw std::invalid_argument for a mesh ReadMesh would refuse
// (non-finite vertex, index out of range, face with fewer than 3 vertices).
void WriteOff(const std::string& path, const PolygonMesh& mesh);
void WritePly(const std::string& path, const PolygonMesh& mesh);  // ascii
std::string MeshToOffText(const PolygonMesh& mesh);

}  // namespace rangebrep

#endif  // RANGEBREP_MESH_H_
