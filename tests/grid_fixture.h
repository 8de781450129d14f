// Point grids made by hand for the tests of the stages that read them.
#ifndef RANGEBREP_TESTS_GRID_FIXTURE_H_
#define RANGEBREP_TESTS_GRID_FIXTURE_H_

#include <cmath>
#include <functional>

#include "rangebrep/point_grid.h"

namespace rangebrep::testing {

// A grid whose depth at pixel (u, v) is depth(u, v); NaN = no data.
inline PointGrid Grid(const Camera& camera,
                      const std::function<double(int, int)>& depth) {
  PointGrid g;
  g.camera = camera;
  g.width = camera.width;
  g.height = camera.height;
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
