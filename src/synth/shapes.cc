// Boxes, prisms and extrusions (polygons with holes) as polyhedra.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rangebrep/synth.h"
#include "synth/plane2d.h"

namespace rangebrep {
namespace {

using Loop2 = std::vector<Eigen::Vector2d>;

// The polygon checked and turned CCW (clockwise input is accepted).
Loop2 CcwPolygon(const Loop2& polygon, const std::string& what) {
  const std::string problem = SimplePolygonProblem(polygon);
  if (!problem.empty()) throw std::invalid_argument(what + " " + problem);
  Loop2 loop = polygon;
  if (TwiceArea(loop) < 0) std::reverse(loop.begin(), loop.end());
  return loop;
}

bool LoopsTouch(const Loop2& a, const Loop2& b) {
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) {
      if (SegmentsTouch(a[i], a[(i + 1) % a.size()], b[j],
                        b[(j + 1) % b.size()])) {
        return true;
      }
    }
  }
  return false;
}

// Adds a bottom (z = 0) and a top (z = height) ring of the loop; returns
// the index of the first bottom vertex.
int AddRings(const Loop2& loop, double height, Polyhedron& p) {
  const int base = static_cast<int>(p.vertices.size());
  for (const auto& q : loop) p.vertices.emplace_back(q.x(), q.y(), 0.0);
  for (const auto& q : loop) p.vertices.emplace_back(q.x(), q.y(), height);
  return base;
}

// Side walls of a ring (outer CCW or hole CW seen from +z): wall i runs
// bottom i, bottom i+1, top i+1, top i, which faces away from the material.
void AddWalls(int base, int n, Polyhedron& p) {
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    p.faces.push_back(
        PolyFace{{base + i, base + j, base + n + j, base + n + i}, {}});
  }
}

std::vector<int> Ring(int base, int n, bool reversed) {
  std::vector<int> ring(n);
  for (int i = 0; i < n; ++i) ring[i] = base + (reversed ? n - 1 - i : i);
  return ring;
}

}  // namespace

Polyhedron MakeBox(const Eigen::Vector3d& size) {
  if (!size.allFinite() || !(size.minCoeff() > 0.0)) {
    throw std::invalid_argument("box size must be three positive numbers");
  }
  const double x = size.x() / 2, y = size.y() / 2;
  Polyhedron p = MakePrism({{-x, -y}, {x, -y}, {x, y}, {-x, y}}, size.z());
  for (auto& v : p.vertices) v.z() -= size.z() / 2;
  return p;
}

Polyhedron MakePrism(const std::vector<Eigen::Vector2d>& polygon,
                     double height) {
  return MakeExtrusion(polygon, {}, height);
}

Polyhedron MakeExtrusion(const std::vector<Eigen::Vector2d>& polygon,
                         const std::vector<std::vector<Eigen::Vector2d>>& holes,
                         double height) {
  if (!std::isfinite(height) || !(height > 0.0)) {
    throw std::invalid_argument("height must be a positive number");
  }
  const Loop2 outer = CcwPolygon(polygon, "polygon");
  std::vector<Loop2> inner;
  for (size_t h = 0; h < holes.size(); ++h) {
    const std::string name = "hole " + std::to_string(h);
    Loop2 loop = CcwPolygon(holes[h], name);
    std::reverse(loop.begin(), loop.end());  // holes run clockwise
    for (const auto& q : loop) {
      if (!InsideLoops(q, {outer})) {
        throw std::invalid_argument(name + " is not inside the polygon");
      }
    }
    if (LoopsTouch(loop, outer)) {
      throw std::invalid_argument(name + " touches the polygon");
    }
    for (size_t k = 0; k < inner.size(); ++k) {
      if (LoopsTouch(loop, inner[k]) || InsideLoops(loop[0], {inner[k]}) ||
          InsideLoops(inner[k][0], {loop})) {
        throw std::invalid_argument(name + " overlaps hole " +
                                    std::to_string(k));
      }
    }
    inner.push_back(std::move(loop));
  }

  Polyhedron p;
  const int n = static_cast<int>(outer.size());
  AddRings(outer, height, p);
  std::vector<int> hole_base;
  for (const Loop2& loop : inner)
    hole_base.push_back(AddRings(loop, height, p));
  // Caps: the bottom seen from below runs backwards.
  PolyFace bottom{Ring(0, n, true), {}};
  PolyFace top{Ring(n, n, false), {}};
  for (size_t h = 0; h < inner.size(); ++h) {
    const int m = static_cast<int>(inner[h].size());
    bottom.holes.push_back(Ring(hole_base[h], m, true));
    top.holes.push_back(Ring(hole_base[h] + m, m, false));
  }
  p.faces.push_back(std::move(bottom));
  p.faces.push_back(std::move(top));
  AddWalls(0, n, p);
  for (size_t h = 0; h < inner.size(); ++h) {
    AddWalls(hole_base[h], static_cast<int>(inner[h].size()), p);
  }
  return p;
}

}  // namespace rangebrep
