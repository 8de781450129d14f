// Whether posed views agree on the planes they share (view_agreement.h).
#include "solid/view_agreement.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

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

std::vector<int> ViewsOnPolygon(const std::vector<WorldFace>& faces,
                                const std::vector<Eigen::Vector3d>& corners,
                                double max_angle_deg) {
  Eigen::Vector3d newell = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < corners.size(); ++k) {
    newell += corners[k].cross(corners[(k + 1) % corners.size()]);
  }
  std::set<int> views;
  if (!(newell.norm() > 0)) return {};
  const Eigen::Vector3d normal = newell.normalized();
  // In-plane axes, for an even-odd test of the centroid's projection.
  const Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d w = normal.cross(u);
  const double cos_max = std::cos(max_angle_deg * M_PI / 180.0);
  for (const WorldFace& face : faces) {
    if (face.normal.dot(normal) < cos_max) continue;
    const Eigen::Vector3d to = face.centroid - corners[0];
    if (std::abs(to.dot(normal)) >
        3.0 * face.noise + 0.05 * std::sqrt(face.area)) {
      continue;
    }
    const double x = to.dot(u), y = to.dot(w);
    bool inside = false;
    for (size_t k = 0, j = corners.size() - 1; k < corners.size(); j = k++) {
      const Eigen::Vector3d a = corners[k] - corners[0];
      const Eigen::Vector3d b = corners[j] - corners[0];
      const double ay = a.dot(w), by = b.dot(w);
      if ((ay > y) != (by > y) &&
          x < (b.dot(u) - a.dot(u)) * (y - ay) / (by - ay) + a.dot(u)) {
        inside = !inside;
      }
    }
    if (inside) views.insert(face.view);
  }
  return {views.begin(), views.end()};
}

std::vector<int> SupportsUnderPolygon(
    const std::vector<WorldFace>& supports,
    const std::vector<Eigen::Vector3d>& corners, double max_angle_deg) {
  Eigen::Vector3d newell = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < corners.size(); ++k) {
    newell += corners[k].cross(corners[(k + 1) % corners.size()]);
    mean += corners[k];
  }
  if (!(newell.norm() > 0)) return {};
  mean /= static_cast<double>(corners.size());
  const double size = std::sqrt(0.5 * newell.norm());
  const double cos_max = std::cos(max_angle_deg * M_PI / 180.0);
  std::set<int> views;
  for (const WorldFace& support : supports) {
    if (-support.normal.dot(newell.normalized()) < cos_max) continue;
    if (std::abs(support.normal.dot(mean) + support.d) <=
        3.0 * support.noise + 0.05 * size) {
      views.insert(support.view);
    }
  }
  return {views.begin(), views.end()};
}

}  // namespace rangebrep::solid
