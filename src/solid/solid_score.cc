// A solid scored against the true object (issue 5, "What it must reach";
// FORMAT.md: closedness, orientation, volume IoU, share of the truth
// inside), by exact booleans of the meshes' triangles.
#include <map>
#include <mutex>

#include "geom/cgal_lock.h"
#include "geom/exact_geometry.h"
#include "rangebrep/solid.h"
#include "solid/nef_solid.h"

namespace rangebrep {

SolidScore ScoreSolid(const PolygonMesh& solid_mesh, const PolygonMesh& truth) {
  const std::lock_guard<std::recursive_mutex> hold(geom::CgalLock());
  SolidScore score;
  // Closed: every directed edge has its reverse.
  std::map<std::pair<int, int>, int> uses;
  for (const auto& face : solid_mesh.faces) {
    for (size_t k = 0; k < face.size(); ++k) {
      ++uses[{face[k], face[(k + 1) % face.size()]}];
    }
  }
  score.closed = !uses.empty();
  for (const auto& [edge, count] : uses) {
    const auto reverse = uses.find({edge.second, edge.first});
    if (reverse == uses.end() || reverse->second != count) score.closed = false;
  }
  if (!score.closed) return score;  // bounds no volume
  const solid::NefSolid a =
      solid::NefSolid::FromClosedSoup(solid::TriangleSoup(solid_mesh));
  const solid::NefSolid b =
      solid::NefSolid::FromClosedSoup(solid::TriangleSoup(truth));
  score.volume = geom::RoundToNearest(a.Volume());
  score.true_volume = geom::RoundToNearest(b.Volume());
  score.common_volume = geom::RoundToNearest(a.Intersection(b).Volume());
  const double united = score.volume + score.true_volume - score.common_volume;
  score.iou = united > 0 ? score.common_volume / united : 0.0;
  score.contained =
      score.true_volume > 0 ? score.common_volume / score.true_volume : 0.0;
  return score;
}

}  // namespace rangebrep
