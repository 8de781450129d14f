// Several posed views fused into one closed solid (issue 5): each view's
// occupied-or-hidden solid, moved into the world frame by its pose (an
// exact affine map of the exact solid), intersected over all views. Every
// view's solid contains the object, so their intersection does, and each
// view carves away what it saw to be empty.
#include "rangebrep/fuse.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "geom/cgal_lock.h"
#include "geom/exact_geometry.h"
#include "solid/face_loops.h"
#include "solid/face_merge.h"
#include "solid/nef_solid.h"
#include "solid/view_agreement.h"

namespace rangebrep {
namespace {

using solid::FT;
using solid::Kernel;
using solid::NefSolid;
using solid::Point3;
using Plane3 = Kernel::Plane_3;

// The world planes of a view's faces: its swept faces (seen) and its
// support plane.
struct ViewPlanes {
  std::vector<Plane3> seen;
  std::vector<Plane3> support;
};

ViewPlanes WorldPlanes(const BRep& brep, const SceneObjects& objects,
                       const PosedView& pose) {
  const Kernel::Aff_transformation_3 to_world(
      pose.rotation(0, 0), pose.rotation(0, 1), pose.rotation(0, 2),
      pose.translation.x(), pose.rotation(1, 0), pose.rotation(1, 1),
      pose.rotation(1, 2), pose.translation.y(), pose.rotation(2, 0),
      pose.rotation(2, 1), pose.rotation(2, 2), pose.translation.z());
  ViewPlanes out;
  for (size_t f = 0; f < brep.faces.size(); ++f) {
    std::vector<Point3> corners;
    for (int v : brep.faces[f].outer.vertices) {
      corners.push_back(to_world(solid::ExactPoint(brep.vertices[v])));
    }
    Plane3 plane;
    if (!solid::LoopPlane(corners, &plane)) continue;
    if (static_cast<int>(f) == objects.support_face) {
      out.support.push_back(plane);
    } else if (objects.object_of_face[f] >= 0) {
      out.seen.push_back(plane);
    }
  }
  return out;
}

bool OnAnyPlane(const std::vector<Plane3>& planes,
                const std::vector<Point3>& points) {
  for (const Plane3& plane : planes) {
    bool on = true;
    for (const Point3& p : points) on = on && plane.has_on(p);
    if (on) return true;
  }
  return false;
}

// The views whose measured planes a polygon lies on: a face of its B-rep
// (seen) or its support plane.
struct Measured {
  std::vector<int> seen_by;
  std::vector<int> support_of;
};

Measured MeasuredBy(const std::vector<ViewPlanes>& planes,
                    const solid::Soup& soup,
                    const std::vector<std::size_t>& polygon) {
  std::vector<Point3> corners;
  for (std::size_t v : polygon) corners.push_back(soup.points[v]);
  Measured out;
  for (size_t k = 0; k < planes.size(); ++k) {
    if (OnAnyPlane(planes[k].seen, corners)) {
      out.seen_by.push_back(static_cast<int>(k));
    }
    if (OnAnyPlane(planes[k].support, corners)) {
      out.support_of.push_back(static_cast<int>(k));
    }
  }
  return out;
}

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

void FuseOptions::Check() const {
  reconstruction.Check();
  solid.Check();
  if (!(disagreement_sigmas > 0.0)) {
    throw std::invalid_argument(
        "fuse options: disagreement_sigmas must be > 0");
  }
  if (!(merge_max_angle_deg >= 0.0 && merge_max_angle_deg < 90.0)) {
    throw std::invalid_argument(
        "fuse options: merge_max_angle_deg must be in [0, 90)");
  }
}

PolygonMesh FusedSolid::Mesh() const {
  PolygonMesh mesh;
  mesh.vertices = vertices;
  mesh.faces = polygons;
  return mesh;
}

FusedSolid Fuse(const std::vector<PosedView>& views,
                const FuseOptions& options) {
  options.Check();
  std::vector<ReconstructedView> reconstructed;
  for (const PosedView& view : views) {
    const auto start = std::chrono::steady_clock::now();
    const DepthInput input = ReadDepthInput(view.depth_path);
    const PointGrid grid = MakePointGrid(input.image, input.camera);
    ReconstructedView out;
    out.brep = Reconstruct(grid, options.reconstruction).exact.brep;
    out.camera = grid.camera;
    out.deepest_z = grid.DeepestZ();
    out.measured = grid;
    out.pose = view;
    out.pose.depth_path = input.depth_path;
    out.milliseconds = MsSince(start);
    reconstructed.push_back(std::move(out));
  }
  return FuseReconstructed(reconstructed, options);
}

FusedSolid FuseReconstructed(const std::vector<ReconstructedView>& views,
                             const FuseOptions& fuse_options) {
  fuse_options.Check();
  const ViewSolidOptions& options = fuse_options.solid;
  if (views.empty()) throw std::invalid_argument("fuse: no views");
  FusedSolid out;
  // Which views agree on the planes they share.
  std::vector<const BRep*> breps;
  std::vector<PosedView> poses;
  for (const ReconstructedView& view : views) {
    breps.push_back(&view.brep);
    poses.push_back(view.pose);
  }
  solid::AgreementOptions agreement;
  agreement.disagreement_sigmas = fuse_options.disagreement_sigmas;
  const std::vector<solid::WorldFace> world_faces =
      solid::WorldFaces(breps, poses);
  const std::vector<solid::ViewAgreement> agree = solid::JudgeAgreement(
      world_faces, static_cast<int>(views.size()), agreement);
  // Of the views used: faces of their objects, and their support faces.
  std::vector<solid::WorldFace> object_faces, support_faces;
  std::vector<NefSolid> solids;
  std::vector<ViewPlanes> planes;
  for (size_t v = 0; v < views.size(); ++v) {
    const ReconstructedView& view = views[v];
    FusedView summary;
    summary.depth_path = view.pose.depth_path;
    summary.faces = static_cast<int>(view.brep.faces.size());
    summary.shared_faces = agree[v].shared_faces;
    summary.offset_sigmas = agree[v].offset_sigmas;
    summary.disagrees = agree[v].disagrees;
    summary.used = !agree[v].disagrees || fuse_options.keep_disagreeing;
    if (!summary.used) {
      planes.emplace_back();
      out.views.push_back(summary);
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    const std::lock_guard<std::recursive_mutex> hold(geom::CgalLock());
    ViewSolid report;
    const NefSolid solid = solid::BuildViewNef(
        view.brep, view.camera, view.deepest_z, options, &report,
        view.measured.width > 0 ? &view.measured : nullptr);
    const Eigen::Matrix3d& r = view.pose.rotation;
    const Eigen::Vector3d& t = view.pose.translation;
    solids.push_back(
        solid.Transformed({r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2),
                           r(2, 0), r(2, 1), r(2, 2)},
                          {t.x(), t.y(), t.z()}));
    planes.push_back(WorldPlanes(view.brep, report.objects, view.pose));
    for (const solid::WorldFace& face : world_faces) {
      if (face.view != static_cast<int>(v)) continue;
      if (face.face == report.objects.support_face) {
        support_faces.push_back(face);
      } else if (report.objects.object_of_face[face.face] >= 0) {
        object_faces.push_back(face);
      }
    }
    summary.objects = report.objects.objects;
    summary.support = report.objects.support_face >= 0;
    summary.milliseconds = view.milliseconds + MsSince(start);
    out.views.push_back(summary);
  }
  const std::lock_guard<std::recursive_mutex> hold(geom::CgalLock());
  const auto start = std::chrono::steady_clock::now();
  // Intersected in a balanced tree: each boolean costs with the size of its
  // operands.
  while (solids.size() > 1) {
    std::vector<NefSolid> next;
    for (size_t k = 0; k + 1 < solids.size(); k += 2) {
      next.push_back(solids[k].Intersection(solids[k + 1]));
    }
    if (solids.size() % 2 == 1) next.push_back(solids.back());
    solids = std::move(next);
  }
  const NefSolid& intersection = solids[0];
  const solid::Soup cut = intersection.Boundary();
  std::vector<Measured> cut_by;
  std::vector<bool> cut_measured;
  for (const auto& polygon : cut.polygons) {
    cut_by.push_back(MeasuredBy(planes, cut, polygon));
    cut_measured.push_back(!cut_by.back().seen_by.empty() ||
                           !cut_by.back().support_of.empty());
  }
  NefSolid fused = intersection;
  solid::Soup boundary = cut;
  std::vector<solid::MergedPlane> merged;
  if (fuse_options.merge_faces) {
    solid::FaceMergeOptions merge_options;
    merge_options.max_angle_deg = fuse_options.merge_max_angle_deg;
    // Faces of one plane apart: within three times the views' typical
    // noise (the median over their objects' faces).
    std::vector<double> noise;
    for (const solid::WorldFace& face : object_faces) {
      noise.push_back(face.noise);
    }
    if (!noise.empty()) {
      std::nth_element(noise.begin(), noise.begin() + noise.size() / 2,
                       noise.end());
      merge_options.max_offset = 3.0 * noise[noise.size() / 2];
    }
    solid::FaceMerge merge = solid::MergeFacesOnOnePlane(
        intersection, cut, cut_measured, merge_options);
    fused = merge.solid;
    merged = std::move(merge.planes);
    out.merged_planes = static_cast<int>(merged.size());
    out.unmerged_parts = merge.parts_kept;
    boundary = fused.Boundary();
  }
  out.vertices = solid::RoundedMesh(boundary).vertices;
  for (const Point3& p : boundary.points) {
    out.exact_vertices.push_back({geom::ExactString(p.x()),
                                  geom::ExactString(p.y()),
                                  geom::ExactString(p.z())});
  }
  for (const auto& polygon : boundary.polygons) {
    out.polygons.emplace_back(polygon.begin(), polygon.end());
  }
  std::map<std::pair<int, int>, int> edge_of;
  for (const solid::LoopFace& loops : solid::FacesOfBoundary(boundary)) {
    const int f = static_cast<int>(out.faces.size());
    FusedFace face;
    face.vertices.assign(loops.outer.begin(), loops.outer.end());
    for (const auto& hole : loops.holes) {
      face.holes.emplace_back(hole.begin(), hole.end());
    }
    Measured by = MeasuredBy(planes, boundary, loops.outer);
    std::vector<Point3> corners;
    for (std::size_t v : loops.outer) corners.push_back(boundary.points[v]);
    Plane3 plane;
    if (solid::LoopPlane(corners, &plane)) {
      for (const solid::MergedPlane& m : merged) {
        if (m.plane != plane && m.plane != plane.opposite()) continue;
        // Merged: measured by the views its facets were measured by.
        std::set<int> seen, support;
        for (std::size_t g : m.polygons) {
          seen.insert(cut_by[g].seen_by.begin(), cut_by[g].seen_by.end());
          support.insert(cut_by[g].support_of.begin(),
                         cut_by[g].support_of.end());
        }
        by.seen_by.assign(seen.begin(), seen.end());
        by.support_of.assign(support.begin(), support.end());
        break;
      }
    }
    // Seen: by the views whose planes make it, and by those with a face on
    // it (a merged face's plane is none of the views').
    std::vector<Eigen::Vector3d> xyz;
    for (std::size_t v : loops.outer) xyz.push_back(out.vertices[v]);
    std::set<int> seen(by.seen_by.begin(), by.seen_by.end());
    for (int v : solid::ViewsOnPolygon(object_faces, xyz,
                                       fuse_options.merge_max_angle_deg)) {
      seen.insert(v);
    }
    face.seen_by.assign(seen.begin(), seen.end());
    std::set<int> support(by.support_of.begin(), by.support_of.end());
    for (int v : solid::SupportsUnderPolygon(
             support_faces, xyz, fuse_options.merge_max_angle_deg)) {
      support.insert(v);
    }
    face.support_of.assign(support.begin(), support.end());
    std::vector<const std::vector<int>*> all_loops = {&face.vertices};
    for (const auto& hole : face.holes) all_loops.push_back(&hole);
    for (const std::vector<int>* loop : all_loops) {
      for (size_t k = 0; k < loop->size(); ++k) {
        const int a = (*loop)[k];
        const int b = (*loop)[(k + 1) % loop->size()];
        const auto key = std::minmax(a, b);
        auto [it, added] =
            edge_of.emplace(key, static_cast<int>(out.edges.size()));
        if (added) out.edges.push_back({key.first, key.second, {}, {}});
        FusedEdge& edge = out.edges[it->second];
        (a == edge.v0 ? edge.faces_left : edge.faces_right).push_back(f);
      }
    }
    out.faces.push_back(std::move(face));
  }
  out.volume = geom::RoundToNearest(solid::SoupVolume(boundary));
  if (options.keep_nef) out.nef = fused.Text();
  out.fuse_milliseconds = MsSince(start);
  return out;
}

std::string FusedSolidToJson(const FusedSolid& solid, int indent) {
  using Json = nlohmann::ordered_json;
  Json j;
  j["frame"] = "world";
  j["volume"] = solid.volume;
  j["merged_planes"] = solid.merged_planes;
  j["unmerged_parts"] = solid.unmerged_parts;
  Json vertices = Json::array();
  for (size_t v = 0; v < solid.vertices.size(); ++v) {
    const Eigen::Vector3d& p = solid.vertices[v];
    vertices.push_back(
        {{"xyz", {p.x(), p.y(), p.z()}}, {"exact", solid.exact_vertices[v]}});
  }
  j["vertices"] = std::move(vertices);
  Json faces = Json::array();
  for (const FusedFace& face : solid.faces) {
    faces.push_back({{"loop", face.vertices},
                     {"holes", face.holes},
                     {"seen_by", face.seen_by},
                     {"support_of", face.support_of}});
  }
  j["faces"] = std::move(faces);
  Json edges = Json::array();
  for (const FusedEdge& edge : solid.edges) {
    edges.push_back({{"vertices", {edge.v0, edge.v1}},
                     {"faces_left", edge.faces_left},
                     {"faces_right", edge.faces_right}});
  }
  j["edges"] = std::move(edges);
  Json views = Json::array();
  for (const FusedView& view : solid.views) {
    views.push_back({{"depth", view.depth_path},
                     {"faces", view.faces},
                     {"objects", view.objects},
                     {"support", view.support},
                     {"milliseconds", view.milliseconds},
                     {"shared_faces", view.shared_faces},
                     {"offset_sigmas", view.offset_sigmas},
                     {"disagrees", view.disagrees},
                     {"used", view.used}});
  }
  j["views"] = std::move(views);
  return j.dump(indent) + "\n";
}

}  // namespace rangebrep
