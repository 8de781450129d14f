#include "rangebrep/fuse.h"
#include "rangebrep/step.h"

namespace rangebrep {

std::string FusedSolidToStep(const FusedSolid& solid, const std::string& name) {
  std::vector<StepFace> faces;
  faces.reserve(solid.faces.size());
  for (const FusedFace& face : solid.faces) {
    StepFace out;
    out.loops.push_back(face.vertices);
    out.loops.insert(out.loops.end(), face.holes.begin(), face.holes.end());
    faces.push_back(std::move(out));
  }
  return FacesToStep(solid.vertices, faces, name);
}

}  // namespace rangebrep
