// Whether posed views agree on the planes they share (view_agreement.h).
#include "solid/view_agreement.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace rangebrep::solid {

std::vector<WorldFace> WorldFaces(const std::vector<const BRep*>& breps,
                                  const std::vector<PosedView>& poses) {
  std::vector<WorldFace> out;
  for (size_t v = 0; v < breps.size(); ++v) {
    const BRep& brep = *breps[v];
    const Eigen::Matrix3d& r = poses[v].rotation;
    const Eigen::Vector3d& t = poses[v].translation;
    for (size_t f = 0; f < brep.faces.size(); ++f) {
      const BRepFace& face = brep.faces[f];
      const std::vector<int>& loop = face.outer.vertices;
      // Newell's normal's length is twice the area; the area centroid of
      // the fan from the first corner.
      Eigen::Vector3d newell = Eigen::Vector3d::Zero();
      Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
      double total = 0.0;
      const Eigen::Vector3d& p0 = brep.vertices[loop[0]].point_cam;
      for (size_t k = 0; k < loop.size(); ++k) {
        const Eigen::Vector3d& a = brep.vertices[loop[k]].point_cam;
        const Eigen::Vector3d& b =
            brep.vertices[loop[(k + 1) % loop.size()]].point_cam;
        newell += a.cross(b);
        const double tri = 0.5 * (a - p0).cross(b - p0).dot(face.normal_cam);
        weighted += tri * (p0 + a + b) / 3.0;
        total += tri;
      }
      if (!(std::abs(total) > 0)) continue;
      WorldFace world;
      world.view = static_cast<int>(v);
      world.face = static_cast<int>(f);
      world.normal = r * face.normal_cam;
      world.centroid = r * (weighted / total) + t;
      world.d = -world.normal.dot(world.centroid);
      world.area = 0.5 * newell.norm();
      world.noise = face.rms_residual;
      out.push_back(world);
    }
  }
  return out;
}

namespace {

struct Pair {
  int a = 0, b = 0;  // views
  double sigmas = 0;
};

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + middle, values.end());
  return values[middle];
}

}  // namespace

std::vector<ViewAgreement> JudgeAgreement(const std::vector<WorldFace>& faces,
                                          int views,
                                          const AgreementOptions& options) {
  const double min_cos = std::cos(options.max_angle_deg * M_PI / 180.0);
  std::vector<Pair> pairs;
  for (size_t i = 0; i < faces.size(); ++i) {
    for (size_t j = i + 1; j < faces.size(); ++j) {
      const WorldFace& a = faces[i];
      const WorldFace& b = faces[j];
      if (a.view == b.view || a.normal.dot(b.normal) < min_cos) continue;
      const double size = std::sqrt(std::min(a.area, b.area));
      const double off_a = std::abs(b.normal.dot(a.centroid) + b.d);
      const double off_b = std::abs(a.normal.dot(b.centroid) + a.d);
      if (std::max(off_a, off_b) > options.max_offset_share * size) continue;
      const Eigen::Vector3d apart = b.centroid - a.centroid;
      const double along = (apart - apart.dot(a.normal) * a.normal).norm();
      if (along > std::sqrt(a.area) + std::sqrt(b.area)) continue;
      const double noise = std::hypot(a.noise, b.noise);
      if (!(noise > 0)) continue;  // exact faces: nothing to judge by
      pairs.push_back({a.view, b.view, 0.5 * (off_a + off_b) / noise});
    }
  }
  std::vector<ViewAgreement> out(views);
  std::vector<bool> out_of_it(views, false);
  int disagreeing = 0;
  for (;;) {
    int worst = -1;
    for (int v = 0; v < views; ++v) {
      std::vector<double> sigmas;
      for (const Pair& p : pairs) {
        if (out_of_it[p.a] || out_of_it[p.b]) continue;
        if (p.a == v || p.b == v) sigmas.push_back(p.sigmas);
      }
      if (!out[v].disagrees) {
        out[v].shared_faces = static_cast<int>(sigmas.size());
        out[v].offset_sigmas = Median(sigmas);
      }
      if (out_of_it[v] || sigmas.empty()) continue;
      if (worst < 0 || out[v].offset_sigmas > out[worst].offset_sigmas) {
        worst = v;
      }
    }
    if (worst < 0 ||
        !(out[worst].offset_sigmas > options.disagreement_sigmas) ||
        2 * (disagreeing + 1) >= views) {
      break;
    }
    out[worst].disagrees = true;
    out_of_it[worst] = true;
    ++disagreeing;
  }
  return out;
}

}  // namespace rangebrep::solid
