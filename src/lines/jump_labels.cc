// Jump edge labelling (thesis 3.2.6): each jump line bounds the one face on
// its near side; lines that fit no face are noise (figure 3.11).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "lines/line_fit.h"
#include "rangebrep/lines.h"

namespace rangebrep {
namespace {

void Require(bool ok, const char* field, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument(std::string("JumpLabelOptions field '") +
                                field + "' " + what);
  }
}

// What lies on one side of a line at a sample.
struct Side {
  bool valid = false;
  int label = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

struct Sample {
  Side near, far;
};

// The first valid pixel with a region label from probe_px to max_probe_px
// along dir (pixels next to a jump are often unlabelled), else the first
// valid one.
Side Probe(const PointGrid& grid, const Segmentation& segmentation,
           const Eigen::Vector2d& p, const Eigen::Vector2d& dir,
           const JumpLabelOptions& options) {
  Side first_valid;
  for (double r = options.probe_px; r <= options.max_probe_px + 1e-9;
       r += 1.0) {
    const Eigen::Vector2d q = p + r * dir;
    const long u = std::lround(q.x()), v = std::lround(q.y());
    if (u < 0 || v < 0 || u >= grid.width || v >= grid.height) break;
    const int i = grid.Index(static_cast<int>(u), static_cast<int>(v));
    if (!grid.valid[i]) continue;
    const int label = segmentation.labels[i];
    if (label != 0) return {true, label, grid.point_cam[i]};
    if (!first_valid.valid) first_valid = {true, 0, grid.point_cam[i]};
  }
  return first_valid;
}

const Region* FindRegion(const Segmentation& segmentation, int label) {
  const auto& regions = segmentation.regions;
  if (label >= 1 && label <= static_cast<int>(regions.size()) &&
      regions[label - 1].label == label) {
    return &regions[label - 1];
  }
  for (const Region& region : regions) {
    if (region.label == label) return &region;
  }
  return nullptr;
}

bool OnPlane(const PointGrid& grid, const Region& region,
             const Eigen::Vector3d& point, const JumpLabelOptions& options) {
  const double tolerance =
      options.fit_rms_factor * region.rms_residual +
      options.fit_footprints * grid.camera.Footprint(point.z());
  return std::abs(region.plane.SignedDistance(point)) <= tolerance;
}

// A piece of a line split between faces, fitted again to its own pixels
// when they lie clearly nearer their own line than the whole one (see
// JumpLabelOptions::piece_refit_px); its ends moved onto the new line.
void RefitPiece(int width, const JumpLabelOptions& options, JumpLine* piece) {
  constexpr size_t kMinPixels = 8;
  if (piece->pixels.size() < kMinPixels) return;
  const Eigen::Vector2d first(piece->pixels[0] % width,
                              piece->pixels[0] / width);
  lines_internal::LineMoments moments(first);
  Eigen::Vector3d joint = piece->line_uv / piece->line_uv.head<2>().norm();
  double joint_sq = 0.0;
  for (int pixel : piece->pixels) {
    const double u = pixel % width, v = pixel / width;
    moments.Add(u, v);
    const double distance = joint.x() * u + joint.y() * v + joint.z();
    joint_sq += distance * distance;
  }
  const lines_internal::LineMoments::Fit own = moments.Solve();
  const double joint_rms = std::sqrt(joint_sq / piece->pixels.size());
  if (!own.ok || joint_rms <= own.rms + options.piece_refit_px) return;
  // Same orientation as before, so the near side stays on the same sign.
  Eigen::Vector3d line = own.line;
  if (line.head<2>().dot(joint.head<2>()) < 0) line = -line;
  auto onto = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d {
    return p - (line.head<2>().dot(p) + line.z()) * line.head<2>();
  };
  piece->line_uv = line;
  piece->start_uv = onto(piece->start_uv);
  piece->end_uv = onto(piece->end_uv);
}

// Labels one line: appends it to out with its face, or the pieces of it
// that bound one face each, or nothing if it bounds no face.
void Label(const PointGrid& grid, const Segmentation& segmentation,
           const JumpLabelOptions& options, std::vector<Sample>* samples,
           JumpLine* line, std::vector<JumpLine>* out) {
  Eigen::Vector2d normal(line->line_uv.x(), line->line_uv.y());
  if (!(normal.norm() > 0.0)) return;
  normal.normalize();
  const Eigen::Vector2d span = line->end_uv - line->start_uv;
  const double length = span.norm();
  const int n =
      std::max(1, static_cast<int>(std::lround(length / options.step_px)));
  samples->clear();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d p = line->start_uv + ((k + 0.5) / n) * span;
    Sample sample;
    Side plus = Probe(grid, segmentation, p, normal, options);
    Side minus = Probe(grid, segmentation, p, -normal, options);
    // The near side is the occluding face; a side with no measurement is
    // the background behind it.
    if (plus.valid && (!minus.valid || plus.point.z() < minus.point.z())) {
      std::swap(plus, minus);
    }
    sample.near = minus;
    sample.far = plus;
    samples->push_back(sample);
  }
  // Which face each sample supports (0: none): near side on that face's
  // plane, far side not on it (both sides on one plane: no depth jump).
  std::vector<int> supports(samples->size(), 0);
  for (size_t k = 0; k < samples->size(); ++k) {
    const Sample& s = (*samples)[k];
    if (!s.near.valid || s.near.label == 0) continue;
    const Region* region = FindRegion(segmentation, s.near.label);
    if (region == nullptr || !OnPlane(grid, *region, s.near.point, options)) {
      continue;
    }
    if (s.far.valid && OnPlane(grid, *region, s.far.point, options)) continue;
    supports[k] = s.near.label;
  }
  // The face on the near side at most samples.
  std::vector<std::pair<int, int>> counts;  // (label, samples)
  for (const Sample& s : *samples) {
    if (!s.near.valid || s.near.label == 0) continue;
    auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) {
      return c.first == s.near.label;
    });
    if (it == counts.end()) {
      counts.emplace_back(s.near.label, 1);
    } else {
      ++it->second;
    }
  }
  if (counts.empty()) return;
  std::sort(counts.begin(), counts.end(), [](const auto& x, const auto& y) {
    return x.second != y.second ? x.second > y.second : x.first < y.first;
  });
  const int label = counts.front().first;
  const int support =
      static_cast<int>(std::count(supports.begin(), supports.end(), label));
  if (support >= options.min_support * n) {
    line->face_support = static_cast<double>(support) / n;
    line->face_label = label;
    out->push_back(std::move(*line));
    return;
  }
  // One image line along the outline of several faces (collinear edges, as
  // an orthographic view of a block gives): each run of samples that
  // support one face bounds that face alone, over the run's extent.
  const int min_run = std::max(2, options.min_run_samples);
  for (int k0 = 0; k0 < n;) {
    if (supports[k0] == 0) {
      ++k0;
      continue;
    }
    int k1 = k0;
    while (k1 + 1 < n && supports[k1 + 1] == supports[k0]) ++k1;
    if (k1 - k0 + 1 >= min_run) {
      JumpLine piece = *line;
      piece.start_uv = line->start_uv + (static_cast<double>(k0) / n) * span;
      piece.end_uv = line->start_uv + (static_cast<double>(k1 + 1) / n) * span;
      piece.pixels.clear();
      const Eigen::Vector2d along = span / length;
      const double t0 = (piece.start_uv - line->start_uv).dot(along);
      const double t1 = (piece.end_uv - line->start_uv).dot(along);
      for (int pixel : line->pixels) {
        const Eigen::Vector2d uv(pixel % grid.width, pixel / grid.width);
        const double t = (uv - line->start_uv).dot(along);
        if (t >= t0 - 0.5 && t <= t1 + 0.5) piece.pixels.push_back(pixel);
      }
      piece.face_label = supports[k0];
      piece.face_support = 1.0;
      RefitPiece(grid.width, options, &piece);
      out->push_back(std::move(piece));
    }
    k0 = k1 + 1;
  }
}

}  // namespace

