// Point grids made by hand for the tests of the stages that read them.
#ifndef RANGEBREP_TESTS_GRID_FIXTURE_H_
#define RANGEBREP_TESTS_GRID_FIXTURE_H_

#include <cmath>
#include <functional>

#include "rangebrep/point_grid.h"

namespace rangebrep::testing {

// An orthographic camera with the principal point at the image centre.
inline Camera OrthoCamera(int w, int h, double pixel_size = 1.0,
                          double depth_scale = 1.0) {
  Camera c;
  c.width = w;
  c.height = h;
  c.cx = (w - 1) / 2.0;
  c.cy = (h - 1) / 2.0;
  c.pixel_size = pixel_size;
  c.depth_scale = depth_scale;
  return c;
}

// A pinhole camera with focal length f pixels, centred likewise.
inline Camera PinholeCamera(int w, int h, double f = 100.0) {
  Camera c;
  c.model = CameraModel::kPinhole;
  c.width = w;
  c.height = h;
  c.cx = (w - 1) / 2.0;
  c.cy = (h - 1) / 2.0;
  c.fx = c.fy = f;
  return c;
}

// A grid whose depth at pixel (u, v) is depth(u, v); NaN = no data. Its
// depth step is the camera's depth_scale, as if read from integer samples.
inline PointGrid Grid(const Camera& camera,
                      const std::function<double(int, int)>& depth) {
  PointGrid g;
  g.camera = camera;
  g.width = camera.width;
  g.height = camera.height;
  g.depth_step = camera.depth_scale;
  g.point_cam.resize(g.width * g.height);
  g.valid.assign(g.width * g.height, 0);
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      const double z = depth(u, v);
      if (!std::isfinite(z)) continue;
      g.point_cam[g.Index(u, v)] = camera.Backproject({u, v}, z);
      g.valid[g.Index(u, v)] = 1;
    }
  }
  return g;
}

}  // namespace rangebrep::testing

#endif  // RANGEBREP_TESTS_GRID_FIXTURE_H_
