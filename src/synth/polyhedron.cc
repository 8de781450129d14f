// The polyhedron type: checks, planes, transforms, conversion to a mesh.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "rangebrep/render.h"
#include "rangebrep/synth.h"
#include "synth/plane2d.h"

namespace rangebrep {
namespace {

std::string FaceName(int face) { return "face " + std::to_string(face); }

std::vector<Eigen::Vector3d> LoopPoints(const Polyhedron& p,
                                        const std::vector<int>& loop) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(loop.size());
  for (int i : loop) points.push_back(p.vertices[i]);
  return points;
}

double Diagonal(const Polyhedron& p) {
  Eigen::Vector3d lo = p.vertices[0], hi = p.vertices[0];
  for (const auto& v : p.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return (hi - lo).norm();
}

// Signed volume by the divergence theorem, loop by loop (holes run the other
// way, so their area counts negative).
double SignedVolume(const Polyhedron& p) {
  double six_volume = 0.0;
  auto add_loop = [&](const std::vector<int>& loop) {
    const Eigen::Vector3d& a = p.vertices[loop[0]];
    for (size_t i = 1; i + 1 < loop.size(); ++i) {
      six_volume += a.dot(p.vertices[loop[i]].cross(p.vertices[loop[i + 1]]));
    }
  };
  for (const PolyFace& f : p.faces) {
    add_loop(f.outer);
    for (const auto& h : f.holes) add_loop(h);
  }
  return six_volume / 6.0;
}

// The nearest vertex of `loop` that M sees without any boundary in between,
// as a position in loop. The bridge M-P must not touch any edge except at P
// (edges of loop and of the holes still to be joined, `others`).
size_t BridgeTarget(const std::vector<Eigen::Vector2d>& pts,
                    const std::vector<int>& loop, int m,
                    const std::vector<std::vector<int>>& others) {
  const Eigen::Vector2d M = pts[m];
  size_t best = loop.size();
  double best_d = std::numeric_limits<double>::infinity();
  const size_t n = loop.size();
  for (size_t k = 0; k < n; ++k) {
    const int p = loop[k];
    const Eigen::Vector2d P = pts[p];
    const double dist = (P - M).squaredNorm();
    if (!(dist < best_d)) continue;
    // The bridge must leave P into the polygon's inside (left of both
    // edges at a convex vertex, of either at a reflex one).
    const Eigen::Vector2d prev = pts[loop[(k + n - 1) % n]];
    const Eigen::Vector2d next = pts[loop[(k + 1) % n]];
    const Eigen::Vector2d dir = M - P;
    const double l1 = Cross2(P - prev, dir), l2 = Cross2(next - P, dir);
    const bool convex = Cross2(P - prev, next - P) >= 0.0;
    if (convex ? !(l1 > 0.0 && l2 > 0.0) : !(l1 > 0.0 || l2 > 0.0)) continue;
    bool blocked = false;
    auto test_loop = [&](const std::vector<int>& l) {
      for (size_t i = 0; i < l.size() && !blocked; ++i) {
        const int a = l[i], b = l[(i + 1) % l.size()];
        if (a == p || b == p || a == m || b == m) continue;
        if (SegmentsTouch(M, P, pts[a], pts[b])) blocked = true;
      }
    };
    test_loop(loop);
    for (const auto& o : others) test_loop(o);
    if (!blocked) {
      best = k;
      best_d = dist;
    }
  }
  return best;
}

// One weakly simple loop for a face with holes (see PolyhedraToMesh).
std::vector<int> BridgeFace(const Polyhedron& p, const PolyFace& face) {
  if (face.holes.empty()) return face.outer;
  const Eigen::Vector3d normal = NewellNormal(LoopPoints(p, face.outer));
  std::vector<Eigen::Vector2d> pts = ProjectToPlane(p.vertices, normal);
  std::vector<int> loop = face.outer;
  std::vector<std::vector<int>> holes = face.holes;
  // Rightmost hole first, joined from its rightmost vertex (Eberly).
  auto max_x = [&](const std::vector<int>& h) {
    double x = -std::numeric_limits<double>::infinity();
    for (int i : h) x = std::max(x, pts[i].x());
    return x;
  };
  std::stable_sort(
      holes.begin(), holes.end(),
      [&](const auto& a, const auto& b) { return max_x(a) > max_x(b); });
  while (!holes.empty()) {
    std::vector<int> hole = holes.front();
    holes.erase(holes.begin());
    size_t mk = 0;
    for (size_t k = 1; k < hole.size(); ++k) {
      if (pts[hole[k]].x() > pts[hole[mk]].x()) mk = k;
    }
    std::vector<std::vector<int>> others = holes;
    others.push_back(hole);
    const size_t pk = BridgeTarget(pts, loop, hole[mk], others);
    if (pk == loop.size()) {
      throw std::invalid_argument("cannot bridge a hole of a face");
    }
    std::vector<int> joined(loop.begin(), loop.begin() + pk + 1);
    for (size_t k = 0; k <= hole.size(); ++k) {
      joined.push_back(hole[(mk + k) % hole.size()]);
    }
    joined.insert(joined.end(), loop.begin() + pk, loop.end());
    loop = std::move(joined);
  }
  return loop;
}

}  // namespace

int Polyhedron::CountHoles() const {
  int n = 0;
  for (const PolyFace& f : faces) n += static_cast<int>(f.holes.size());
  return n;
}

void CheckPolyhedron(const Polyhedron& p) {
  const int nv = static_cast<int>(p.vertices.size());
  if (nv < 4) throw std::invalid_argument("fewer than 4 vertices");
  if (p.faces.size() < 4) throw std::invalid_argument("fewer than 4 faces");
  for (int i = 0; i < nv; ++i) {
    if (!p.vertices[i].allFinite()) {
      throw std::invalid_argument("vertex " + std::to_string(i) +
                                  " is not finite");
    }
  }
  const double diag = Diagonal(p);
  if (!(diag > 0.0)) throw std::invalid_argument("all vertices coincide");
  std::map<std::pair<int, int>, int> edges;  // directed edge -> uses
  for (size_t f = 0; f < p.faces.size(); ++f) {
    const PolyFace& face = p.faces[f];
    std::vector<const std::vector<int>*> loops = {&face.outer};
    for (const auto& h : face.holes) loops.push_back(&h);
    for (const std::vector<int>* loop : loops) {
      if (loop->size() < 3) {
        throw std::invalid_argument(FaceName(f) +
                                    " has a loop of fewer than 3 vertices");
      }
      std::vector<int> sorted = *loop;
      std::sort(sorted.begin(), sorted.end());
      if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
        throw std::invalid_argument(FaceName(f) + " repeats a vertex");
      }
      for (size_t i = 0; i < loop->size(); ++i) {
        const int a = (*loop)[i], b = (*loop)[(i + 1) % loop->size()];
        if (a < 0 || a >= nv) {
          throw std::invalid_argument(FaceName(f) + ": vertex index " +
                                      std::to_string(a) + " out of range");
        }
        ++edges[{a, b}];
      }
    }
    const Eigen::Vector3d normal = NewellNormal(LoopPoints(p, face.outer));
    const double norm = normal.norm();
    if (!(norm > 1e-12 * diag * diag)) {
      throw std::invalid_argument(FaceName(f) + " is degenerate (zero area)");
    }
    const Eigen::Vector3d n = normal / norm;
    const double d = -n.dot(p.vertices[face.outer[0]]);
    for (const std::vector<int>* loop : loops) {
      for (int i : *loop) {
        if (std::abs(n.dot(p.vertices[i]) + d) > 1e-6 * diag) {
          throw std::invalid_argument(FaceName(f) + " is not planar");
        }
      }
      if (loop != loops[0] &&
          NewellNormal(LoopPoints(p, *loop)).dot(n) >= 0.0) {
        throw std::invalid_argument(FaceName(f) +
                                    " has a hole oriented like its outer "
                                    "loop (holes run clockwise)");
      }
    }
  }
  for (const auto& [edge, uses] : edges) {
    const std::string name = "edge " + std::to_string(edge.first) + "-" +
                             std::to_string(edge.second);
    if (uses != 1) {
      throw std::invalid_argument(name + " is used " + std::to_string(uses) +
                                  " times in one direction (faces not "
                                  "consistently oriented)");
    }
    if (!edges.count({edge.second, edge.first})) {
      throw std::invalid_argument(name + " has no opposite edge (not closed)");
    }
  }
  if (!(SignedVolume(p) > 0.0)) {
    throw std::invalid_argument("faces are oriented inward (negative volume)");
  }
}

