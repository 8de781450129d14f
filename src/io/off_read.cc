// OFF meshes: "OFF" (or COFF, NOFF, STOFF... whose extra vertex columns are
// ignored), counts, vertices, then faces "n i0 ... in-1 [colour]".
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "io/mesh_decoders.h"
#include "io/text_scanner.h"
#include "rangebrep/errors.h"

namespace rangebrep::io_internal {
namespace {

// "OFF" with any of the optional prefixes ST, C, N (in that order); false for
// 4OFF and nOFF (other dimensions), which we cannot read.
bool ParseOffKeyword(std::string_view token, bool* has_extras) {
  if (token.size() < 3 || token.substr(token.size() - 3) != "OFF") {
    return false;
  }
  std::string_view prefix = token.substr(0, token.size() - 3);
  *has_extras = !prefix.empty();
  if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2);
  if (prefix.substr(0, 1) == "C") prefix.remove_prefix(1);
  if (prefix.substr(0, 1) == "N") prefix.remove_prefix(1);
  return prefix.empty();
}

}  // namespace

bool HasOffMagic(const std::string& bytes) {
  TextScanner scan(bytes, "", "OFF header", /*comments=*/true);
  if (scan.AtEnd()) return false;
  bool extras = false;
  return ParseOffKeyword(scan.Token("OFF keyword"), &extras);
}

PolygonMesh DecodeOff(const std::string& bytes, const std::string& path,
                      int64_t max_elements) {
  TextScanner scan(bytes, path, "OFF data", /*comments=*/true);
  bool extras = false;
  if (!ParseOffKeyword(scan.Token("OFF keyword"), &extras)) {
    scan.Fail("not an OFF file (wrong magic: expected \"OFF\")");
  }
  const int64_t num_vertices = scan.Int("vertex count", 0, INT64_MAX);
  const int64_t num_faces = scan.Int("face count", 0, INT64_MAX);
  if (num_vertices > max_elements || num_faces > max_elements) {
    scan.Fail("absurd OFF counts: " + std::to_string(num_vertices) +
              " vertices, " + std::to_string(num_faces) + " faces (limit " +
              std::to_string(max_elements) + ")");
  }
  // The edge count is often left out; it is never needed.
  if (!scan.LineEnded()) scan.Int("edge count", 0, INT64_MAX);

  // A vertex takes at least 6 bytes ("0 0 0\n"), a face at least 8
  // ("3 0 1 2\n"): refuse counts the file cannot hold before allocating.
  const int64_t left = static_cast<int64_t>(scan.remaining());
  if (num_vertices * 6 + num_faces * 8 > left + 1) {
    scan.Fail(
        "truncated OFF data or absurd counts: " + std::to_string(num_vertices) +
        " vertices and " + std::to_string(num_faces) + " faces cannot fit in " +
        std::to_string(left) + " bytes");
  }

  PolygonMesh mesh;
  mesh.vertices.resize(static_cast<size_t>(num_vertices));
  for (int64_t i = 0; i < num_vertices; ++i) {
    Eigen::Vector3d& p = mesh.vertices[static_cast<size_t>(i)];
    for (int k = 0; k < 3; ++k) p[k] = scan.Double("vertex coordinate");
    if (!p.allFinite()) {
      scan.Fail("vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
    // Colour, normal or texture columns of COFF/NOFF/STOFF.
    if (extras) scan.SkipLine();
  }
  mesh.faces.resize(static_cast<size_t>(num_faces));
  for (int64_t f = 0; f < num_faces; ++f) {
    const int64_t n = scan.Int("face vertex count", 0, INT64_MAX);
    if (n < 3) {
      scan.Fail("face " + std::to_string(f) + " has " + std::to_string(n) +
                " vertices (at least 3 needed)");
    }
    if (n > static_cast<int64_t>(scan.remaining() / 2) + 1) {
      scan.Fail("truncated OFF data: face " + std::to_string(f) + " claims " +
                std::to_string(n) + " vertices");
    }
    std::vector<int>& face = mesh.faces[static_cast<size_t>(f)];
    face.resize(static_cast<size_t>(n));
    for (int64_t k = 0; k < n; ++k) {
      const int64_t index = scan.Int("vertex index", INT64_MIN, INT64_MAX);
      if (index < 0 || index >= num_vertices) {
        scan.Fail("face " + std::to_string(f) + ": vertex index " +
                  std::to_string(index) + " out of range (" +
                  std::to_string(num_vertices) + " vertices)");
      }
      face[static_cast<size_t>(k)] = static_cast<int>(index);
    }
    scan.SkipLine();  // optional face colour
  }
  return mesh;
}

}  // namespace rangebrep::io_internal
