#include "rangebrep/debug_images.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <vector>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"

namespace rangebrep {
namespace {

struct Rgb {
  int width, height;
  std::vector<uint8_t> data;
  Rgb(int w, int h) : width(w), height(h), data(3 * w * h, 0) {}
  void Set(int i, uint8_t r, uint8_t g, uint8_t b) {
    data[3 * i] = r, data[3 * i + 1] = g, data[3 * i + 2] = b;
  }
};

// Depth as grey, near bright; no data black.
Rgb DepthPicture(const PointGrid& grid) {
  double z_min = std::numeric_limits<double>::infinity(), z_max = -z_min;
  for (size_t i = 0; i < grid.valid.size(); ++i) {
    if (!grid.valid[i]) continue;
    z_min = std::min(z_min, grid.point_cam[i].z());
    z_max = std::max(z_max, grid.point_cam[i].z());
  }
  Rgb out(grid.width, grid.height);
  const double span = std::max(z_max - z_min, 1e-12);
  for (size_t i = 0; i < grid.valid.size(); ++i) {
    if (!grid.valid[i]) continue;
    const auto g =
        static_cast<uint8_t>(40 + 215 * (z_max - grid.point_cam[i].z()) / span);
    out.Set(static_cast<int>(i), g, g, g);
  }
  return out;
}

Rgb Binary(const PointGrid& grid, const std::vector<uint8_t>& on) {
  Rgb out(grid.width, grid.height);
  for (size_t i = 0; i < on.size(); ++i) {
    if (on[i]) {
      out.Set(static_cast<int>(i), 255, 255, 255);
    } else if (grid.valid[i]) {
      out.Set(static_cast<int>(i), 50, 50, 50);
    }
  }
  return out;
}

// A distinct colour per label (golden-angle hues), 0 black.
void LabelColour(int label, uint8_t* rgb) {
  const double hue = std::fmod(label * 137.508, 360.0) / 60.0;
  const double x = 1.0 - std::abs(std::fmod(hue, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue)) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  const double light = label % 2 ? 1.0 : 0.7;
  rgb[0] = static_cast<uint8_t>(255 * light * (0.25 + 0.75 * r));
  rgb[1] = static_cast<uint8_t>(255 * light * (0.25 + 0.75 * g));
  rgb[2] = static_cast<uint8_t>(255 * light * (0.25 + 0.75 * b));
}

Rgb Labels(const PointGrid& grid, const std::vector<int>& labels) {
  Rgb out(grid.width, grid.height);
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] > 0) {
      LabelColour(labels[i], &out.data[3 * i]);
    } else if (grid.valid[i]) {
      out.Set(static_cast<int>(i), 40, 40, 40);
    }
  }
  return out;
}

void DrawSegment(Rgb& picture, const Eigen::Vector2d& a,
                 const Eigen::Vector2d& b, const uint8_t* colour) {
  const int steps = 1 + static_cast<int>(std::ceil(std::max(
                            std::abs(b.x() - a.x()), std::abs(b.y() - a.y()))));
  for (int s = 0; s <= steps; ++s) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / steps);
    // Two pixels wide, so a line over its own jump band stays visible.
    for (int d = 0; d < 2; ++d) {
      const int u = static_cast<int>(std::lround(p.x())) + d;
      const int v = static_cast<int>(std::lround(p.y()));
      if (u < 0 || v < 0 || u >= picture.width || v >= picture.height) continue;
      picture.Set(v * picture.width + u, colour[0], colour[1], colour[2]);
    }
  }
}

