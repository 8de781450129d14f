// The camera models of scenes/FORMAT.md. Camera frame: x right, y down,
// z forward; pixel (u, v) = (column, row), integer values at pixel centres.
#ifndef RANGEBREP_CAMERA_H_
#define RANGEBREP_CAMERA_H_

#include <Eigen/Core>
#include <string>

namespace rangebrep {

enum class CameraModel { kOrthographic, kPinhole };

const char* CameraModelName(CameraModel model);

// A ray in the camera frame: point_cam(t) = origin_cam + t * direction_cam.
// For a pinhole camera the origin is the camera centre and direction_cam has
// z = 1 (so t is the depth Z); for an orthographic camera the origin lies on
// the plane Z = 0 and the direction is (0, 0, 1).
struct Ray {
  Eigen::Vector3d origin_cam;
  Eigen::Vector3d direction_cam;
};

struct Camera {
  CameraModel model = CameraModel::kOrthographic;
  int width = 0;
  int height = 0;
  double cx = 0.0;
  double cy = 0.0;
  double pixel_size = 1.0;  // orthographic: scene units per pixel
  double fx = 1.0;          // pinhole: focal lengths in pixels
  double fy = 1.0;
  double depth_scale = 1.0;  // Z = raw * depth_scale + depth_offset
  double depth_offset = 0.0;

  // Throws std::invalid_argument naming the first bad field: sizes and
  // scales must be positive and every number finite.
  void Check() const;

  bool IsPinhole() const { return model == CameraModel::kPinhole; }
  double DepthFromRaw(double raw) const {
    return raw * depth_scale + depth_offset;
  }

  // The point on the ray through uv at depth Z (along the optical axis).
  Eigen::Vector3d Backproject(const Eigen::Vector2d& uv, double depth) const;
  // The image point of point_cam (which must have Z > 0 for a pinhole).
  Eigen::Vector2d Project(const Eigen::Vector3d& point_cam) const;
  Ray RayThrough(const Eigen::Vector2d& uv) const;

  // The plane n.X + d = 0 (returned as (n, d), n not normalised) that holds
  // every ray through the image line a*u + b*v + c = 0. For a pinhole camera
  // it passes through the camera centre; for an orthographic one it is
  // parallel to the view direction. Needed for jump edges (thesis 3.2.6).
  Eigen::Vector4d ViewingPlane(const Eigen::Vector3d& line_uv) const;

  // The side length of one pixel's footprint at depth Z, in scene units:
  // pixel_size, or Z / sqrt(fx * fy) for a pinhole.
  double Footprint(double depth) const;

  // True when the pixel centre (u, v) lies in the image.
  bool Contains(const Eigen::Vector2d& uv) const;
};

// The camera of the USF ABW scanner for a SegComp image, chosen by its file
// name (FORMAT.md, "The ABW images"): images 0, 19, 21, 25, 27, 28 and 29
// have the first calibration, all others the second.
Camera AbwCamera(const std::string& file_name, int width, int height);

}  // namespace rangebrep

#endif  // RANGEBREP_CAMERA_H_
