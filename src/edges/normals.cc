// Surface normals per pixel (thesis 3.2.3), both of the thesis's methods.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "rangebrep/edges.h"

namespace rangebrep {
namespace {

// Turns n to face the sensor from point_cam.
Eigen::Vector3d TowardsSensor(const Eigen::Vector3d& n,
                              const Eigen::Vector3d& point_cam,
                              const Camera& camera) {
  const double facing = camera.IsPinhole() ? -n.dot(point_cam) : -n.z();
  return facing < 0.0 ? -n : n;
}

// Summed-area tables of the nine moments of the least-squares fit of
// w = a u + b v + c, over the pixels that may take part.
class MomentTables {
 public:
  static constexpr int kChannels = 9;  // 1 u v uu uv vv w uw vw

  MomentTables(const PointGrid& grid, const std::vector<uint8_t>& usable,
               double u0, double v0, double w_scale)
      : stride_(grid.width + 1),
        sums_(static_cast<size_t>(stride_) * (grid.height + 1) * kChannels,
              0.0) {
    const bool pinhole = grid.camera.IsPinhole();
    for (int v = 0; v < grid.height; ++v) {
      double row[kChannels] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
      for (int u = 0; u < grid.width; ++u) {
        const int i = grid.Index(u, v);
        if (usable[i]) {
          const double z = grid.point_cam[i].z();
          // A plane is linear in the image in Z (orthographic) or 1/Z
          // (pinhole: n.X + d = 0 with X = Z ((u - cx) / fx, ...) ).
          const double w = (pinhole ? 1.0 / z : z) * w_scale;
          const double x = u - u0, y = v - v0;
          const double m[kChannels] = {1,     x, y,     x * x, x * y,
                                       y * y, w, x * w, y * w};
          for (int c = 0; c < kChannels; ++c) row[c] += m[c];
        }
        double* out = At(u + 1, v + 1);
        const double* above = At(u + 1, v);
        for (int c = 0; c < kChannels; ++c) out[c] = above[c] + row[c];
      }
    }
  }

  // Moments of the box [u0, u1] x [v0, v1] (inclusive).
  void Box(int u0, int v0, int u1, int v1, double out[kChannels]) const {
    const double* a = At(u1 + 1, v1 + 1);
    const double* b = At(u0, v1 + 1);
    const double* c = At(u1 + 1, v0);
    const double* d = At(u0, v0);
    for (int k = 0; k < kChannels; ++k) out[k] = a[k] - b[k] - c[k] + d[k];
  }