// The pictures side by side, columns to a row, 4 pixels of white between.
Rgb Tile(const std::vector<const Rgb*>& pictures, int columns) {
  constexpr int kGap = 4;
  const int w = pictures[0]->width, h = pictures[0]->height;
  const int rows = (static_cast<int>(pictures.size()) + columns - 1) / columns;
  Rgb out(columns * w + (columns - 1) * kGap, rows * h + (rows - 1) * kGap);
  std::fill(out.data.begin(), out.data.end(), 255);
  for (size_t k = 0; k < pictures.size(); ++k) {
    const int u0 = static_cast<int>(k % columns) * (w + kGap);
    const int v0 = static_cast<int>(k / columns) * (h + kGap);
    for (int v = 0; v < h; ++v) {
      std::copy_n(&pictures[k]->data[3 * v * w], 3 * w,
                  &out.data[3 * ((v0 + v) * out.width + u0)]);
    }
  }
  return out;
}

void Write(const std::filesystem::path& dir, const char* name,
           const Rgb& picture) {
  WritePngRgb((dir / name).string(), picture.width, picture.height,
              picture.data);
}

}  // namespace

void WriteSegmentationDebug(const std::string& dir, const PointGrid& grid,
                            const SegmentationResult& result) {
  const std::filesystem::path folder(dir);
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (!std::filesystem::is_directory(folder)) {
    throw InputError(dir, "cannot create the debug folder");
  }
  Write(folder, "depth.png", DepthPicture(grid));
  Write(folder, "speckle.png", Binary(grid, result.speckle));
  // The noise model: in words, and each pixel's depth noise as grey, the
  // largest white.
  {
    // (Depth noise grows with depth: the deepest point's is the largest.)
    const double largest = result.noise.DepthSigma(grid.DeepestZ());
    Rgb noise(grid.width, grid.height);
    for (size_t i = 0; i < grid.valid.size(); ++i) {
      if (!grid.valid[i] || !(largest > 0)) continue;
      const auto g = static_cast<uint8_t>(
          40 + 215 * result.noise.DepthSigma(grid.point_cam[i].z()) / largest);
      noise.Set(static_cast<int>(i), g, g, g);
    }
    Write(folder, "noise.png", noise);
    char text[160];
    std::snprintf(text, sizeof text,
                  "noise.png: depth noise per pixel, white = %.4g depth "
                  "units\n",
                  largest);
    WriteFileAtomic((folder / "noise.txt").string(),
                    "noise model: " + result.noise.Describe() + "\n" + text);
  }
  Write(folder, "jump_edges.png", Binary(grid, result.jumps.is_jump));
  if (result.scales.empty()) return;
  const SurfaceScale& coarse = result.scales.front();
  Write(folder, "roof_edges_raw.png", Binary(grid, coarse.roofs.is_roof_raw));
  Write(folder, "roof_edges.png", Binary(grid, coarse.roofs.is_roof));

  Rgb normals(grid.width, grid.height);
  for (size_t i = 0; i < grid.valid.size(); ++i) {
    if (!coarse.normals.has_normal[i]) continue;
    const Eigen::Vector3f& n = coarse.normals.normal_cam[i];
    normals.Set(static_cast<int>(i), static_cast<uint8_t>(127.5 * (1 + n.x())),
                static_cast<uint8_t>(127.5 * (1 + n.y())),
                static_cast<uint8_t>(127.5 * (1 - n.z())));
  }
  Write(folder, "normals.png", normals);

  // Every Hough line in grey, the labelled ones in their face's colour.
  Rgb hough = DepthPicture(grid);
  const uint8_t grey[3] = {120, 120, 255};
  for (const JumpLine& line : result.jump_lines_all) {
    DrawSegment(hough, line.start_uv, line.end_uv, grey);
  }
  for (const JumpLine& line : result.jump_lines) {
    uint8_t colour[3];
    LabelColour(line.face_label, colour);
    DrawSegment(hough, line.start_uv, line.end_uv, colour);
  }
  Write(folder, "hough_lines.png", hough);

  const Segmentation& seg = result.segmentation;
  Write(folder, "regions_seeded.png", Labels(grid, seg.labels_before_shrink));
  Write(folder, "regions_shrunk.png", Labels(grid, seg.labels_shrunk));
  Write(folder, "regions.png", Labels(grid, seg.labels));
}

