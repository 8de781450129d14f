// Exact inputs for the exact stage: polyhedra with integer vertices in the
// camera frame, their true labels (rendered), exact planes (integer cross
// products), true adjacency, and exact jump lines (the viewing planes of
// their silhouette edges), so the B-rep can be compared with exact values.
#ifndef RANGEBREP_TESTS_EXACT_FIXTURE_H_
#define RANGEBREP_TESTS_EXACT_FIXTURE_H_

#include <gmpxx.h>

#include <Eigen/Geometry>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "rangebrep/exact_stage.h"
#include "rangebrep/render.h"
#include "rangebrep/synth.h"

namespace rangebrep::testing {

// The integer plane n . X + d = 0 of a face, n outward, from three of its
// outer loop's vertices (exact while coordinates are small integers).
inline Eigen::Vector4d IntegerPlane(const Polyhedron& p, const PolyFace& f) {
  const Eigen::Vector3d a = p.vertices[f.outer[0]];
  // Newell's normal is exact for integer coordinates and any planar loop.
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < f.outer.size(); ++k) {
    const Eigen::Vector3d& s = p.vertices[f.outer[k]];
    const Eigen::Vector3d& t = p.vertices[f.outer[(k + 1) % f.outer.size()]];
    n += Eigen::Vector3d((s.y() - t.y()) * (s.z() + t.z()),
                         (s.z() - t.z()) * (s.x() + t.x()),
                         (s.x() - t.x()) * (s.y() + t.y()));
  }
  return {n.x(), n.y(), n.z(), -n.dot(a)};
}

struct ExactScene {
  ExactStageInput input;
  std::vector<Polyhedron> objects;
  // Vertex of object o, index k, as (o, k), for faces seen.
  std::set<std::array<long, 3>> visible_vertices;
};

