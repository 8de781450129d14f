// One view's occupied-or-hidden solid (issue 5): each object's visible
// faces swept along the camera's rays to a far bound, clipped by the
// support plane, all objects united. Exact throughout: the B-rep's exact
// vertices, their exact images on the far plane, exact Nef booleans.
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <gmpxx.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <stdexcept>

#include "geom/cgal_lock.h"
#include "geom/exact_geometry.h"
#include "rangebrep/solid.h"
#include "solid/nef_solid.h"
#include "solid/unexplained.h"

namespace rangebrep {
namespace {

using solid::FT;
using solid::Kernel;
using solid::NefSolid;
using solid::Point3;
using solid::Soup;
using Mesh = CGAL::Surface_mesh<Point3>;
namespace PMP = CGAL::Polygon_mesh_processing;

// The sweep of a set of front triangles (CCW seen from the sensor, i.e.
// from outside) to the far plane: the triangles, their images on the far
// plane reversed, and a wall (two triangles in the ray plane) on every
// edge that only one of the triangles uses.
class Sweep {
 public:
  Sweep(const std::vector<Point3>& points, const Camera& camera, FT far_z)
      : points_(points), pinhole_(camera.IsPinhole()), far_z_(far_z) {}

  Soup Build(const std::vector<std::array<int, 3>>& triangles) {
    soup_ = Soup();
    near_index_.clear();
    far_index_.clear();
    std::map<std::pair<int, int>, int> uses;  // directed edge -> count
    for (const auto& t : triangles) {
      soup_.polygons.push_back({Near(t[0]), Near(t[1]), Near(t[2])});
      soup_.polygons.push_back({Far(t[2]), Far(t[1]), Far(t[0])});
      for (int k = 0; k < 3; ++k) ++uses[{t[k], t[(k + 1) % 3]}];
    }
    for (const auto& [edge, count] : uses) {
      const auto [a, b] = edge;
      if (uses.count({b, a}) > 0) continue;  // inside the swept surface
      // The triangle runs a -> b, so the wall runs b -> a on its side.
      soup_.polygons.push_back({Near(b), Near(a), Far(a)});
      soup_.polygons.push_back({Near(b), Far(a), Far(b)});
    }
    return soup_;
  }

 private:
  std::size_t Near(int v) { return Index(v, &near_index_, points_[v]); }
  std::size_t Far(int v) {
    const Point3& p = points_[v];
    if (far_index_.count(v) == 0) {
      // Along the ray through p: the pinhole's rays pass the origin.
      const Point3 q = pinhole_ ? Point3(p.x() * far_z_ / p.z(),
                                         p.y() * far_z_ / p.z(), far_z_)
                                : Point3(p.x(), p.y(), far_z_);
      return Index(v, &far_index_, q);
    }
    return far_index_[v];
  }
  std::size_t Index(int v, std::map<int, std::size_t>* index, const Point3& p) {
    auto [it, added] = index->emplace(v, soup_.points.size());
    if (added) soup_.points.push_back(p);
    return it->second;
  }

