// Readers and writers of the formats in scenes/FORMAT.md. Every reader throws
// InputError(file, problem) on bad input; every writer writes the whole file
// or nothing (temporary file in the same folder, then rename).
#ifndef RANGEBREP_IO_H_
#define RANGEBREP_IO_H_

#include <cstdint>
#include <string>
#include <vector>

#include "rangebrep/camera.h"
#include "rangebrep/range_image.h"

namespace rangebrep {

// Refuse images larger than this before allocating (about 20 times a 4K
// scanner frame).
constexpr int64_t kDefaultMaxPixels = int64_t{1} << 28;

// One grey image as stored: 8- or 16-bit integer, or 32-bit float.
struct GreyImage {
  int width = 0;
  int height = 0;
  int bits = 0;                // 8, 16 or 32
  bool is_float = false;       // 32-bit float TIFF
  std::vector<double> values;  // row-major, as stored (float NaN kept)
};

// PNG (8/16-bit grey), PGM (P2, P5; maxval up to 65535), TIFF (8/16-bit
// unsigned or 32-bit float, one channel) and 8-bit Sun rasterfiles, by
// content, not by name. Colour and other sample types are refused; so is a
// header claiming more than max_pixels pixels or more than the file can
// hold, before anything is allocated for them.
GreyImage ReadGreyImage(const std::string& path,
                        int64_t max_pixels = kDefaultMaxPixels);

// Sun rasterfile, 8-bit, as SegComp's .range, .gt-seg and .ms-seg files:
// type 0 (old) or 1 (standard), colour map skipped, rows padded to an even
// byte count; RLE (type 2) is refused.
GreyImage ReadSunRaster(const std::string& path,
                        int64_t max_pixels = kDefaultMaxPixels);
// Writes a standard (type 1) file without colour map.
void WriteSunRaster(const std::string& path, int width, int height,
                    const std::vector<uint8_t>& pixels);

// The writers below (and WriteSunRaster) throw std::invalid_argument if the
// pixel count is not width * height (times 3 for RGB) or a size is not
// positive, and InputError if the file cannot be written.

// 16-bit grey PNG (depth and label images).
void WritePng16(const std::string& path, int width, int height,
                const std::vector<uint16_t>& pixels);
// 8-bit grey PNG (masks) and 8-bit RGB PNG (debug pictures; rgb has
// 3 * width * height bytes in R, G, B order).
void WritePng8(const std::string& path, int width, int height,
               const std::vector<uint8_t>& pixels);
void WritePngRgb(const std::string& path, int width, int height,
                 const std::vector<uint8_t>& rgb);

// A label image (16-bit PNG, 0 = unlabelled; 8-bit PNG and any integer
// image ReadGreyImage reads, e.g. a SegComp .gt-seg, are accepted too).
// Float images are refused.
struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<int> labels;
};
LabelImage ReadLabelImage(const std::string& path,
                          int64_t max_pixels = kDefaultMaxPixels);

// Camera JSON of FORMAT.md. Missing, non-numeric, non-finite or
// non-positive fields are refused, naming the field (depth_offset may be
// absent, zero or negative; width and height must be whole numbers); keys
// not in FORMAT.md are ignored. CameraFromJsonText parses text that came
// from path (path only names it in messages).
Camera ReadCameraJson(const std::string& path);
Camera CameraFromJsonText(const std::string& text, const std::string& path);
// The model's fields and depth_offset, doubles in the shortest form that
// reads back exactly.
std::string CameraToJsonText(const Camera& camera);
// Throws std::invalid_argument (from Camera::Check) for a bad camera.
void WriteCameraJson(const std::string& path, const Camera& camera);

struct DepthInputOptions {
  std::string camera_path;  // empty: NAME.camera.json beside the depth file
  std::string mask_path;    // empty: NAME.mask.png beside it, if present
  int64_t max_pixels = kDefaultMaxPixels;
  void Check() const;  // throws std::invalid_argument
};

// A range image and its camera, ready for MakePointGrid. Where the sensor
// measured nothing (0, NaN or inf) image.raw is 0 and image.valid 0.
struct DepthInput {
  RangeImage image;
  Camera camera;
  std::string depth_path;
  std::string camera_path;  // "" for an ABW image without --camera
  std::string mask_path;    // "" when there is none
};

// A grey image's values as raw range values: 0, NaN and inf are "no
// measurement" (raw 0, not valid); a negative value is an InputError naming
// path and the pixel. raw_step is 0 for float samples, else 1.
RangeImage RangeImageFromGrey(const GreyImage& grey, const std::string& path);

// NAME.depth.png (or any grey image above) with its camera
// (options.camera_path, else NAME.camera.json: InputError naming it if it is
// missing), or a SegComp ABW Sun rasterfile NAME.range with the USF
// calibration (AbwCamera by file name) unless options.camera_path is given.
// The mask is options.mask_path, else NAME.mask.png if it exists (nonzero =
// use the pixel). Image, camera and mask sizes must agree; a negative depth
// value is an InputError naming the pixel.
DepthInput ReadDepthInput(const std::string& path,
                          const DepthInputOptions& options = {});

// The scene prefix of a file name: "dir/box.depth.png" -> "dir/box". Strips
// .depth.png, .depth.pgm, .depth.tif, .depth.tiff or .range, else the last
// extension of the file name (if any).
std::string ScenePrefix(const std::string& path);

// Whole file in memory; InputError if missing or unreadable.
std::string ReadFileBytes(const std::string& path);
// Writes bytes to path.tmp-XXXX in the same folder, then renames it into
// place. InputError if the folder is not writable.
void WriteFileAtomic(const std::string& path, const std::string& bytes);

// One view of a multi-view scene: its depth file (the camera file beside
// it) and its camera-to-world pose, X_world = rotation X_cam + translation.
struct PosedView {
  std::string depth_path;  // relative names are taken from the poses' folder
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};
// A POSES.json (scenes/FORMAT.md): "views", each "depth", "R" (3 rows of
// 3) and "t". InputError on a bad file, a missing field, a non-finite
// number or an R that is not a rotation.
std::vector<PosedView> ReadPosesJson(const std::string& path);

}  // namespace rangebrep

#endif  // RANGEBREP_IO_H_