void JumpLabelOptions::Check() const {
  Require(std::isfinite(step_px) && step_px > 0.0, "step_px",
          "must be positive");
  Require(std::isfinite(probe_px) && probe_px > 0.0, "probe_px",
          "must be positive");
  Require(std::isfinite(max_probe_px) && max_probe_px >= probe_px,
          "max_probe_px", "must be >= probe_px");
  Require(std::isfinite(fit_rms_factor) && fit_rms_factor >= 0.0,
          "fit_rms_factor", "must be >= 0");
  Require(std::isfinite(fit_footprints) && fit_footprints >= 0.0,
          "fit_footprints", "must be >= 0");
  Require(std::isfinite(min_support) && min_support > 0.0 && min_support <= 1.0,
          "min_support", "must be in (0, 1]");
  Require(min_run_samples >= 2, "min_run_samples", "must be >= 2");
  Require(std::isfinite(piece_refit_px) && piece_refit_px >= 0.0,
          "piece_refit_px", "must be >= 0");
}

std::vector<JumpLine> LabelJumpLines(const PointGrid& grid,
                                     const Segmentation& segmentation,
                                     std::vector<JumpLine> lines,
                                     const JumpLabelOptions& options) {
  options.Check();
  const size_t pixels = static_cast<size_t>(std::max(0, grid.width)) *
                        static_cast<size_t>(std::max(0, grid.height));
  if (grid.point_cam.size() != pixels || grid.valid.size() != pixels) {
    throw std::invalid_argument("PointGrid arrays do not match its size " +
                                std::to_string(grid.width) + "x" +
                                std::to_string(grid.height));
  }
  if (segmentation.width != grid.width || segmentation.height != grid.height ||
      segmentation.labels.size() != pixels) {
    throw std::invalid_argument(
        "Segmentation size " + std::to_string(segmentation.width) + "x" +
        std::to_string(segmentation.height) + " differs from the PointGrid's " +
        std::to_string(grid.width) + "x" + std::to_string(grid.height));
  }
  std::vector<Sample> samples;
  std::vector<JumpLine> kept;
  kept.reserve(lines.size());
  for (JumpLine& line : lines) {
    line.face_label = 0;
    line.face_support = 0.0;
    Label(grid, segmentation, options, &samples, &line, &kept);
  }
  return kept;
}

}  // namespace rangebrep
