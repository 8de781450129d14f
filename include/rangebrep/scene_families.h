// Families of generated scenes for sweeps of the segmentation and the B-rep
// over data the project has not tuned on: objects with a shallow crease at
// a chosen angle and face size (a gabled house, a hipped roof, a chamfered
// block), and random scenes of every kind of object a scene file can hold.
// Each is a scene file's text (synth.h), so that any case can be written
// out and run again with `rangebrep synth`.
#ifndef RANGEBREP_SCENE_FAMILIES_H_
#define RANGEBREP_SCENE_FAMILIES_H_

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "rangebrep/synth.h"

namespace rangebrep {

// The two cameras and noise models of the bundled scenes (data/): an
// orthographic 256 x 256 view (larger when a large face needs it) with
// Gaussian noise of a quarter pixel footprint, depth quantised to a twelfth
// of a footprint; and a 640 x 480 pinhole at 640 units with Kinect-like
// noise (sigma = 1.43e-6 Z^2), whole-unit quantisation, dropped and mixed
// pixels.
enum class SweepCamera { kOrthographic, kPinhole };
const char* SweepCameraName(SweepCamera camera);  // "orthographic", "pinhole"

enum class CreaseShape {
  kHouse,    // a block with a gabled roof: two roof faces meet at the ridge
  kHipRoof,  // a square block with a four-face pyramid roof
  kChamfer,  // a block with its top's front half cut down at the angle
};
const char* CreaseShapeName(CreaseShape shape);  // "house", "hip", "chamfer"

struct CreaseSceneSpec {
  CreaseShape shape = CreaseShape::kHouse;
  // The angle between the normals of the faces that meet at the crease
  // (0 = one plane): for a house the two roof faces, for a hipped roof two
  // neighbouring roof faces, for a chamfer the top and the chamfer.
  double crease_deg = 5.0;
  // About how many pixels each creased face covers in the image.
  double face_pixels = 2000.0;
  SweepCamera camera = SweepCamera::kOrthographic;
  uint64_t seed = 0;   // the noise, and a few degrees of view azimuth
  void Check() const;  // throws std::invalid_argument
};

// The scene on a floor slab, seen from 55 degrees above it.
std::string CreaseSceneJson(const CreaseSceneSpec& spec);

struct RandomSceneSpec {
  uint64_t seed = 0;  // everything: objects, sizes, poses, view, noise
  SweepCamera camera = SweepCamera::kOrthographic;
  void Check() const;  // throws std::invalid_argument
};

// One to four objects on a floor slab, each of a random kind: a box (or a
// box on a box), a convex prism, an L, T or U prism, stairs, a frame (an
// extrusion with a hole), or the convex hull of 8 to 24 random points;
// random sizes, turns and view; one of the camera's noise models of data/
// (orthographic: 0.25 or 0.67 footprints; pinhole: Kinect-like, with or
// without dropped and mixed pixels).
std::string RandomSceneJson(const RandomSceneSpec& spec);

// For each true face label a rendering shows (result.face_labels): the
// smallest angle, in degrees, between its outward normal and that of a
// face sharing an edge with it in its polyhedron (90 for a box's faces):
// how shallow the face's shallowest crease is.
std::map<int, double> FaceCreaseAngles(const SynthResult& result);

}  // namespace rangebrep

#endif  // RANGEBREP_SCENE_FAMILIES_H_
