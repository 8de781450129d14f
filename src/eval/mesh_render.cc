#include "eval/mesh_render.h"

#include <vector>

namespace rangebrep::eval_internal {

RenderResult RenderMesh(const PolygonMesh& mesh, const Camera& camera) {
  std::vector<RenderFace> faces;
  std::vector<int> mesh_face;  // render face -> mesh face
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (mesh.faces[f].size() < 3) continue;
    RenderFace face;
    face.loops.emplace_back();
    for (int v : mesh.faces[f]) face.loops[0].push_back(mesh.vertices.at(v));
    faces.push_back(std::move(face));
    mesh_face.push_back(static_cast<int>(f));
  }
  RenderOptions options;
  options.front_faces_only = true;  // a misoriented face counts as missing
  RenderResult result = RenderFaces(faces, camera, options);
  for (int& f : result.face) {
    if (f >= 0) f = mesh_face[f];
  }
  return result;
}

}  // namespace rangebrep::eval_internal
