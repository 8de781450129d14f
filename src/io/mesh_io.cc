// ReadMesh (OFF or PLY by content) and the OFF and ascii PLY writers.
#include <cstdio>
#include <stdexcept>
#include <string>

#include "io/mesh_decoders.h"
#include "rangebrep/errors.h"
#include "rangebrep/mesh.h"

namespace rangebrep {
namespace {

// Writers refuse what ReadMesh would refuse, so every written file reads
// back.
void CheckMesh(const PolygonMesh& mesh, const char* function) {
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw std::invalid_argument(std::string(function) + ": vertex " +
                                  std::to_string(i) + " is not finite");
    }
  }
  const int64_t n = static_cast<int64_t>(mesh.vertices.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (mesh.faces[f].size() < 3) {
      throw std::invalid_argument(std::string(function) + ": face " +
                                  std::to_string(f) +
                                  " has fewer than 3 "
                                  "vertices");
    }
    for (int index : mesh.faces[f]) {
      if (index < 0 || index >= n) {
        throw std::invalid_argument(std::string(function) + ": face " +
                                    std::to_string(f) + " has index " +
                                    std::to_string(index) + " out of range");
      }
    }
  }
}

void AppendVertex(const Eigen::Vector3d& p, std::string* out) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%.17g %.17g %.17g\n", p.x(), p.y(),
                p.z());
  *out += buffer;
}

void AppendFace(const std::vector<int>& face, std::string* out) {
  *out += std::to_string(face.size());
  for (int index : face) {
    *out += ' ';
    *out += std::to_string(index);
  }
  *out += '\n';
}

}  // namespace

PolygonMesh ReadMesh(const std::string& path, int64_t max_elements) {
  const std::string bytes = ReadFileBytes(path);
  if (io_internal::HasPlyMagic(bytes)) {
    return io_internal::DecodePly(bytes, path, max_elements);
  }
  if (io_internal::HasOffMagic(bytes)) {
    return io_internal::DecodeOff(bytes, path, max_elements);
  }
  throw InputError(path, bytes.empty()
                             ? "empty file, not a mesh"
                             : "unknown mesh format: wrong magic (expected "
                               "\"OFF\" or \"ply\")");
}

std::string MeshToOffText(const PolygonMesh& mesh) {
  CheckMesh(mesh, "MeshToOffText");
  std::string out = "OFF\n" + std::to_string(mesh.vertices.size()) + " " +
                    std::to_string(mesh.faces.size()) + " 0\n";
  for (const Eigen::Vector3d& p : mesh.vertices) AppendVertex(p, &out);
  for (const std::vector<int>& face : mesh.faces) AppendFace(face, &out);
  return out;
}

void WriteOff(const std::string& path, const PolygonMesh& mesh) {
  WriteFileAtomic(path, MeshToOffText(mesh));
}

void WritePly(const std::string& path, const PolygonMesh& mesh) {
  CheckMesh(mesh, "WritePly");
  bool small = true;  // uchar counts, as most tools expect, when they fit
  for (const std::vector<int>& face : mesh.faces) {
    small = small && face.size() <= 255;
  }
  std::string out =
      "ply\nformat ascii 1.0\ncomment written by rangebrep\nelement vertex " +
      std::to_string(mesh.vertices.size()) +
      "\nproperty double x\nproperty double y\nproperty double z\n"
      "element face " +
      std::to_string(mesh.faces.size()) + "\nproperty list " +
      (small ? "uchar" : "int") + " int vertex_indices\nend_header\n";
  for (const Eigen::Vector3d& p : mesh.vertices) AppendVertex(p, &out);
  for (const std::vector<int>& face : mesh.faces) AppendFace(face, &out);
  WriteFileAtomic(path, out);
}

}  // namespace rangebrep
