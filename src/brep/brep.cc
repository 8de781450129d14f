// The B-rep's writers: a polygon mesh (OFF, PLY) and the JSON B-rep.
#include "rangebrep/brep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace rangebrep {
namespace {

using json = nlohmann::ordered_json;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a, ac = c - a;
  return ab.x() * ac.y() - ab.y() * ac.x();
}

// Whether segments pq and rs cross at a point inside both (touching at a
// shared end point does not count).
bool ProperlyCross(const Eigen::Vector2d& p, const Eigen::Vector2d& q,
                   const Eigen::Vector2d& r, const Eigen::Vector2d& s) {
  const double d1 = Cross(p, q, r), d2 = Cross(p, q, s);
  const double d3 = Cross(r, s, p), d4 = Cross(r, s, q);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) &&
         ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// The outer loop with each hole joined to it by a bridge edge walked both
// ways (a keyhole): the image points of the loops choose a bridge that
// crosses no loop edge. Holes are taken rightmost first.
std::vector<int> Keyhole(const BRep& brep, const BRepFace& face) {
  std::vector<int> polygon = face.outer.vertices;
  std::vector<const BRepLoop*> holes;
  for (const BRepLoop& hole : face.holes) holes.push_back(&hole);
  auto uv = [&](int v) { return brep.vertices[v].uv; };
  auto max_u = [&](const BRepLoop* loop) {
    double best = -HUGE_VAL;
    for (int v : loop->vertices) best = std::max(best, uv(v).x());
    return best;
  };
  std::sort(holes.begin(), holes.end(),
            [&](auto a, auto b) { return max_u(a) > max_u(b); });
  for (size_t h = 0; h < holes.size(); ++h) {
    const std::vector<int>& hole = holes[h]->vertices;
    int best_hole = -1, best_outer = -1;
    double best_distance = HUGE_VAL;
    for (size_t i = 0; i < hole.size(); ++i) {
      for (size_t o = 0; o < polygon.size(); ++o) {
        const double distance = (uv(hole[i]) - uv(polygon[o])).squaredNorm();
        if (distance >= best_distance) continue;
        bool clear = true;
        auto check = [&](const std::vector<int>& loop) {
          for (size_t k = 0; k < loop.size() && clear; ++k) {
            clear = !ProperlyCross(uv(hole[i]), uv(polygon[o]), uv(loop[k]),
                                   uv(loop[(k + 1) % loop.size()]));
          }
        };
        check(polygon);
        for (size_t other = h; other < holes.size(); ++other) {
          check(holes[other]->vertices);
        }
        if (!clear) continue;
        best_distance = distance;
        best_hole = static_cast<int>(i);
        best_outer = static_cast<int>(o);
      }
    }
    if (best_hole < 0) continue;  // cannot happen for a valid face
    std::vector<int> joined(polygon.begin(), polygon.begin() + best_outer + 1);
    for (size_t k = 0; k <= hole.size(); ++k) {
      joined.push_back(hole[(best_hole + k) % hole.size()]);
    }
    joined.insert(joined.end(), polygon.begin() + best_outer, polygon.end());
    polygon = std::move(joined);
  }
  return polygon;
}

json LoopJson(const BRepLoop& loop) {
  return json{{"vertices", loop.vertices}, {"edges", loop.edges}};
}

}  // namespace

const char* EdgeKindName(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::kConvexRoof:
      return "convex";
    case EdgeKind::kConcaveRoof:
      return "concave";
    case EdgeKind::kJump:
      return "jump";
    case EdgeKind::kBorder:
      return "border";
  }
  return "?";
}

PolygonMesh BRepToMesh(const BRep& brep) {
  PolygonMesh mesh;
  for (const BRepVertex& v : brep.vertices)
    mesh.vertices.push_back(v.point_cam);
  for (const BRepFace& face : brep.faces) {
    mesh.faces.push_back(face.holes.empty() ? face.outer.vertices
                                            : Keyhole(brep, face));
  }
  return mesh;
}

std::string BRepToPly(const BRep& brep) {
  const PolygonMesh mesh = BRepToMesh(brep);
  std::string out =
      "ply\nformat ascii 1.0\ncomment rangebrep B-rep, camera frame\n"
      "element vertex " +
      std::to_string(mesh.vertices.size()) +
      "\nproperty double x\nproperty double y\nproperty double z\n"
      "element face " +
      std::to_string(mesh.faces.size()) +
      "\nproperty list int int vertex_indices\nproperty double nx\n"
      "property double ny\nproperty double nz\nproperty double d\n"
      "property int region\nproperty int pixels\nelement edge " +
      std::to_string(brep.edges.size()) +
      "\nproperty int vertex1\nproperty int vertex2\nproperty uchar kind\n"
      "property int face_left\nproperty int face_right\nend_header\n";
  char buffer[128];
  for (const Eigen::Vector3d& p : mesh.vertices) {
    std::snprintf(buffer, sizeof buffer, "%.17g %.17g %.17g\n", p.x(), p.y(),
                  p.z());
    out += buffer;
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    out += std::to_string(mesh.faces[f].size());
    for (int v : mesh.faces[f]) out += " " + std::to_string(v);
    const BRepFace& face = brep.faces[f];
    std::snprintf(buffer, sizeof buffer, " %.17g %.17g %.17g %.17g %d %d\n",
                  face.normal_cam.x(), face.normal_cam.y(), face.normal_cam.z(),
                  face.d, face.region_label, face.pixel_count);
    out += buffer;
  }
  for (const BRepEdge& e : brep.edges) {
    std::snprintf(buffer, sizeof buffer, "%d %d %d %d %d\n", e.v0, e.v1,
                  static_cast<int>(e.kind), e.face_left, e.face_right);
    out += buffer;
  }
  return out;
}

std::string BRepToJson(const BRep& brep, int indent) {
  json vertices = json::array();
  for (const BRepVertex& v : brep.vertices) {
    vertices.push_back(
        {{"xyz", {v.point_cam.x(), v.point_cam.y(), v.point_cam.z()}},
         {"exact", v.exact_cam},
         {"uv", {v.uv.x(), v.uv.y()}}});
  }
  json faces = json::array();
  for (const BRepFace& f : brep.faces) {
    json holes = json::array();
    for (const BRepLoop& hole : f.holes) holes.push_back(LoopJson(hole));
    faces.push_back(
        {{"plane", {f.normal_cam.x(), f.normal_cam.y(), f.normal_cam.z(), f.d}},
         {"region", f.region_label},
         {"pixels", f.pixel_count},
         {"outer", LoopJson(f.outer)},
         {"holes", holes}});
  }
  json edges = json::array();
  for (const BRepEdge& e : brep.edges) {
    edges.push_back({{"vertices", {e.v0, e.v1}},
                     {"kind", EdgeKindName(e.kind)},
                     {"face_left", e.face_left},
                     {"face_right", e.face_right}});
  }
  const json out{{"frame", "camera"},
                 {"vertices", vertices},
                 {"faces", faces},
                 {"edges", edges}};
  return out.dump(indent) + "\n";
}

}  // namespace rangebrep
