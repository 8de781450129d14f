// Structure of a result mesh: shared edges, orientation, degenerate and
// non-planar faces (scenes/FORMAT.md, "How a reconstruction is scored").
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "eval/plane_fit.h"
#include "rangebrep/eval.h"
#include "rangebrep/render.h"

namespace rangebrep {
namespace {

// Vertex ids after merging vertices with exactly equal coordinates.
std::vector<int> WeldExact(const std::vector<Eigen::Vector3d>& vertices) {
  std::map<std::array<double, 3>, int> first;
  std::vector<int> id(vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) {
    const auto& v = vertices[i];
    id[i] = first
                .emplace(std::array<double, 3>{v.x(), v.y(), v.z()},
                         static_cast<int>(i))
                .first->second;
  }
  return id;
}

// A face's loop of welded ids with repeats of the same vertex in a row
// (a zero-length edge) removed.
std::vector<int> CleanLoop(const std::vector<int>& face,
                           const std::vector<int>& id) {
  std::vector<int> loop;
  for (int v : face) {
    const int w = id.at(v);
    if (loop.empty() || loop.back() != w) loop.push_back(w);
  }
  while (loop.size() > 1 && loop.front() == loop.back()) loop.pop_back();
  return loop;
}

struct EdgeUse {
  int forward = 0;   // as (low, high)
  int backward = 0;  // as (high, low)
};

}  // namespace

void MeshStructureOptions::Check() const {
  if (!(degenerate_area_ratio >= 0.0 && degenerate_area_ratio < 1.0)) {
    throw std::invalid_argument(
        "degenerate_area_ratio must be in [0, 1), got " +
        std::to_string(degenerate_area_ratio));
  }
}

MeshStructure MeasureMeshStructure(const PolygonMesh& mesh,
                                   const MeshStructureOptions& options) {
  options.Check();
  MeshStructure s;
  s.vertices = static_cast<int>(mesh.vertices.size());
  s.faces = static_cast<int>(mesh.faces.size());
  const std::vector<int> id = WeldExact(mesh.vertices);

  std::map<std::pair<int, int>, EdgeUse> edges;
  for (const auto& face : mesh.faces) {
    for (int v : face) {
      if (v < 0 || v >= s.vertices) {
        throw std::invalid_argument("MeasureMeshStructure: vertex index " +
                                    std::to_string(v) + " out of range");
      }
    }
    const std::vector<int> loop = CleanLoop(face, id);
    const size_t k = loop.size();
    if (k >= 2) {
      for (size_t i = 0; i < k; ++i) {
        const int a = loop[i];
        const int b = loop[(i + 1) % k];
        if (k == 2 && i == 1) break;  // a 2-gon has one edge, not two
        EdgeUse& use = edges[{std::min(a, b), std::max(a, b)}];
        (a < b ? use.forward : use.backward)++;
      }
    }

    std::vector<Eigen::Vector3d> points;
    for (int w : loop) points.push_back(mesh.vertices[w]);
    std::vector<Eigen::Vector3d> distinct = points;
    std::sort(distinct.begin(), distinct.end(),
              [](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
                return std::lexicographical_compare(p.data(), p.data() + 3,
                                                    q.data(), q.data() + 3);
              });
    distinct.erase(std::unique(distinct.begin(), distinct.end()),
                   distinct.end());
    if (distinct.size() < 3) {
      ++s.degenerate_faces;
      continue;
    }
    double diameter2 = 0.0;
    for (const auto& p : points) {
      for (const auto& q : points) {
        diameter2 = std::max(diameter2, (p - q).squaredNorm());
      }
    }
    const double area = 0.5 * NewellNormal(points).norm();
    if (area <= options.degenerate_area_ratio * diameter2) {
      ++s.degenerate_faces;
      continue;
    }
    if (const auto plane = eval_internal::FitPlaneTls(points)) {
      s.max_nonplanarity = std::max(s.max_nonplanarity,
                                    eval_internal::MaxDistance(*plane, points));
    }
  }

  s.edges = static_cast<int>(edges.size());
  for (const auto& [key, use] : edges) {
    const int uses = use.forward + use.backward;
    if (uses == 1) ++s.boundary_edges;
    if (uses > 2) ++s.nonmanifold_edges;
    if (use.forward >= 2 || use.backward >= 2) ++s.misoriented_edges;
  }
  return s;
}

}  // namespace rangebrep
