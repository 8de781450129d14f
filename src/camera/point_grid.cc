#include "rangebrep/point_grid.h"

#include <algorithm>
#include <string>

#include "rangebrep/errors.h"

namespace rangebrep {

int PointGrid::CountValid() const {
  return static_cast<int>(std::count(valid.begin(), valid.end(), 1));
}

PointGrid::DepthRange PointGrid::Depths() const {
  DepthRange range;
  bool any = false;
  for (size_t i = 0; i < point_cam.size(); ++i) {
    if (!valid[i]) continue;
    const double z = point_cam[i].z();
    range.nearest = any ? std::min(range.nearest, z) : z;
    range.deepest = any ? std::max(range.deepest, z) : z;
    any = true;
  }
  return range;
}

double PointGrid::DeepestZ() const { return Depths().deepest; }

PointGrid MakePointGrid(const RangeImage& image, const Camera& camera) {
  if (image.width != camera.width || image.height != camera.height) {
    throw InputError("", "image is " + std::to_string(image.width) + "x" +
                             std::to_string(image.height) +
                             " but its camera is " +
                             std::to_string(camera.width) + "x" +
                             std::to_string(camera.height));
  }
  PointGrid grid;
  grid.camera = camera;
  grid.width = image.width;
  grid.height = image.height;
  grid.depth_step = image.raw_step * camera.depth_scale;
  const size_t n = static_cast<size_t>(image.width) * image.height;
  grid.point_cam.assign(n, Eigen::Vector3d::Zero());
  grid.valid.assign(n, 0);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const int i = image.Index(u, v);
      if (!image.Usable(i)) continue;
      const double depth = camera.DepthFromRaw(image.raw[i]);
      if (!(depth > 0.0)) continue;  // also rejects NaN
      grid.point_cam[i] = camera.Backproject(Eigen::Vector2d(u, v), depth);
      grid.valid[i] = 1;
    }
  }
  return grid;
}

}  // namespace rangebrep
