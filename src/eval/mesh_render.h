// Internal to the eval stage: a polygon mesh rendered with a scene's camera.
#ifndef RANGEBREP_EVAL_MESH_RENDER_H_
#define RANGEBREP_EVAL_MESH_RENDER_H_

#include "rangebrep/camera.h"
#include "rangebrep/mesh.h"
#include "rangebrep/render.h"

namespace rangebrep::eval_internal {

// RenderFaces of the mesh's faces, front faces only; result.face holds the
// mesh's face index (faces with fewer than 3 vertices are never drawn).
RenderResult RenderMesh(const PolygonMesh& mesh, const Camera& camera);

}  // namespace rangebrep::eval_internal

#endif  // RANGEBREP_EVAL_MESH_RENDER_H_
