// The rangebrep Python module (issue 7): reconstruct, segment and fuse on
// numpy arrays, with the library's checks and messages. A thin layer like
// the command line: it converts, calls the library, and converts back.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "rangebrep/brep.h"
#include "rangebrep/errors.h"
#include "rangebrep/fuse.h"
#include "rangebrep/io.h"
#include "rangebrep/reconstruction.h"
#include "rangebrep/segmentation.h"
#include "rangebrep/step.h"

namespace py = pybind11;

namespace rangebrep {
namespace {

// A camera from a dict of the camera JSON's fields (scenes/FORMAT.md).
Camera CameraFromDict(const py::dict& camera) {
  const std::string text =
      py::module_::import("json").attr("dumps")(camera).cast<std::string>();
  return CameraFromJsonText(text, "camera");
}

// A 2-D numeric array as a grey image: (height, width), row-major.
GreyImage GreyFromArray(const py::array& array, const std::string& name) {
  if (array.ndim() != 2) {
    throw InputError(name, "must be a 2-D array (height, width), not " +
                               std::to_string(array.ndim()) + "-D");
  }
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'u' && kind != 'i') {
    throw InputError(
        name, std::string("must hold numbers, not dtype '") + kind + "'");
  }
  if (array.shape(0) == 0 || array.shape(1) == 0) {
    throw InputError(name, "is empty");
  }
  const auto values =
      py::array_t<double, py::array::c_style | py::array::forcecast>(array);
  GreyImage grey;
  grey.height = static_cast<int>(values.shape(0));
  grey.width = static_cast<int>(values.shape(1));
  grey.is_float = kind == 'f';
  grey.bits = static_cast<int>(8 * array.itemsize());
  grey.values.assign(values.data(), values.data() + values.size());
  return grey;
}

// The depth array (and mask) through the camera, as the files would be.
PointGrid GridFromArrays(const py::array& depth, const py::dict& camera_dict,
                         const py::object& mask) {
  const Camera camera = CameraFromDict(camera_dict);
  RangeImage image = RangeImageFromGrey(GreyFromArray(depth, "depth"), "depth");
  if (!mask.is_none()) {
    const GreyImage grey = GreyFromArray(mask.cast<py::array>(), "mask");
    if (grey.width != image.width || grey.height != image.height) {
      throw InputError("mask", "is " + std::to_string(grey.width) + "x" +
                                   std::to_string(grey.height) +
                                   " but depth is " +
                                   std::to_string(image.width) + "x" +
                                   std::to_string(image.height));
    }
    image.mask.resize(grey.values.size());
    for (size_t i = 0; i < grey.values.size(); ++i) {
      image.mask[i] = grey.values[i] != 0.0 ? 1 : 0;
    }
  }
  return UsablePointGrid(image, camera, "depth");
}

py::array_t<double> Points(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> out(
      {static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto view = out.mutable_unchecked<2>();
  for (size_t k = 0; k < points.size(); ++k) {
    for (int c = 0; c < 3; ++c) view(k, c) = points[k][c];
  }
  return out;
}

py::array_t<int64_t> Pairs(const std::vector<std::pair<int, int>>& pairs) {
  py::array_t<int64_t> out(
      {static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
  auto view = out.mutable_unchecked<2>();
  for (size_t k = 0; k < pairs.size(); ++k) {
    view(k, 0) = pairs[k].first;
    view(k, 1) = pairs[k].second;
  }
  return out;
}

std::string StemOf(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

// What reconstruct returns: the B-rep and its checked mesh.
struct PyBRep {
  BRep brep;
  PolygonMesh mesh;
  std::vector<int> face_of_polygon;
  std::vector<std::string> warnings;
  double segmentation_ms = 0.0, exact_ms = 0.0;
};

PyBRep PyReconstruct(const py::array& depth, const py::dict& camera,
                     const py::object& mask, bool triangulate) {
  PointGrid grid = GridFromArrays(depth, camera, mask);
  CheckedReconstruction checked;
  {
    py::gil_scoped_release release;
    checked = ReconstructChecked(std::move(grid), "depth", {}, triangulate);
  }
  PyBRep out;
  out.brep = std::move(checked.result.exact.brep);
  out.mesh = std::move(checked.mesh);
  out.face_of_polygon = std::move(checked.face_of_polygon);
  out.warnings = std::move(checked.warnings);
  out.segmentation_ms = checked.result.segmentation.timings.TotalMs();
  out.exact_ms = checked.result.exact.milliseconds;
  return out;
}

py::array_t<int32_t> PySegment(const py::array& depth, const py::dict& camera,
                               const py::object& mask) {
  const PointGrid grid = GridFromArrays(depth, camera, mask);
  SegmentationResult result;
  {
    py::gil_scoped_release release;
    result = SegmentPointGrid(grid);
  }
  const Segmentation& seg = result.segmentation;
  py::array_t<int32_t> labels({static_cast<py::ssize_t>(seg.height),
                               static_cast<py::ssize_t>(seg.width)});
  std::copy(seg.labels.begin(), seg.labels.end(), labels.mutable_data());
  return labels;
}

FusedSolid FuseViews(const std::string& poses, bool merge,
                     double merge_angle_deg) {
  FuseOptions options;
  options.merge_faces = merge;
  options.merge_max_angle_deg = merge_angle_deg;
  options.Check();
  const std::vector<PosedView> views = ReadPosesJson(poses);
  FusedSolid solid;
  {
    py::gil_scoped_release release;
    solid = Fuse(views, options);
  }
  if (solid.faces.empty()) {
    throw Failure(poses + ": the views' solids have nothing in common");
  }
  return solid;
}

}  // namespace
}  // namespace rangebrep

PYBIND11_MODULE(rangebrep, m) {
  using namespace rangebrep;
  m.doc() =
      "Exact boundary representations of polyhedral objects from range "
      "images (rangebrep). Coordinates are in the camera frame (fuse: the "
      "world frame).";
  m.attr("__version__") = RANGEBREP_VERSION;
  // Bad input (what the command line exits 2 for) and a job that could not
  // be done (exit 1), with the command line's messages.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<Failure>(m, "Failure", PyExc_RuntimeError);

  py::class_<BRepFace>(m, "Face")
      .def_property_readonly(
          "normal",
          [](const BRepFace& f) {
            return std::vector<double>{f.normal_cam.x(), f.normal_cam.y(),
                                       f.normal_cam.z()};
          },
          "unit outward normal n (towards the camera); n . X + d = 0")
      .def_readonly("d", &BRepFace::d)
      .def_property_readonly(
          "outer", [](const BRepFace& f) { return f.outer.vertices; },
          "outer loop, vertex indices, CCW seen from the camera")
      .def_property_readonly(
          "holes",
          [](const BRepFace& f) {
            std::vector<std::vector<int>> holes;
            for (const BRepLoop& hole : f.holes) holes.push_back(hole.vertices);
            return holes;
          },
          "inner loops, CW")
      .def_readonly("region_label", &BRepFace::region_label)
      .def_readonly("pixel_count", &BRepFace::pixel_count)
      .def_readonly("rms_residual", &BRepFace::rms_residual);

  py::class_<PyBRep>(m, "BRep", "The B-rep of a range image's visible faces")
      .def_property_readonly(
          "vertices",
          [](const PyBRep& b) {
            std::vector<Eigen::Vector3d> points;
            for (const BRepVertex& v : b.brep.vertices) {
              points.push_back(v.point_cam);
            }
            return Points(points);
          },
          "(N, 3) float64: each exact coordinate rounded once")
      .def_property_readonly(
          "vertices_exact",
          [](const PyBRep& b) {
            std::vector<std::array<std::string, 3>> exact;
            for (const BRepVertex& v : b.brep.vertices) {
              exact.push_back(v.exact_cam);
            }
            return exact;
          },
          "the exact coordinates, rationals 'p/q' (fractions.Fraction reads "
          "them)")
      .def_property_readonly("faces",
                             [](const PyBRep& b) { return b.brep.faces; })
      .def_property_readonly(
          "edges",
          [](const PyBRep& b) {
            std::vector<std::pair<int, int>> pairs;
            for (const BRepEdge& e : b.brep.edges)
              pairs.emplace_back(e.v0, e.v1);
            return Pairs(pairs);
          },
          "(E, 2) int64: each edge's vertices")
      .def_property_readonly(
          "edge_faces",
          [](const PyBRep& b) {
            std::vector<std::pair<int, int>> pairs;
            for (const BRepEdge& e : b.brep.edges) {
              pairs.emplace_back(e.face_left, e.face_right);
            }
            return Pairs(pairs);
          },
          "(E, 2) int64: the face on each side (left runs v0 to v1), -1 none")
      .def_property_readonly(
          "edge_kinds",
          [](const PyBRep& b) {
            std::vector<std::string> kinds;
            for (const BRepEdge& e : b.brep.edges) {
              kinds.push_back(EdgeKindName(e.kind));
            }
            return kinds;
          },
          "'convex', 'concave', 'jump' or 'border' per edge")
      .def_property_readonly(
          "polygons", [](const PyBRep& b) { return b.mesh.faces; },
          "the mesh's polygons (faces with holes cut into simple ones)")
      .def_readonly("warnings", &PyBRep::warnings)
      .def_readonly("segmentation_ms", &PyBRep::segmentation_ms)
      .def_readonly("exact_ms", &PyBRep::exact_ms)
      .def(
          "to_off",
          [](const PyBRep& b, const std::string& path) {
            WriteFileAtomic(path, MeshToOffText(b.mesh));
          },
          py::arg("path"))
      .def(
          "to_ply",
          [](const PyBRep& b, const std::string& path) {
            WriteFileAtomic(path, BRepToPly(b.brep, b.mesh, b.face_of_polygon));
          },
          py::arg("path"))
      .def(
          "to_step",
          [](const PyBRep& b, const std::string& path) {
            WriteFileAtomic(path, BRepToStep(b.brep, StemOf(path)));
          },
          py::arg("path"))
      .def(
          "to_json", [](const PyBRep& b) { return BRepToJson(b.brep); },
          "the B-rep as the command line's --json writes it");

  py::class_<FusedFace>(m, "FusedFace")
      .def_readonly("outer", &FusedFace::vertices)
      .def_readonly("holes", &FusedFace::holes)
      .def_readonly("seen_by", &FusedFace::seen_by)
      .def_readonly("support_of", &FusedFace::support_of);

  py::class_<FusedSolid>(m, "FusedSolid",
                         "The closed solid of several posed views")
      .def_property_readonly(
          "vertices", [](const FusedSolid& s) { return Points(s.vertices); },
          "(N, 3) float64, world frame")
      .def_readonly("vertices_exact", &FusedSolid::exact_vertices)
      .def_readonly("faces", &FusedSolid::faces)
      .def_property_readonly(
          "edges",
          [](const FusedSolid& s) {
            std::vector<std::pair<int, int>> pairs;
            for (const FusedEdge& e : s.edges) pairs.emplace_back(e.v0, e.v1);
            return Pairs(pairs);
          },
          "(E, 2) int64")
      .def_readonly("polygons", &FusedSolid::polygons)
      .def_readonly("volume", &FusedSolid::volume)
      .def(
          "to_off",
          [](const FusedSolid& s, const std::string& path) {
            WriteFileAtomic(path, MeshToOffText(s.Mesh()));
          },
          py::arg("path"))
      .def(
          "to_ply",
          [](const FusedSolid& s, const std::string& path) {
            WritePly(path, s.Mesh());
          },
          py::arg("path"))
      .def(
          "to_step",
          [](const FusedSolid& s, const std::string& path) {
            WriteFileAtomic(path, FusedSolidToStep(s, StemOf(path)));
          },
          py::arg("path"))
      .def("to_json", [](const FusedSolid& s) { return FusedSolidToJson(s); });

  m.def("reconstruct", &PyReconstruct, py::arg("depth"), py::arg("camera"),
        py::kw_only(), py::arg("mask") = py::none(),
        py::arg("triangulate") = false,
        "The exact B-rep of the visible faces of a range image.\n\n"
        "depth: (height, width) array of raw values (0, NaN: no "
        "measurement), as in a depth file; camera: dict of the camera "
        "JSON's fields; mask: optional array, nonzero = use the pixel.");
  m.def("segment", &PySegment, py::arg("depth"), py::arg("camera"),
        py::kw_only(), py::arg("mask") = py::none(),
        "The planar regions: (height, width) int32 labels, 0 = none.");
  m.def("fuse", &FuseViews, py::arg("poses"), py::kw_only(),
        py::arg("merge") = true, py::arg("merge_angle") = 3.0,
        "The closed solid of the views of a POSES.json (depth files with "
        "their cameras beside them).");
  m.def("step_available", &StepAvailable,
        "Whether this build writes STEP (OpenCASCADE).");
}