  const std::vector<Point3>& points_;
  bool pinhole_;
  FT far_z_;
  Soup soup_;
  std::map<int, std::size_t> near_index_, far_index_;
};

// Whether a soup bounds a solid as it is: manifold, consistently oriented,
// closed and free of self-intersections (walls of an object that hides
// part of itself overlap, and then it is not).
bool IsClosedSolid(const Soup& soup) {
  if (!PMP::is_polygon_soup_a_polygon_mesh(soup.polygons)) return false;
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(soup.points, soup.polygons, mesh);
  return CGAL::is_closed(mesh) && !PMP::does_self_intersect(mesh);
}

// The part of the axis-aligned box [lo, hi] on the positive side of the
// plane (a point of it, p0, and its normal n), as a closed soup: the convex
// hull of the box corners on that side and the plane's cuts of the box
// edges.
Soup BoxAbovePlane(const Point3& lo, const Point3& hi, const Point3& p0,
                   const Kernel::Vector_3& n) {
  std::array<Point3, 8> corner;
  for (int k = 0; k < 8; ++k) {
    corner[k] = Point3(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                       k & 4 ? hi.z() : lo.z());
  }
  std::vector<Point3> points;
  std::array<FT, 8> side;
  for (int k = 0; k < 8; ++k) {
    side[k] = (corner[k] - p0) * n;
    if (side[k] >= 0) points.push_back(corner[k]);
  }
  for (int a = 0; a < 8; ++a) {
    for (int bit : {1, 2, 4}) {
      const int b = a | bit;
      if (b == a) continue;
      if ((side[a] > 0 && side[b] < 0) || (side[a] < 0 && side[b] > 0)) {
        points.push_back(corner[a] + (corner[b] - corner[a]) *
                                         (side[a] / (side[a] - side[b])));
      }
    }
  }
  Soup soup;
  Mesh hull;
  CGAL::convex_hull_3(points.begin(), points.end(), hull);
  if (hull.number_of_faces() == 0) return soup;  // flat or empty
  std::map<Mesh::Vertex_index, std::size_t> index;
  for (const Mesh::Vertex_index v : hull.vertices()) {
    index[v] = soup.points.size();
    soup.points.push_back(hull.point(v));
  }
  for (const Mesh::Face_index f : hull.faces()) {
    std::vector<std::size_t> loop;
    for (const Mesh::Vertex_index v :
         CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      loop.push_back(index[v]);
    }
    soup.polygons.push_back(loop);
  }
  return soup;
}

// The camera as exact numbers: a point's image, and the point of a plane
// seen at an image point.
struct ExactView {
  bool pinhole;
  FT cx, cy, fx, fy, pixel_size;
  explicit ExactView(const Camera& c)
      : pinhole(c.IsPinhole()),
        cx(c.cx),
        cy(c.cy),
        fx(c.fx),
        fy(c.fy),
        pixel_size(c.pixel_size) {}
  std::array<FT, 2> Image(const Point3& p) const {
    if (pinhole) return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
    return {p.x() / pixel_size + cx, p.y() / pixel_size + cy};
  }
  // False if the ray misses the plane or meets it behind the sensor.
  bool OnPlane(const Kernel::Plane_3& plane, const std::array<FT, 2>& uv,
               Point3* out) const {
    if (pinhole) {
      const FT rx = (uv[0] - cx) / fx, ry = (uv[1] - cy) / fy;
      const FT along = plane.a() * rx + plane.b() * ry + plane.c();
      if (along == 0) return false;
      const FT t = -plane.d() / along;
      if (!(t > 0)) return false;
      *out = Point3(t * rx, t * ry, t);
      return true;
    }
    if (plane.c() == 0) return false;
    const FT x = (uv[0] - cx) * pixel_size, y = (uv[1] - cy) * pixel_size;
    *out =
        Point3(x, y, -(plane.a() * x + plane.b() * y + plane.d()) / plane.c());
    return true;
  }
};

// The strips beyond the swept faces' jump edges, margin_px wide along the
// image axis most across each edge, in the face's plane, each swept to the
// far plane (ViewSolidOptions::jump_margin_px). A strip whose corners are
// not in front of the sensor and before the far plane is left out.
std::vector<Soup> JumpStrips(const BRep& brep,
                             const std::vector<Point3>& points,
                             const SceneObjects& objects, const Camera& camera,
                             double margin_px, const FT& far_z) {
  std::vector<Soup> strips;
  if (margin_px <= 0.0) return strips;
  const ExactView view(camera);
  const FT margin(margin_px);
  for (size_t f = 0; f < brep.faces.size(); ++f) {
    if (objects.object_of_face[f] < 0) continue;
    const BRepFace& face = brep.faces[f];
    const std::vector<int>& outer = face.outer.vertices;
    // The face's exact plane, through three of its corners.
    std::vector<Point3> corners;
    for (int v : outer) corners.push_back(points[v]);
    Kernel::Plane_3 plane;
    if (!solid::LoopPlane(corners, &plane)) continue;
    // The face lies left of its edges where its outer loop turns CCW in
    // (u, v).
    FT area(0);
    for (size_t k = 0; k < outer.size(); ++k) {
      const auto p = view.Image(points[outer[k]]);
      const auto q = view.Image(points[outer[(k + 1) % outer.size()]]);
      area += p[0] * q[1] - q[0] * p[1];
    }
    const int turn = CGAL::sign(area);
    std::vector<const BRepLoop*> loops = {&face.outer};
    for (const BRepLoop& hole : face.holes) loops.push_back(&hole);
    for (const BRepLoop* loop : loops) {
      const size_t n = loop->vertices.size();
      for (size_t k = 0; k < n; ++k) {
        if (brep.edges[loop->edges[k]].kind != EdgeKind::kJump) continue;
        const int a = loop->vertices[k], b = loop->vertices[(k + 1) % n];
        const auto ua = view.Image(points[a]), ub = view.Image(points[b]);
        // Outward: right of the edge for a CCW face.
        const FT out_u = turn * (ub[1] - ua[1]),
                 out_v = -turn * (ub[0] - ua[0]);
        std::array<FT, 2> shift = {FT(0), FT(0)};
        if (CGAL::abs(out_u) >= CGAL::abs(out_v)) {
          shift[0] = out_u > 0 ? margin : -margin;
        } else {
          shift[1] = out_v > 0 ? margin : -margin;
        }
        std::vector<Point3> quad = {points[a], points[b], points[b], points[a]};
        if (!view.OnPlane(plane, {ub[0] + shift[0], ub[1] + shift[1]},
                          &quad[2]) ||
            !view.OnPlane(plane, {ua[0] + shift[0], ua[1] + shift[1]},
                          &quad[3]) ||
            !(quad[2].z() < far_z) || !(quad[3].z() < far_z)) {
          continue;
        }
        // CCW seen from the sensor, like the face.
        const Kernel::Vector_3 to_sensor = camera.IsPinhole()
                                               ? Point3(0, 0, 0) - quad[0]
                                               : Kernel::Vector_3(0, 0, -1);
        std::vector<std::array<int, 3>> tris = {{0, 1, 2}, {0, 2, 3}};
        if (CGAL::cross_product(quad[1] - quad[0], quad[2] - quad[0]) *
                to_sensor <
            0) {
          tris = {{2, 1, 0}, {3, 2, 0}};
        }
        Sweep sweep(quad, camera, far_z);
        strips.push_back(sweep.Build(tris));
      }
    }
  }
  return strips;
}

// The part of the solid on the outer side of the plane through point with
// normal outward: its intersection with the convex part of a box around
// it, a margin beyond, on that side. (Clipping the intersection of several
// views once, by all their planes, gives the same solid but cost twice as
// much: the unclipped solids' intersection reaches far below the floor.)
NefSolid ClipAbovePlane(const NefSolid& solid, const Point3& point,
                        const Kernel::Vector_3& outward) {
  Point3 lo, hi;
  if (!solid.Bounds(&lo, &hi)) return solid;
  const Kernel::Vector_3 margin(1, 1, 1);
  const Soup above = BoxAbovePlane(lo - margin, hi + margin, point, outward);
  return above.polygons.empty()
             ? NefSolid()
             : solid.Intersection(NefSolid::FromClosedSoup(above));
}

}  // namespace

namespace solid {

NefSolid BuildViewNef(const BRep& brep, const Camera& camera, double deepest_z,
                      const ViewSolidOptions& options, ViewSolid* report,
                      const PointGrid* measured) {
  options.Check();
  camera.Check();
  const std::lock_guard<std::recursive_mutex> hold(geom::CgalLock());
  ViewSolid& out = *report;
  out.objects = FindSceneObjects(brep, camera, options);
  std::vector<Point3> points;
  for (const BRepVertex& v : brep.vertices) {
    points.push_back(solid::ExactPoint(v));
  }
  // The front triangles of each object (faces with holes cut by the
  // B-rep's exact constrained triangulation; the mesh's vertices are the
  // B-rep's).
  std::vector<int> face_of_triangle;
  const PolygonMesh triangles = BRepToMesh(brep, &face_of_triangle, true);
  std::vector<std::vector<std::array<int, 3>>> front(out.objects.objects);
  std::vector<bool> swept(points.size(), false);
  for (size_t t = 0; t < triangles.faces.size(); ++t) {
    const int object = out.objects.object_of_face[face_of_triangle[t]];
    if (object < 0) continue;
    const std::vector<int>& tri = triangles.faces[t];
    front[object].push_back({tri[0], tri[1], tri[2]});
    for (int v : tri) swept[v] = true;
  }
  for (int f = 0; f < static_cast<int>(brep.faces.size()); ++f) {
    if (out.objects.object_of_face[f] >= 0) ++out.swept_faces;
  }
  // The front corners of the unexplained patches (exact values of the
  // doubles), each a convex polygon at its front depth.
  std::vector<std::vector<Point3>> patch_fronts;
  std::vector<int> patch_layer;
  if (measured != nullptr && options.sweep_unexplained) {
    const ExactView view(camera);
    for (const UnexplainedPatch& patch : FindUnexplainedPatches(
             brep, *measured, out.objects.support_face, options)) {
      const FT z(patch.front_z);
      std::vector<Point3> front;
      for (const Eigen::Vector2d& uv : patch.hull_uv) {
        const FT x = (FT(uv.x()) - view.cx) *
                     (view.pinhole ? z / view.fx : view.pixel_size);
        const FT y = (FT(uv.y()) - view.cy) *
                     (view.pinhole ? z / view.fy : view.pixel_size);
        front.emplace_back(x, y, z);
      }
      patch_fronts.push_back(std::move(front));
      patch_layer.push_back(patch.layer);
      out.unexplained_pixels += patch.pixels;
    }
  }
  // The far bound.
  double deepest = deepest_z, lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool any = false;
  for (const std::vector<Point3>& front : patch_fronts) {
    for (const Point3& corner : front) {
      const double p[3] = {CGAL::to_double(corner.x()),
                           CGAL::to_double(corner.y()),
                           CGAL::to_double(corner.z())};
      for (int k = 0; k < 3; ++k) {
        lo[k] = any ? std::min(lo[k], p[k]) : p[k];
        hi[k] = any ? std::max(hi[k], p[k]) : p[k];
      }
      any = true;
    }
  }
  for (size_t v = 0; v < points.size(); ++v) {
    if (!swept[v]) continue;
    const Eigen::Vector3d& p = brep.vertices[v].point_cam;
    for (int k = 0; k < 3; ++k) {
      lo[k] = any ? std::min(lo[k], p[k]) : p[k];
      hi[k] = any ? std::max(hi[k], p[k]) : p[k];
    }
    any = true;
    deepest = std::max(deepest, p.z());
  }
  if (!any) return NefSolid();  // nothing but a support plane, or nothing
  const double extent = std::max(
      {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-6 * std::abs(deepest)});
  out.far_z = options.far_z > 0.0 ? options.far_z : deepest + extent;
  const FT far_z(out.far_z);
  for (size_t v = 0; v < points.size(); ++v) {
    if (swept[v] && !(points[v].z() < far_z)) {
      throw std::invalid_argument(
          "the far bound " + std::to_string(out.far_z) +
          " is not beyond every swept vertex (deepest " +
          std::to_string(deepest) + ")");
    }
  }
  // Each object's sweep; where its walls overlap, the union of one prism
  // per face.
  Sweep sweep(points, camera, far_z);
  std::vector<Soup> parts;
  for (int o = 0; o < out.objects.objects; ++o) {
    const Soup whole = sweep.Build(front[o]);
    if (IsClosedSolid(whole)) {
      parts.push_back(whole);
      continue;
    }
    ++out.objects_by_prisms;
    std::map<int, std::vector<std::array<int, 3>>> of_face;
    for (size_t t = 0; t < triangles.faces.size(); ++t) {
      if (out.objects.object_of_face[face_of_triangle[t]] != o) continue;
      const std::vector<int>& tri = triangles.faces[t];
      of_face[face_of_triangle[t]].push_back({tri[0], tri[1], tri[2]});
    }
    for (const auto& [face, tris] : of_face) {
      Soup prism = sweep.Build(tris);
      if (PMP::is_polygon_soup_a_polygon_mesh(prism.polygons)) {
        parts.push_back(std::move(prism));
        continue;
      }
      // A face that touches itself at a corner (a hole meeting its outer
      // loop): one prism per triangle.
      for (const auto& tri : tris) parts.push_back(sweep.Build({tri}));
    }
  }
  for (const Soup& strip : JumpStrips(brep, points, out.objects, camera,
                                      options.jump_margin_px, far_z)) {
    parts.push_back(strip);
    ++out.jump_strips;
  }
  // One soup per layer of patches apart from each other.
  std::map<int, Soup> patch_layers;
  for (size_t p = 0; p < patch_fronts.size(); ++p) {
    const std::vector<Point3>& front = patch_fronts[p];
    if (!(front[0].z() < far_z)) continue;  // a far bound set before it
    // A fan, CCW seen from the sensor like the faces.
    const Kernel::Vector_3 to_sensor = camera.IsPinhole()
                                           ? Point3(0, 0, 0) - front[0]
                                           : Kernel::Vector_3(0, 0, -1);
    const bool reverse =
        CGAL::cross_product(front[1] - front[0], front[2] - front[0]) *
            to_sensor <
        0;
    std::vector<std::array<int, 3>> fan;
    for (int k = 1; k + 1 < static_cast<int>(front.size()); ++k) {
      fan.push_back(reverse ? std::array<int, 3>{k + 1, k, 0}
                            : std::array<int, 3>{0, k, k + 1});
    }
    Sweep patch_sweep(front, camera, far_z);
    const Soup prism = patch_sweep.Build(fan);
    Soup& layer = patch_layers[patch_layer[p]];
    const std::size_t offset = layer.points.size();
    layer.points.insert(layer.points.end(), prism.points.begin(),
                        prism.points.end());
    for (std::vector<std::size_t> polygon : prism.polygons) {
      for (std::size_t& v : polygon) v += offset;
      layer.polygons.push_back(std::move(polygon));
    }
    ++out.unexplained_patches;
  }
  for (auto& [unused, layer] : patch_layers) parts.push_back(std::move(layer));
  NefSolid solid = NefSolid::UnionAll(parts);
  // The support plane closes the objects: keep what is on its outer side.
  if (out.objects.support_face >= 0) {
    // The plane's outward normal from three of its exact vertices, turned
    // to face the sensor.
    std::vector<Point3> corners;
    for (int v : brep.faces[out.objects.support_face].outer.vertices) {
      corners.push_back(points[v]);
    }
    Kernel::Plane_3 plane;
    solid::LoopPlane(corners, &plane);  // a B-rep face is never degenerate
    const Point3& a = corners[0];
    Kernel::Vector_3 n = plane.orthogonal_vector();
    const Kernel::Vector_3 to_sensor =
        camera.IsPinhole() ? Point3(0, 0, 0) - a : Kernel::Vector_3(0, 0, -1);
    if (n * to_sensor < 0) n = -n;
    solid = ClipAbovePlane(solid, a, n);
  }
  return solid;
}

}  // namespace solid

namespace {

ViewSolid ViewSolidOf(const BRep& brep, const Camera& camera, double deepest_z,
                      const ViewSolidOptions& options,
                      const PointGrid* measured) {
  const std::lock_guard<std::recursive_mutex> hold(geom::CgalLock());
  ViewSolid out;
  const NefSolid solid =
      solid::BuildViewNef(brep, camera, deepest_z, options, &out, measured);
  const Soup boundary = solid.Boundary();
  out.mesh = solid::RoundedMesh(boundary);
  out.volume = geom::RoundToNearest(solid::SoupVolume(boundary));
  if (options.keep_nef) out.nef = solid.Text();
  return out;
}

}  // namespace

ViewSolid BuildViewSolid(const BRep& brep, const Camera& camera,
                         double deepest_z, const ViewSolidOptions& options) {
  return ViewSolidOf(brep, camera, deepest_z, options, nullptr);
}

ViewSolid BuildViewSolid(const BRep& brep, const PointGrid& measured,
                         const ViewSolidOptions& options) {
  return ViewSolidOf(brep, measured.camera, measured.DeepestZ(), options,
                     &measured);
}

}  // namespace rangebrep