// Faces are labelled in object order, 1-based, including unseen ones.
inline ExactScene MakeExactScene(const std::vector<Polyhedron>& objects,
                                 const Camera& camera) {
  ExactScene scene;
  scene.objects = objects;
  ExactStageInput& in = scene.input;
  in.camera = camera;
  in.width = camera.width;
  in.height = camera.height;
  std::vector<RenderFace> render;
  struct Ref {
    int object, face;
  };
  std::vector<Ref> refs;
  for (size_t o = 0; o < objects.size(); ++o) {
    for (size_t f = 0; f < objects[o].faces.size(); ++f) {
      RenderFace face;
      std::vector<Eigen::Vector3d> loop;
      for (int v : objects[o].faces[f].outer) {
        loop.push_back(objects[o].vertices[v]);
      }
      face.loops.push_back(loop);
      for (const auto& hole : objects[o].faces[f].holes) {
        std::vector<Eigen::Vector3d> h;
        for (int v : hole) h.push_back(objects[o].vertices[v]);
        face.loops.push_back(h);
      }
      render.push_back(face);
      refs.push_back({static_cast<int>(o), static_cast<int>(f)});
    }
  }
  const RenderResult rendered = RenderFaces(render, camera);
  in.labels.assign(rendered.face.size(), 0);
  std::map<int, int> pixels;
  for (size_t i = 0; i < rendered.face.size(); ++i) {
    in.labels[i] = rendered.face[i] + 1;
    if (in.labels[i] > 0) ++pixels[in.labels[i]];
  }
  // Faces seen, with their planes.
  std::map<std::pair<int, int>, int> label_of;  // (object, face) -> label
  for (size_t l = 0; l < refs.size(); ++l) {
    label_of[{refs[l].object, refs[l].face}] = static_cast<int>(l) + 1;
    if (pixels.count(static_cast<int>(l) + 1) == 0) continue;
    const Polyhedron& p = objects[refs[l].object];
    const PolyFace& f = p.faces[refs[l].face];
    const Eigen::Vector4d plane = IntegerPlane(p, f);
    in.faces.push_back({static_cast<int>(l) + 1, plane.head<3>(), plane.w(),
                        pixels[static_cast<int>(l) + 1], 0.0});
    for (int v : f.outer) scene.visible_vertices.insert({refs[l].object, v, 0});
    for (const auto& hole : f.holes) {
      for (int v : hole) scene.visible_vertices.insert({refs[l].object, v, 0});
    }
  }
  // Edges of each object: (min, max) vertex -> the faces using it.
  std::map<std::pair<int, int>, std::set<int>> roof_pairs;
  for (size_t o = 0; o < objects.size(); ++o) {
    std::map<std::pair<int, int>, std::vector<int>> faces_of;
    for (size_t f = 0; f < objects[o].faces.size(); ++f) {
      const PolyFace& face = objects[o].faces[f];
      std::vector<std::vector<int>> loops = {face.outer};
      loops.insert(loops.end(), face.holes.begin(), face.holes.end());
      for (const auto& loop : loops) {
        for (size_t k = 0; k < loop.size(); ++k) {
          const int a = loop[k], b = loop[(k + 1) % loop.size()];
          faces_of[std::minmax(a, b)].push_back(static_cast<int>(f));
        }
      }
    }
    for (const auto& [edge, faces] : faces_of) {
      const int la = label_of[{static_cast<int>(o), faces[0]}];
      const int lb = label_of[{static_cast<int>(o), faces[1]}];
      const bool seen_a = pixels.count(la) > 0, seen_b = pixels.count(lb) > 0;
      if (seen_a && seen_b) {
        roof_pairs[std::minmax(la, lb)];
        continue;
      }
      if (!seen_a && !seen_b) continue;
      // A silhouette edge: its viewing plane m . X = 0 (pinhole: m = P x Q),
      // in the image m . r(u, v) = 0 scaled by fx fy; all exact for integer
      // P, Q and dyadic camera values.
      const Eigen::Vector3d& P = objects[o].vertices[edge.first];
      const Eigen::Vector3d& Q = objects[o].vertices[edge.second];
      Eigen::Vector3d line;
      if (camera.IsPinhole()) {
        const Eigen::Vector3d m = P.cross(Q);
        line = {m.x() * camera.fy, m.y() * camera.fx,
                m.z() * camera.fx * camera.fy - m.x() * camera.fy * camera.cx -
                    m.y() * camera.fx * camera.cy};
      } else {
        const Eigen::Vector2d p(P.x() / camera.pixel_size + camera.cx,
                                P.y() / camera.pixel_size + camera.cy);
        const Eigen::Vector2d q(Q.x() / camera.pixel_size + camera.cx,
                                Q.y() / camera.pixel_size + camera.cy);
        line = {q.y() - p.y(), p.x() - q.x(), q.x() * p.y() - p.x() * q.y()};
      }
      in.jump_lines.push_back({line, seen_a ? la : lb});
    }
  }
  // Adjacency from the labels: touching faces of one object that share an
  // edge meet at a roof; any other touching pair across a jump.
  std::map<std::pair<int, int>, int> border;
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const int a = in.labels[v * in.width + u];
      if (a == 0) continue;
      for (const int b :
           {u + 1 < in.width ? in.labels[v * in.width + u + 1] : 0,
            v + 1 < in.height ? in.labels[(v + 1) * in.width + u] : 0}) {
        if (b != 0 && b != a) ++border[std::minmax(a, b)];
      }
    }
  }
  for (const auto& [pair, count] : border) {
    RegionAdjacency adjacency;
    adjacency.label_a = pair.first;
    adjacency.label_b = pair.second;
    adjacency.kind =
        roof_pairs.count(pair) ? BorderKind::kRoof : BorderKind::kJump;
    adjacency.border_pixels = count;
    in.adjacency.push_back(adjacency);
  }
  return scene;
}

inline mpq_class Rational(const std::string& text) {
  mpq_class q(text, 10);
  q.canonicalize();
  return q;
}

// The B-rep vertex's exact coordinates.
inline std::array<mpq_class, 3> ExactPoint(const BRepVertex& v) {
  return {Rational(v.exact_cam[0]), Rational(v.exact_cam[1]),
          Rational(v.exact_cam[2])};
}

}  // namespace rangebrep::testing

#endif  // RANGEBREP_TESTS_EXACT_FIXTURE_H_
