// The B-rep and polygon meshes as STEP faces (no OpenCASCADE here).
#include "rangebrep/step.h"

namespace rangebrep {

std::string BRepToStep(const BRep& brep, const std::string& name) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(brep.vertices.size());
  for (const BRepVertex& vertex : brep.vertices) {
    points.push_back(vertex.point_cam);
  }
  std::vector<StepFace> faces;
  for (const BRepFace& face : brep.faces) {
    StepFace out;
    out.loops.push_back(face.outer.vertices);
    for (const BRepLoop& hole : face.holes) out.loops.push_back(hole.vertices);
    faces.push_back(std::move(out));
  }
  return FacesToStep(points, faces, name);
}

std::string MeshToStep(const PolygonMesh& mesh, const std::string& name) {
  std::vector<StepFace> faces;
  faces.reserve(mesh.faces.size());
  for (const std::vector<int>& polygon : mesh.faces) {
    faces.push_back({{polygon}});
  }
  return FacesToStep(mesh.vertices, faces, name);
}

}  // namespace rangebrep
