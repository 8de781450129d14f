// Rendering a scene and its ground truth: labels, planes, visible corners.
#include "rangebrep/synth.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "rangebrep/errors.h"
#include "rangebrep/render.h"
#include "synth/noise.h"
#include "synth/plane2d.h"

namespace rangebrep {
namespace {

// World to camera frame: X_cam = R^T (X_world - t).
std::vector<Polyhedron> ToCamera(const Scene& scene) {
  const Eigen::Matrix3d rt = scene.camera_rotation.transpose();
  std::vector<Polyhedron> out;
  for (const Polyhedron& p : scene.objects) {
    out.push_back(TransformPolyhedron(p, rt, -rt * scene.camera_position));
  }
  return out;
}

// A face ready for ray tests: its plane and its loops in plane coordinates.
struct FaceGeometry {
  int object = 0;
  int face = 0;
  Eigen::Vector3d n;
  double d = 0.0;
  std::vector<std::vector<Eigen::Vector2d>> loops;
};

std::vector<Eigen::Vector3d> Points(const Polyhedron& p,
                                    const std::vector<int>& loop) {
  std::vector<Eigen::Vector3d> out;
  for (int i : loop) out.push_back(p.vertices[i]);
  return out;
}

std::vector<FaceGeometry> Geometry(const std::vector<Polyhedron>& objects) {
  std::vector<FaceGeometry> out;
  for (size_t o = 0; o < objects.size(); ++o) {
    const Polyhedron& p = objects[o];
    for (size_t f = 0; f < p.faces.size(); ++f) {
      FaceGeometry g;
      g.object = static_cast<int>(o);
      g.face = static_cast<int>(f);
      const Eigen::Vector4d plane = FacePlane(p, static_cast<int>(f));
      g.n = plane.head<3>();
      g.d = plane.w();
      g.loops.push_back(ProjectToPlane(Points(p, p.faces[f].outer), g.n));
      for (const auto& h : p.faces[f].holes) {
        g.loops.push_back(ProjectToPlane(Points(p, h), g.n));
      }
      out.push_back(std::move(g));
    }
  }
  return out;
}

// True when the segment from the sensor to x (along the pixel ray) crosses
// face g before reaching x.
bool Blocks(const Camera& camera, const FaceGeometry& g,
            const Eigen::Vector3d& x) {
  // Points on the segment: origin + s (x - origin), s in (0, 1).
  const Eigen::Vector3d origin = camera.IsPinhole()
                                     ? Eigen::Vector3d::Zero()
                                     : Eigen::Vector3d(x.x(), x.y(), 0.0);
  const Eigen::Vector3d dir = x - origin;
  const double denom = g.n.dot(dir);
  if (denom == 0.0) return false;
  const double s = -(g.n.dot(origin) + g.d) / denom;
  if (!(s > 1e-12 && s < 1.0 - 1e-9)) return false;
  return InsideLoops(ProjectPoint(origin + s * dir, g.n), g.loops);
}

std::vector<VisibleCorner> FindCorners(const SynthResult& r,
                                       const std::vector<int>& face_base,
                                       const std::vector<int>& pixels) {
  const std::vector<FaceGeometry> geometry = Geometry(r.objects);
  std::vector<VisibleCorner> corners;
  for (size_t o = 0; o < r.objects.size(); ++o) {
    const Polyhedron& p = r.objects[o];
    std::vector<std::vector<int>> incident(p.vertices.size());
    for (size_t f = 0; f < p.faces.size(); ++f) {
      for (int v : p.faces[f].outer) incident[v].push_back(f);
      for (const auto& h : p.faces[f].holes) {
        for (int v : h) incident[v].push_back(f);
      }
    }
    for (size_t v = 0; v < p.vertices.size(); ++v) {
      const Eigen::Vector3d& x = p.vertices[v];
      if (!(x.z() > 0.0)) continue;
      const Eigen::Vector2d uv = r.camera.Project(x);
      if (!uv.allFinite() || !r.camera.Contains(uv)) continue;
      VisibleCorner c;
      c.object = static_cast<int>(o);
      c.vertex = static_cast<int>(v);
      c.xyz = x;
      c.uv = uv;
      for (int f : incident[v]) {
        const int global = face_base[o] + f;
        if (pixels[global] > 0) c.labels.push_back(global + 1);
      }
      // A corner none of whose faces is seen cannot be found in the image.
      if (c.labels.empty()) continue;
      std::sort(c.labels.begin(), c.labels.end());
      bool hidden = false;
      for (const FaceGeometry& g : geometry) {
        if (g.object == static_cast<int>(o) &&
            std::count(incident[v].begin(), incident[v].end(), g.face)) {
          continue;
        }
        if (Blocks(r.camera, g, x)) {
          hidden = true;
          break;
        }
      }
      if (!hidden) corners.push_back(std::move(c));
    }
  }
  return corners;
}

std::vector<uint8_t> MakeMask(const SceneMask& mask, const Camera& camera,
                              const std::vector<Polyhedron>& objects,
                              const std::vector<int>& face,
                              const std::vector<int>& face_object) {
  const int w = camera.width, h = camera.height;
  std::vector<uint8_t> out(static_cast<size_t>(w) * h, 0);
  if (mask.kind == SceneMask::Kind::kRect) {
    for (int v = std::max(0, mask.v0); v <= std::min(h - 1, mask.v1); ++v) {
      for (int u = std::max(0, mask.u0); u <= std::min(w - 1, mask.u1); ++u) {
        out[static_cast<size_t>(v) * w + u] = 255;
      }
    }
    return out;
  }
  std::vector<uint8_t> chosen(objects.size(), mask.names.empty());
  for (size_t o = 0; o < objects.size(); ++o) {
    for (const std::string& name : mask.names) {
      if (objects[o].name == name) chosen[o] = 1;
    }
  }
  for (size_t i = 0; i < out.size(); ++i) {
    if (face[i] >= 0 && chosen[face_object[face[i]]]) out[i] = 255;
  }
  // Square dilation, rows then columns.
  const int r = mask.dilate;
  if (r == 0) return out;
  std::vector<uint8_t> tmp(out.size(), 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      uint8_t m = 0;
      for (int k = std::max(0, u - r); k <= std::min(w - 1, u + r) && !m; ++k) {
        m = out[static_cast<size_t>(v) * w + k];
      }
      tmp[static_cast<size_t>(v) * w + u] = m;
    }
  }
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      uint8_t m = 0;
      for (int k = std::max(0, v - r); k <= std::min(h - 1, v + r) && !m; ++k) {
        m = tmp[static_cast<size_t>(k) * w + u];
      }
      out[static_cast<size_t>(v) * w + u] = m;
    }
  }
  return out;
}

}  // namespace