void WriteReconstructionDebug(const std::string& dir, const PointGrid& grid,
                              const ReconstructionResult& result) {
  WriteSegmentationDebug(dir, grid, result.segmentation);
  const std::filesystem::path folder(dir);
  const BRep& brep = result.exact.brep;
  Rgb edges = Labels(grid, result.segmentation.segmentation.labels);
  for (const BRepEdge& e : brep.edges) {
    static constexpr uint8_t kColour[4][3] = {
        {255, 40, 40}, {60, 90, 255}, {255, 230, 0}, {150, 150, 150}};
    DrawSegment(edges, brep.vertices[e.v0].uv, brep.vertices[e.v1].uv,
                kColour[static_cast<int>(e.kind)]);
  }
  Write(folder, "brep_edges.png", edges);

  Rgb vertices = DepthPicture(grid);
  for (const BRepEdge& e : brep.edges) {
    static constexpr uint8_t kWhite[3] = {255, 255, 255};
    DrawSegment(vertices, brep.vertices[e.v0].uv, brep.vertices[e.v1].uv,
                kWhite);
  }
  static constexpr uint8_t kClass[5][3] = {
      {0, 220, 0}, {255, 0, 0}, {40, 80, 255}, {255, 230, 0}, {0, 230, 230}};
  for (const ExactStageResult::FaceReport& face : result.exact.faces) {
    for (const CandidateVertex& c : face.vertices) {
      const uint8_t* colour = kClass[static_cast<int>(c.kind)];
      const int u0 = static_cast<int>(std::lround(c.uv.x()));
      const int v0 = static_cast<int>(std::lround(c.uv.y()));
      for (int v = v0 - 1; v <= v0 + 1; ++v) {
        for (int u = u0 - 1; u <= u0 + 1; ++u) {
          if (u < 0 || v < 0 || u >= grid.width || v >= grid.height) continue;
          vertices.Set(v * grid.width + u, colour[0], colour[1], colour[2]);
        }
      }
    }
  }
  Write(folder, "vertices.png", vertices);

  // One picture of the method: the range image, its jump (red) and roof
  // (blue) edges, the planar regions, and the B-rep drawn over the range
  // image (edges by kind as in brep_edges.png, vertices white).
  const SegmentationResult& segmentation = result.segmentation;
  Rgb edge_map(grid.width, grid.height);
  for (size_t i = 0; i < grid.valid.size(); ++i) {
    const int k = static_cast<int>(i);
    if (segmentation.jumps.is_jump[i]) {
      edge_map.Set(k, 255, 60, 60);
    } else if (!segmentation.scales.empty() &&
               segmentation.scales[0].roofs.is_roof[i]) {
      edge_map.Set(k, 90, 140, 255);
    } else if (grid.valid[i]) {
      edge_map.Set(k, 40, 40, 40);
    }
  }
  Rgb drawn = DepthPicture(grid);
  for (const BRepEdge& e : brep.edges) {
    static constexpr uint8_t kColour[4][3] = {
        {255, 40, 40}, {60, 90, 255}, {255, 230, 0}, {150, 150, 150}};
    DrawSegment(drawn, brep.vertices[e.v0].uv, brep.vertices[e.v1].uv,
                kColour[static_cast<int>(e.kind)]);
  }
  static constexpr uint8_t kWhite[3] = {255, 255, 255};
  for (const BRepVertex& vertex : brep.vertices) {
    DrawSegment(drawn, vertex.uv - Eigen::Vector2d(1, 0),
                vertex.uv + Eigen::Vector2d(1, 0), kWhite);
  }
  const Rgb regions = Labels(grid, segmentation.segmentation.labels);
  const Rgb depth = DepthPicture(grid);
  Write(folder, "overview.png", Tile({&depth, &edge_map, &regions, &drawn}, 2));
}

}  // namespace rangebrep