 private:
  const double* At(int u, int v) const {
    return &sums_[(static_cast<size_t>(v) * stride_ + u) * kChannels];
  }
  double* At(int u, int v) {
    return &sums_[(static_cast<size_t>(v) * stride_ + u) * kChannels];
  }
  int stride_;
  std::vector<double> sums_;
};

// Chebyshev distance from each pixel to the nearest jump pixel (capped):
// a window of radius d - 1 around the pixel holds no jump pixel, and so no
// pixel from the far side of a jump either.
std::vector<int> DistanceToJumps(const JumpEdgeMap& jumps, int cap) {
  const int w = jumps.width, h = jumps.height;
  std::vector<int> d(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < d.size(); ++i) d[i] = jumps.is_jump[i] ? 0 : cap;
  for (int v = 0; v < h; ++v) {  // forward pass: up-left neighbours
    for (int u = 0; u < w; ++u) {
      int& x = d[v * w + u];
      if (u > 0) x = std::min(x, d[v * w + u - 1] + 1);
      if (v > 0) {
        for (int du = -1; du <= 1; ++du) {
          if (u + du >= 0 && u + du < w)
            x = std::min(x, d[(v - 1) * w + u + du] + 1);
        }
      }
    }
  }
  for (int v = h - 1; v >= 0; --v) {  // backward pass: down-right neighbours
    for (int u = w - 1; u >= 0; --u) {
      int& x = d[v * w + u];
      if (u + 1 < w) x = std::min(x, d[v * w + u + 1] + 1);
      if (v + 1 < h) {
        for (int du = -1; du <= 1; ++du) {
          if (u + du >= 0 && u + du < w)
            x = std::min(x, d[(v + 1) * w + u + du] + 1);
        }
      }
    }
  }
  return d;
}

// The image-domain fit's scale: w = Z / mean Z or mean Z / Z is about 1,
// so the determinant test below is scale free.
double DepthScale(const PointGrid& grid, const std::vector<uint8_t>& usable) {
  double z_sum = 0.0;
  int z_count = 0;
  for (size_t i = 0; i < usable.size(); ++i) {
    if (usable[i]) z_sum += grid.point_cam[i].z(), ++z_count;
  }
  if (z_count == 0) return 0.0;
  const double z_mean = z_sum / z_count;
  return grid.camera.IsPinhole() ? z_mean : 1.0 / z_mean;
}

void LeastSquaresNormals(const PointGrid& grid, const JumpEdgeMap& jumps,
                         const std::vector<uint8_t>& usable,
                         const MomentTables& tables, double w_scale,
                         const NormalOptions& options, NormalMap& map) {
  const Camera& camera = grid.camera;
  const double u0 = 0.5 * grid.width, v0 = 0.5 * grid.height;
  const int r_max = options.window / 2;
  const std::vector<int> jump_distance = DistanceToJumps(jumps, r_max + 1);
  double m[MomentTables::kChannels];
  for (int v = 0; v < grid.height; ++v) {
    for (int u = 0; u < grid.width; ++u) {
      const int i = grid.Index(u, v);
      if (!usable[i]) continue;
      // Smaller windows near jumps, none right beside one.
      const int r = std::min(r_max, jump_distance[i] - 1);
      if (r < 1) continue;
      const int side = 2 * r + 1;
      const int min_support = options.min_support > 0
                                  ? std::min(options.min_support, side * side)
                                  : (side * side + 1) / 2;
      tables.Box(std::max(0, u - r), std::max(0, v - r),
                 std::min(grid.width - 1, u + r),
                 std::min(grid.height - 1, v + r), m);
      const double n = m[0];
      if (n < min_support) continue;
      const double su = m[1] / n, sv = m[2] / n, sw = m[6] / n;
      const double cuu = m[3] / n - su * su, cuv = m[4] / n - su * sv;
      const double cvv = m[5] / n - sv * sv;
      const double cuw = m[7] / n - su * sw, cvw = m[8] / n - sv * sw;
      const double det = cuu * cvv - cuv * cuv;
      // A window whose pixels lie (nearly) on one image line fixes no plane.
      if (!(det > 1e-3 * (cuu + cvv) * (cuu + cvv) * 0.25)) continue;
      const double a = (cuw * cvv - cvw * cuv) / det;
      const double b = (cvw * cuu - cuw * cuv) / det;
      // w = a x + b y + c with x = u - u0, y = v - v0.
      const double c = sw - a * su - b * sv;
      Eigen::Vector3d normal;
      if (camera.IsPinhole()) {
        // w_scale / Z = a (u - u0) + b (v - v0) + c, u = fx X / Z + cx.
        normal =
            Eigen::Vector3d(a * camera.fx, b * camera.fy,
                            a * (camera.cx - u0) + b * (camera.cy - v0) + c);
      } else {
        // Z = (a (u - u0) + b (v - v0) + c) / w_scale, u = X / s + cx.
        normal = Eigen::Vector3d(a / camera.pixel_size, b / camera.pixel_size,
                                 -w_scale);
      }
      const double length = normal.norm();
      if (!(length > 0.0) || !std::isfinite(length)) continue;
      map.normal_cam[i] =
          TowardsSensor(normal / length, grid.point_cam[i], camera)
              .cast<float>();
      map.has_normal[i] = 1;
    }
  }
}

void GradientNormals(const PointGrid& grid, const std::vector<uint8_t>& usable,
                     NormalMap& map) {
  for (int v = 1; v + 1 < grid.height; ++v) {
    for (int u = 1; u + 1 < grid.width; ++u) {
      const int i = grid.Index(u, v);
      const int l = i - 1, r = i + 1, t = i - grid.width, b = i + grid.width;
      if (!usable[i] || !usable[l] || !usable[r] || !usable[t] || !usable[b]) {
        continue;
      }
      const Eigen::Vector3d normal =
          (grid.point_cam[r] - grid.point_cam[l])
              .cross(grid.point_cam[b] - grid.point_cam[t]);
      const double length = normal.norm();
      if (!(length > 0.0)) continue;
      map.normal_cam[i] =
          TowardsSensor(normal / length, grid.point_cam[i], grid.camera)
              .cast<float>();
      map.has_normal[i] = 1;
    }
  }
}

}  // namespace

void NormalOptions::Check() const {
  if (window < 3 || window % 2 == 0 || window > 101) {
    throw std::invalid_argument("normals: window must be odd, 3 to 101");
  }
  if (min_support < 0) {
    throw std::invalid_argument("normals: min_support must be >= 0");
  }
}

std::vector<NormalMap> EstimateNormals(const PointGrid& grid,
                                       const JumpEdgeMap& jumps,
                                       const NormalOptions& options,
                                       const std::vector<int>& windows) {
  options.Check();
  const size_t n = grid.valid.size();
  std::vector<uint8_t> usable(n);
  for (size_t i = 0; i < n; ++i) usable[i] = grid.valid[i] && !jumps.is_jump[i];
  // The moment tables do not depend on the window: build them once.
  const double w_scale = DepthScale(grid, usable);
  std::unique_ptr<MomentTables> tables;
  if (options.method == NormalMethod::kLeastSquares && w_scale > 0.0) {
    tables = std::make_unique<MomentTables>(grid, usable, 0.5 * grid.width,
                                            0.5 * grid.height, w_scale);
  }
  std::vector<NormalMap> maps;
  for (int window : windows) {
    NormalOptions at = options;
    at.window = window;
    at.Check();
    NormalMap map;
    map.width = grid.width;
    map.height = grid.height;
    map.normal_cam.assign(n, Eigen::Vector3f::Zero());
    map.has_normal.assign(n, 0);
    if (options.method == NormalMethod::kGradient) {
      GradientNormals(grid, usable, map);
    } else if (tables) {
      LeastSquaresNormals(grid, jumps, usable, *tables, w_scale, at, map);
    }
    maps.push_back(std::move(map));
  }
  return maps;
}

NormalMap EstimateNormals(const PointGrid& grid, const JumpEdgeMap& jumps,
                          const NormalOptions& options) {
  return std::move(EstimateNormals(grid, jumps, options, {options.window})[0]);
}

}  // namespace rangebrep