void SynthOptions::Check() const {
  if (seed < -1) {
    throw std::invalid_argument("synth option seed must be >= 0 (or -1)");
  }
}

void CheckScene(const Scene& scene) {
  auto fail = [&](const std::string& problem) {
    throw InputError(scene.path, problem);
  };
  try {
    scene.camera.Check();
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  const Eigen::Matrix3d& r = scene.camera_rotation;
  if (!r.allFinite() || !scene.camera_position.allFinite() ||
      (r * r.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      r.determinant() < 0) {
    fail("camera pose: not a rotation and a finite position");
  }
  if (scene.objects.empty()) fail("no objects");
  size_t faces = 0;
  const std::vector<Polyhedron> cam = ToCamera(scene);
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const std::string name =
        "objects[" + std::to_string(o) + "] '" + scene.objects[o].name + "'";
    try {
      CheckPolyhedron(scene.objects[o]);
    } catch (const std::invalid_argument& e) {
      fail(name + ": " + e.what());
    }
    faces += scene.objects[o].faces.size();
    double z_max = -std::numeric_limits<double>::infinity();
    for (const auto& v : cam[o].vertices) z_max = std::max(z_max, v.z());
    if (!(z_max > 0.0)) {
      fail(name + " is behind the camera (every vertex has Z <= 0 in the " +
           "camera frame)");
    }
  }
  if (faces > 65535) fail("more than 65535 faces do not fit a labels image");
  const SceneNoise& n = scene.noise;
  if (!(n.sigma >= 0 && n.sigma_z2 >= 0 && std::isfinite(n.sigma) &&
        std::isfinite(n.sigma_z2) && n.dropout >= 0 && n.dropout <= 1 &&
        n.mixed >= 0 && n.mixed <= 1)) {
    fail("noise: sigma and sigma_z2 must be >= 0, dropout and mixed in [0, 1]");
  }
  if (scene.mask.kind == SceneMask::Kind::kObjects && scene.mask.dilate < 0) {
    fail("mask: dilate must not be negative");
  }
}

SynthResult RenderScene(const Scene& scene, const SynthOptions& options) {
  options.Check();
  CheckScene(scene);
  SynthResult r;
  r.camera = scene.camera;
  r.noise = options.add_noise ? scene.noise : SceneNoise{};
  r.mask = scene.mask;
  r.objects = ToCamera(scene);
  r.width = scene.camera.width;
  r.height = scene.camera.height;

  // Every face of every object, numbered consecutively in scene order.
  std::vector<RenderFace> faces;
  std::vector<int> face_base, face_object;
  for (size_t o = 0; o < r.objects.size(); ++o) {
    const Polyhedron& p = r.objects[o];
    face_base.push_back(static_cast<int>(faces.size()));
    for (const PolyFace& f : p.faces) {
      RenderFace rf;
      rf.loops.push_back(Points(p, f.outer));
      for (const auto& h : f.holes) rf.loops.push_back(Points(p, h));
      faces.push_back(std::move(rf));
      face_object.push_back(static_cast<int>(o));
    }
  }
  r.face_count = static_cast<int>(faces.size());
  RenderOptions render_options;
  render_options.front_faces_only = true;
  const RenderResult rendered =
      RenderFaces(faces, scene.camera, render_options);
  r.true_depth = rendered.depth;

  const uint64_t seed =
      options.seed >= 0 ? static_cast<uint64_t>(options.seed) : scene.seed;
  const DepthImage image =
      MakeDepthImage(scene.camera, rendered.depth, rendered.face, r.noise,
                     options.add_noise, seed);
  r.depth_raw = image.raw;
  // Labels are the true faces; dropped pixels keep theirs (as the shared
  // scene set does), pixels beyond the sensor's range have none.
  r.labels.assign(rendered.face.size(), 0);
  std::vector<int> pixels(faces.size(), 0);
  for (size_t i = 0; i < rendered.face.size(); ++i) {
    const int f = rendered.face[i];
    if (f < 0 || image.lost[i]) continue;
    r.labels[i] = static_cast<uint16_t>(f + 1);
    ++pixels[f];
  }
  for (size_t f = 0; f < faces.size(); ++f) {
    if (pixels[f] == 0) continue;
    FaceLabel l;
    l.label = static_cast<int>(f) + 1;
    l.object = face_object[f];
    l.face = static_cast<int>(f) - face_base[l.object];
    l.plane = FacePlane(r.objects[l.object], l.face);
    l.pixels = pixels[f];
    r.face_labels.push_back(l);
  }
  r.visible_corners = FindCorners(r, face_base, pixels);
  if (scene.mask.kind != SceneMask::Kind::kNone) {
    r.mask_image = MakeMask(scene.mask, scene.camera, r.objects, rendered.face,
                            face_object);
  }
  return r;
}

}  // namespace rangebrep
