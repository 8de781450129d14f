// STEP (ISO 10303-21, AP214) for CAD tools (issue 7): the B-rep, and the
// closed solids of `reconstruct --solid` and `fuse`, as planar faces bounded
// by loops of straight edges, each edge shared by the faces it bounds, in a
// closed shell and solid where the faces close. Written and read back with
// OpenCASCADE, which is optional at build time.
#ifndef RANGEBREP_STEP_H_
#define RANGEBREP_STEP_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "rangebrep/brep.h"
#include "rangebrep/mesh.h"

namespace rangebrep {

// Whether this build has OpenCASCADE. Without it every function below
// throws Failure saying that STEP is not available.
bool StepAvailable();

// A planar face: its outer loop (CCW seen from outside) and its holes (CW),
// as indices into the vertices.
struct StepFace {
  std::vector<std::vector<int>> loops;
};

// The faces as STEP text. Loops run along straight edges between vertices
// (one edge per pair of vertices, shared by every face that uses it). When
// every edge has two faces the shell is closed and written as a solid,
// else as an open shell. name becomes the product's name. The header's
// time stamp is fixed, so the same faces give the same bytes.
std::string FacesToStep(const std::vector<Eigen::Vector3d>& vertices,
                        const std::vector<StepFace>& faces,
                        const std::string& name);
// The B-rep's faces with their holes (an open shell: the visible faces).
std::string BRepToStep(const BRep& brep, const std::string& name);
// A polygon mesh's polygons as faces (a solid when the mesh is closed).
std::string MeshToStep(const PolygonMesh& mesh, const std::string& name);

// What OpenCASCADE reads back from a STEP file.
struct StepContents {
  int faces = 0, edges = 0, vertices = 0;  // distinct topological entities
  int solids = 0, shells = 0, closed_shells = 0;
  bool valid = false;   // BRepCheck_Analyzer finds nothing wrong
  double volume = 0.0;  // of the solids (BRepGProp)
  double area = 0.0;    // of the faces
};
// InputError naming path if it cannot be read as STEP.
StepContents ReadStepContents(const std::string& path);

}  // namespace rangebrep

#endif  // RANGEBREP_STEP_H_
