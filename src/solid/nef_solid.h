// Internal to src/solid/: exact solids as CGAL Nef polyhedra behind a small
// interface, so that only nef_solid.cc instantiates Nef_polyhedron_3 (about
// 100 s and 2 GB to compile). Includes CGAL's Epeck: solid/ .cc files only.
#ifndef RANGEBREP_SOLID_NEF_SOLID_H_
#define RANGEBREP_SOLID_NEF_SOLID_H_

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "rangebrep/mesh.h"
#include "rangebrep/solid.h"

namespace rangebrep::solid {

using Kernel = CGAL::Epeck;
using FT = Kernel::FT;
using Point3 = Kernel::Point_3;

// Polygons as loops of point indices, CCW seen from outside; each planar.
struct Soup {
  std::vector<Point3> points;
  std::vector<std::vector<std::size_t>> polygons;
};

// A regularised closed point set, exact. Copies share their data (Nef
// polyhedra are reference counted).
class NefSolid {
 public:
  NefSolid();  // empty
  // The solid a closed, outward soup bounds (planar polygons): surfaces
  // touching at a point are split there; a small soup of triangles (64 at
  // most) that touches itself along an edge is built by the parity of
  // tetrahedra. Throws std::invalid_argument for a surface that bounds no
  // solid, or one that touches itself and is larger.
  static NefSolid FromClosedSoup(const Soup& soup);
  // The union of closed soups, in a balanced tree of unions (each boolean
  // costs with the size of its operands).
  static NefSolid UnionAll(const std::vector<Soup>& soups);
  NefSolid Union(const NefSolid& other) const;
  NefSolid Intersection(const NefSolid& other) const;
  NefSolid Difference(const NefSolid& other) const;
  bool IsEmpty() const;
  // The axis-aligned box of its vertices; false if it has none.
  bool Bounds(Point3* lo, Point3* hi) const;
  // The image under X' = R X + t (R row-major, exact values of the
  // doubles): any invertible affine map keeps planes planes, exactly.
  NefSolid Transformed(const std::array<double, 9>& rotation,
                       const std::array<double, 3>& translation) const;
  FT Volume() const;
  // Whether each point lies in the solid (or on its boundary), exactly.
  std::vector<bool> Contains(const std::vector<Point3>& points) const;
  // The boundary: per bounded volume, its outer shell, outward; facets with
  // holes triangulated (CGAL's convert_nef_polyhedron_to_polygon_soup).
  Soup Boundary() const;
  std::string Text() const;  // CGAL's Nef_polyhedron_3 format, exact

  struct Impl;  // defined in nef_solid.cc only

 private:
  std::shared_ptr<const Impl> impl_;
};

// BuildViewSolid's exact solid (ViewSolid's other fields in report);
// measured may be null (no unexplained pixels swept).
NefSolid BuildViewNef(const BRep& brep, const Camera& camera, double deepest_z,
                      const ViewSolidOptions& options, ViewSolid* report,
                      const PointGrid* measured = nullptr);

// The plane through a planar loop's first corner and the first two after it
// that are not collinear with it (oriented as the loop turns); false if all
// corners are collinear.
bool LoopPlane(const std::vector<Point3>& corners, Kernel::Plane_3* plane);

// The exact value of a rational "p/q" or "p" (as the B-rep writes them),
// and a B-rep vertex's exact point.
FT RationalFromString(const std::string& text);
Point3 ExactPoint(const BRepVertex& vertex);

// The volume a closed, outward soup bounds (exact; planar polygons, each a
// simple loop): cheaper than NefSolid::Volume on a boundary at hand.
FT SoupVolume(const Soup& soup);

// The soup with every point rounded once to the nearest double.
PolygonMesh RoundedMesh(const Soup& soup);

// The exact value of a double mesh's vertices and its faces triangulated
// (a rounded mesh's polygons are planar only to within rounding; faces may
// have holes bridged in: TrianglesOfLoop), as a soup.
Soup TriangleSoup(const PolygonMesh& mesh);

}  // namespace rangebrep::solid

#endif  // RANGEBREP_SOLID_NEF_SOLID_H_
