// The B-rep's writers: a polygon mesh (OFF, PLY) and the JSON B-rep.
#include "rangebrep/brep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "rangebrep/render.h"

namespace rangebrep {
namespace {

using json = nlohmann::ordered_json;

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

std::string BRepToPly(const BRep& brep, const PolygonMesh& mesh,
                      const std::vector<int>& face_of) {
  std::string out =
      "ply\nformat ascii 1.0\ncomment rangebrep B-rep, camera frame\n"
      "element vertex " +
      std::to_string(mesh.vertices.size()) +
      "\nproperty double x\nproperty double y\nproperty double z\n"
      "element face " +
      std::to_string(mesh.faces.size()) +
      "\nproperty list int int vertex_indices\nproperty double nx\n"
      "property double ny\nproperty double nz\nproperty double d\n"
      "property int face\nproperty int region\nproperty int pixels\n"
      "element edge " +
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
    const BRepFace& face = brep.faces[face_of[f]];
    std::snprintf(buffer, sizeof buffer, " %.17g %.17g %.17g %.17g %d %d %d\n",
                  face.normal_cam.x(), face.normal_cam.y(), face.normal_cam.z(),
                  face.d, face_of[f], face.region_label, face.pixel_count);
    out += buffer;
  }
  for (const BRepEdge& e : brep.edges) {
    std::snprintf(buffer, sizeof buffer, "%d %d %d %d %d\n", e.v0, e.v1,
                  static_cast<int>(e.kind), e.face_left, e.face_right);
    out += buffer;
  }
  return out;
}

std::string BRepToThesisTable(const BRep& brep) {
  std::string out = std::to_string(brep.faces.size()) + " surfaces\n";
  char buffer[128];
  auto loop_text = [&](const BRepLoop& loop) {
    std::string text;
    for (size_t k = 0; k < loop.vertices.size(); ++k) {
      const Eigen::Vector3d& p = brep.vertices[loop.vertices[k]].point_cam;
      std::snprintf(buffer, sizeof buffer, "%s(%.3f %.3f %.3f)",
                    k == 0 ? "" : (k % 4 == 0 ? "\n" : " "), p.x(), p.y(),
                    p.z());
      text += buffer;
    }
    return text + "\n";
  };
  for (size_t f = 0; f < brep.faces.size(); ++f) {
    const BRepFace& face = brep.faces[f];
    out += "\non surface " + std::to_string(f) + ", there are altogether " +
           std::to_string(face.outer.vertices.size()) + " vertices.\n";
    out += "in counter-clockwise order they are:\n" + loop_text(face.outer);
    for (size_t h = 0; h < face.holes.size(); ++h) {
      out += "hole " + std::to_string(h) + " of surface " + std::to_string(f) +
             ", " + std::to_string(face.holes[h].vertices.size()) +
             " vertices in clockwise order:\n" + loop_text(face.holes[h]);
    }
  }
  return out;
}

std::vector<int> RenderBRepLabels(const BRep& brep, const Camera& camera) {
  std::vector<RenderFace> faces;
  for (const BRepFace& face : brep.faces) {
    RenderFace render;
    std::vector<const BRepLoop*> loops = {&face.outer};
    for (const BRepLoop& hole : face.holes) loops.push_back(&hole);
    for (const BRepLoop* loop : loops) {
      std::vector<Eigen::Vector3d> points;
      for (int v : loop->vertices) points.push_back(brep.vertices[v].point_cam);
      render.loops.push_back(std::move(points));
    }
    faces.push_back(std::move(render));
  }
  const RenderResult rendered = RenderFaces(faces, camera);
  std::vector<int> labels(rendered.face.size());
  for (size_t i = 0; i < labels.size(); ++i) labels[i] = rendered.face[i] + 1;
  return labels;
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
