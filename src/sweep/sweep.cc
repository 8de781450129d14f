// A sweep scene through the whole method, scored face by face.
#include "rangebrep/sweep.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "rangebrep/brep.h"
#include "rangebrep/errors.h"
#include "rangebrep/eval.h"
#include "rangebrep/io.h"
#include "rangebrep/point_grid.h"
#include "rangebrep/scene_families.h"
#include "rangebrep/synth.h"

namespace rangebrep {
namespace {

// A folder of its own under the system's temporary folder, removed at the
// end (the scorer reads a scene's files).
class ScratchDir {
 public:
  ScratchDir() {
    std::string name =
        (std::filesystem::temp_directory_path() / "rangebrep-sweep-XXXXXX")
            .string();
    if (mkdtemp(name.data()) == nullptr) {
      throw Failure("sweep: cannot make a temporary folder");
    }
    path_ = name;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string Prefix() const { return (path_ / "scene").string(); }

 private:
  std::filesystem::path path_;
};

std::set<int> CorrectTruths(const HooverResult& hoover) {
  std::set<int> out;
  for (const RegionPair& pair : hoover.correct_pairs) out.insert(pair.truth);
  return out;
}

}  // namespace

SweepSceneResult RunSweepScene(const std::string& name,
                               const std::string& scene_json,
                               const ReconstructionOptions& options) {
  SweepSceneResult out;
  out.name = name;
  const Scene scene = SceneFromJsonText(scene_json, name);
  const SynthResult synth = RenderScene(scene);
  ScratchDir dir;
  WriteSynthResult(dir.Prefix(), synth);
  const DepthInput input = ReadDepthInput(dir.Prefix() + ".depth.png");
  const PointGrid grid = MakePointGrid(input.image, input.camera);
  const EvalScene eval_scene = LoadEvalScene(dir.Prefix());
  const std::map<int, double> creases = FaceCreaseAngles(synth);
  for (const FaceLabel& label : synth.face_labels) {
    if (label.pixels <= 0) continue;
    SweepFace face;
    face.label = label.label;
    face.pixels = label.pixels;
    face.crease_deg = creases.at(label.label);
    out.faces.push_back(face);
  }
  const auto start = std::chrono::steady_clock::now();
  ReconstructionResult result;
  try {
    result = Reconstruct(grid, options);
  } catch (const Failure& e) {
    out.failure = e.what();
    return out;
  }
  out.ms = std::chrono::duration<double, std::milli>(
               std::chrono::steady_clock::now() - start)
               .count();
  std::vector<Eigen::Vector3d> normals_cam;
  for (const Region& region : result.segmentation.segmentation.regions) {
    normals_cam.push_back(region.plane.normal_cam);
  }
  const EvalReport segmented = EvaluateLabels(
      result.segmentation.segmentation.labels, normals_cam, eval_scene);
  std::vector<int> face_of_polygon;
  const PolygonMesh mesh = BRepToMesh(result.exact.brep, &face_of_polygon);
  out.mesh_valid =
      CheckBRepMesh(result.exact.brep, mesh, face_of_polygon).empty();
  const EvalReport brep = EvaluateMesh(mesh, eval_scene);
  const std::set<int> seg_found = CorrectTruths(segmented.hoover);
  const std::set<int> brep_found = CorrectTruths(brep.hoover);
  for (SweepFace& face : out.faces) {
    face.segmented = seg_found.count(face.label) > 0;
    face.in_brep = brep_found.count(face.label) > 0;
  }
  out.segmentation_noise = segmented.hoover.noise;
  out.brep_noise = brep.hoover.noise;
  out.corners = brep.gt_corners;
  out.corners_found = brep.corners_found;
  out.corner_error_sum_px =
      brep.corner_err_mean_px.value_or(0.0) * brep.corners_found;
  return out;
}

std::string SweepFaceTable(const std::vector<SweepSceneResult>& scenes,
                           const std::vector<double>& angle_bins_deg,
                           const std::vector<int>& size_bins_px) {
  const size_t rows = angle_bins_deg.size(), cols = size_bins_px.size();
  struct Cell {
    int faces = 0, segmented = 0, in_brep = 0;
  };
  std::vector<std::vector<Cell>> cells(rows, std::vector<Cell>(cols));
  auto bin = [](double x, const auto& lows) {
    int k = -1;
    for (size_t i = 0; i < lows.size(); ++i) {
      if (x >= lows[i] - 1e-6) k = static_cast<int>(i);  // 2.0 is 2 degrees
    }
    return k;
  };
  for (const SweepSceneResult& s : scenes) {
    for (const SweepFace& f : s.faces) {
      const int r = bin(f.crease_deg, angle_bins_deg);
      const int c = bin(static_cast<double>(f.pixels), size_bins_px);
      if (r < 0 || c < 0) continue;
      Cell& cell = cells[r][c];
      ++cell.faces;
      cell.segmented += f.segmented;
      cell.in_brep += f.in_brep;
    }
  }
  std::string out = "| crease \\ pixels |";
  for (size_t c = 0; c < cols; ++c) {
    out += " " + std::to_string(size_bins_px[c]) +
           (c + 1 < cols ? "-" + std::to_string(size_bins_px[c + 1] - 1)
                         : std::string("+")) +
           " |";
  }
  out += "\n|---|";
  for (size_t c = 0; c < cols; ++c) out += "---|";
  out += "\n";
  char text[64];
  for (size_t r = 0; r < rows; ++r) {
    if (r + 1 < rows) {
      std::snprintf(text, sizeof text, "| %g-%g deg |", angle_bins_deg[r],
                    angle_bins_deg[r + 1]);
    } else {
      std::snprintf(text, sizeof text, "| %g+ deg |", angle_bins_deg[r]);
    }
    out += text;
    for (size_t c = 0; c < cols; ++c) {
      const Cell& cell = cells[r][c];
      if (cell.faces == 0) {
        out += " |";
        continue;
      }
      std::snprintf(text, sizeof text, " %d/%d (%d) |", cell.in_brep,
                    cell.faces, cell.segmented);
      out += text;
    }
    out += "\n";
  }
  return out;
}

std::string SweepSummary(const std::vector<SweepSceneResult>& scenes,
                         int min_pixels) {
  int faces = 0, in_brep = 0, segmented = 0, corners = 0, found = 0,
      invalid = 0, failed = 0;
  double noise_seg = 0, noise_brep = 0, error = 0;
  for (const SweepSceneResult& s : scenes) {
    for (const SweepFace& f : s.faces) {
      if (f.pixels < min_pixels) continue;
      ++faces;
      in_brep += f.in_brep;
      segmented += f.segmented;
    }
    noise_seg += s.segmentation_noise;
    noise_brep += s.brep_noise;
    corners += s.corners;
    found += s.corners_found;
    error += s.corner_error_sum_px;
    failed += !s.failure.empty();
    invalid += s.failure.empty() && !s.mesh_valid;
  }
  const double n = scenes.empty() ? 1.0 : static_cast<double>(scenes.size());
  char text[512];
  std::snprintf(
      text, sizeof text,
      "%zu scenes; faces of %d px or more: B-rep %d of %d (%.3f), "
      "segmentation %d (%.3f); noise regions per scene: B-rep %.2f, "
      "segmentation %.2f; corners within 3 px %d of %d (%.3f), mean error "
      "%.2f px; invalid meshes %d, failures %d",
      scenes.size(), min_pixels, in_brep, faces,
      faces ? static_cast<double>(in_brep) / faces : 0.0, segmented,
      faces ? static_cast<double>(segmented) / faces : 0.0, noise_brep / n,
      noise_seg / n, found, corners,
      corners ? static_cast<double>(found) / corners : 0.0,
      found ? error / found : 0.0, invalid, failed);
  return text;
}

}  // namespace rangebrep