Eigen::Vector4d FacePlane(const Polyhedron& p, int face) {
  const std::vector<int>& outer = p.faces[face].outer;
  const Eigen::Vector3d n = NewellNormal(LoopPoints(p, outer)).normalized();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : outer) centroid += p.vertices[i];
  centroid /= static_cast<double>(outer.size());
  Eigen::Vector4d plane;
  plane << n, -n.dot(centroid);
  return plane;
}

Polyhedron TransformPolyhedron(const Polyhedron& p,
                               const Eigen::Matrix3d& rotation,
                               const Eigen::Vector3d& translation) {
  Polyhedron out = p;
  for (auto& v : out.vertices) v = rotation * v + translation;
  return out;
}

Polyhedron PolyhedronFromMesh(const PolygonMesh& mesh) {
  Polyhedron p;
  p.vertices = mesh.vertices;
  for (const auto& f : mesh.faces) p.faces.push_back(PolyFace{f, {}});
  return p;
}

PolygonMesh PolyhedraToMesh(const std::vector<Polyhedron>& polyhedra) {
  PolygonMesh mesh;
  for (const Polyhedron& p : polyhedra) {
    const int base = static_cast<int>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), p.vertices.begin(),
                         p.vertices.end());
    for (const PolyFace& f : p.faces) {
      std::vector<int> loop = BridgeFace(p, f);
      for (int& i : loop) i += base;
      mesh.faces.push_back(std::move(loop));
    }
  }
  return mesh;
}

}  // namespace rangebrep
