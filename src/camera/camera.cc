#include "rangebrep/camera.h"

#include <cmath>
#include <cstdio>
#include <regex>
#include <stdexcept>
#include <string>

namespace rangebrep {
namespace {

void RequireFinite(const char* field, double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string("camera field '") + field +
                                "' is not a finite number");
  }
}

void RequirePositive(const char* field, double value) {
  RequireFinite(field, value);
  if (value <= 0.0) {
    throw std::invalid_argument(std::string("camera field '") + field +
                                "' must be positive, got " +
                                std::to_string(value));
  }
}

// Finite and positive, yet absurd: a value that makes back-projection
// overflow or lose every digit (1e-300, 1e300) is refused too.
void RequireSane(const char* field, double value, double lo, double hi) {
  RequirePositive(field, value);
  if (value < lo || value > hi) {
    char range[64];
    std::snprintf(range, sizeof range, "%g to %g", lo, hi);
    throw std::invalid_argument(std::string("camera field '") + field +
                                "' must be " + range + ", got " +
                                std::to_string(value));
  }
}

}  // namespace

const char* CameraModelName(CameraModel model) {
  return model == CameraModel::kPinhole ? "pinhole" : "orthographic";
}

void Camera::Check() const {
  if (width <= 0)
    throw std::invalid_argument("camera field 'width' must be positive");
  if (height <= 0)
    throw std::invalid_argument("camera field 'height' must be positive");
  // No scanner has 65536 pixels a side; the principal point may lie off
  // the image (a crop), but not absurdly far.
  if (width > 65536 || height > 65536) {
    throw std::invalid_argument(
        "camera fields 'width' and 'height' must be at most 65536");
  }
  RequireFinite("cx", cx);
  RequireFinite("cy", cy);
  if (std::abs(cx) > 1e6 || std::abs(cy) > 1e6) {
    throw std::invalid_argument(
        "camera fields 'cx' and 'cy' must lie within 1e6 pixels");
  }
  if (IsPinhole()) {
    RequireSane("fx", fx, 1e-3, 1e9);
    RequireSane("fy", fy, 1e-3, 1e9);
  } else {
    RequireSane("pixel_size", pixel_size, 1e-12, 1e12);
  }
  RequireSane("depth_scale", depth_scale, 1e-12, 1e12);
  RequireFinite("depth_offset", depth_offset);
  if (std::abs(depth_offset) > 1e12) {
    throw std::invalid_argument(
        "camera field 'depth_offset' must lie within 1e12");
  }
}

Eigen::Vector3d Camera::Backproject(const Eigen::Vector2d& uv,
                                    double depth) const {
  if (IsPinhole()) {
    return {(uv.x() - cx) * depth / fx, (uv.y() - cy) * depth / fy, depth};
  }
  return {(uv.x() - cx) * pixel_size, (uv.y() - cy) * pixel_size, depth};
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& point_cam) const {
  if (IsPinhole()) {
    return {fx * point_cam.x() / point_cam.z() + cx,
            fy * point_cam.y() / point_cam.z() + cy};
  }
  return {point_cam.x() / pixel_size + cx, point_cam.y() / pixel_size + cy};
}

Ray Camera::RayThrough(const Eigen::Vector2d& uv) const {
  if (IsPinhole()) {
    return {Eigen::Vector3d::Zero(),
            Eigen::Vector3d((uv.x() - cx) / fx, (uv.y() - cy) / fy, 1.0)};
  }
  return {Backproject(uv, 0.0), Eigen::Vector3d::UnitZ()};
}

Eigen::Vector4d Camera::ViewingPlane(const Eigen::Vector3d& line_uv) const {
  const double a = line_uv.x(), b = line_uv.y(), c = line_uv.z();
  // Substitute the projection into a*u + b*v + c = 0.
  if (IsPinhole()) {
    // u = fx X / Z + cx, v = fy Y / Z + cy; multiply by Z > 0.
    return {a * fx, b * fy, a * cx + b * cy + c, 0.0};
  }
  // u = X / s + cx, v = Y / s + cy: independent of Z.
  return {a / pixel_size, b / pixel_size, 0.0, a * cx + b * cy + c};
}

double Camera::Footprint(double depth) const {
  return IsPinhole() ? depth / std::sqrt(fx * fy) : pixel_size;
}

bool Camera::Contains(const Eigen::Vector2d& uv) const {
  return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < width - 0.5 &&
         uv.y() < height - 0.5;
}

Camera AbwCamera(const std::string& file_name, int width, int height) {
  // USF range-to-coords (FORMAT.md): Z = v / SCAL + OFFSET,
  // X = (c - 255) Z / |F|, Y = (r - 255) Z / (C |F|), two calibrations.
  // At most 3 digits: an absurd number in a file name is simply not one of
  // the first calibration's images.
  static const std::regex kImageNumber(R"(abw\.[a-z]+\.(\d{1,3})(\D|$))");
  std::smatch match;
  int number = -1;
  if (std::regex_search(file_name, match, kImageNumber)) {
    number = std::stoi(match[1].str());
  }
  const bool first = number == 0 || number == 19 || number == 21 ||
                     number == 25 || number == 27 || number == 28 ||
                     number == 29;
  const double offset = first ? 785.410786 : 771.016866;
  const double scal = first ? 0.773545 : 0.791686;
  const double f = first ? 1610.981722 : 1586.072821;
  const double c = 1.4508;
  Camera camera;
  camera.model = CameraModel::kPinhole;
  camera.width = width;
  camera.height = height;
  camera.cx = 255.0;
  camera.cy = 255.0;
  camera.fx = f;
  camera.fy = c * f;
  camera.depth_scale = 1.0 / scal;
  camera.depth_offset = offset;
  return camera;
}

}  // namespace rangebrep
