// Reconstructs a roof (two planes meeting along a ridge) drawn in memory,
// with only the installed headers, and prints the B-rep's counts.
#include <cstdio>

#include "rangebrep/point_grid.h"
#include "rangebrep/reconstruction.h"

int main() {
  const int size = 96;
  rangebrep::Camera camera;
  camera.width = camera.height = size;
  camera.cx = camera.cy = (size - 1) / 2.0;
  camera.pixel_size = 1.0;
  rangebrep::RangeImage image;
  image.width = image.height = size;
  image.raw.resize(size * size);
  image.valid.assign(size * size, 1);
  image.raw_step = 0.0;  // floating-point samples
  for (int v = 0; v < size; ++v) {
    for (int u = 0; u < size; ++u) {
      image.raw[v * size + u] = 500.0 + 0.6 * (u < size / 2 ? u : size - u);
    }
  }
  const rangebrep::PointGrid grid = rangebrep::MakePointGrid(image, camera);
  const rangebrep::BRep& brep = rangebrep::Reconstruct(grid).exact.brep;
  std::printf("faces %zu edges %zu vertices %zu\n", brep.faces.size(),
              brep.edges.size(), brep.vertices.size());
  return brep.faces.size() == 2 ? 0 : 1;
}
