// STEP through OpenCASCADE: the faces' topology built directly (a vertex per
// point, an edge per pair of points, shared by the faces that use it), so
// that no sewing tolerance decides what is shared.
#include "rangebrep/step.h"

#include <APIHeaderSection_MakeHeader.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepLib.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Eigen/Geometry>
#include <GProp_GProps.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <StepAP214.hxx>
#include <StepAP214_Protocol.hxx>
#include <StepBasic_Product.hxx>
#include <StepData_StepModel.hxx>
#include <StepData_StepWriter.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Wire.hxx>
#include <filesystem>
#include <gp_Pln.hxx>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include "rangebrep/errors.h"
#include "rangebrep/io.h"

namespace rangebrep {
namespace {

// OpenCASCADE's data exchange keeps its settings in globals: one conversion
// at a time (batch -j).
std::mutex& StepMutex() {
  static std::mutex mutex;
  return mutex;
}

// Its translators print progress and statistics on stdout; the command
// line's output is its own.
void SilenceMessages() {
  static const bool silenced = [] {
    Message::DefaultMessenger()->ChangePrinters().Clear();
    return true;
  }();
  (void)silenced;
}

// The plane through a loop's centroid, normal to its area vector (Newell;
// outward for a loop CCW seen from outside).
gp_Pln LoopPlane(const std::vector<Eigen::Vector3d>& points,
                 const std::vector<int>& loop) {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < loop.size(); ++k) {
    const Eigen::Vector3d& a = points[loop[k]];
    const Eigen::Vector3d& b = points[loop[(k + 1) % loop.size()]];
    normal += a.cross(b);  // twice the loop's area vector
    centroid += a;
  }
  centroid /= static_cast<double>(loop.size());
  if (normal.norm() == 0.0) {
    throw Failure("STEP: a face's loop has no area");
  }
  normal.normalize();
  return gp_Pln(gp_Pnt(centroid.x(), centroid.y(), centroid.z()),
                gp_Dir(normal.x(), normal.y(), normal.z()));
}

TopoDS_Shape BuildShape(const std::vector<Eigen::Vector3d>& points,
                        const std::vector<StepFace>& faces) {
  BRep_Builder builder;
  std::vector<TopoDS_Vertex> vertices(points.size());
  auto vertex = [&](int k) -> const TopoDS_Vertex& {
    if (vertices[k].IsNull()) {
      vertices[k] = BRepBuilderAPI_MakeVertex(
          gp_Pnt(points[k].x(), points[k].y(), points[k].z()));
    }
    return vertices[k];
  };
  // Each edge runs from its smaller vertex to its larger one; a loop going
  // the other way uses it reversed. uses: faces per edge, for closedness.
  std::map<std::pair<int, int>, std::pair<TopoDS_Edge, int>> edges;
  TopoDS_Shell shell;
  builder.MakeShell(shell);
  for (const StepFace& face : faces) {
    if (face.loops.empty() || face.loops[0].size() < 3) {
      throw Failure("STEP: a face without an outer loop");
    }
    for (const std::vector<int>& loop : face.loops) {
      for (int k : loop) {
        if (k < 0 || k >= static_cast<int>(points.size())) {
          throw Failure("STEP: a loop with a bad vertex index");
        }
      }
    }
    const gp_Pln plane = LoopPlane(points, face.loops[0]);
    TopoDS_Face out;
    for (size_t l = 0; l < face.loops.size(); ++l) {
      const std::vector<int>& loop = face.loops[l];
      TopoDS_Wire wire;
      builder.MakeWire(wire);
      for (size_t k = 0; k < loop.size(); ++k) {
        const int a = loop[k], b = loop[(k + 1) % loop.size()];
        if (a == b) throw Failure("STEP: a loop repeats a vertex");
        auto found = edges.find({std::min(a, b), std::max(a, b)});
        if (found == edges.end()) {
          const TopoDS_Edge edge = BRepBuilderAPI_MakeEdge(
              vertex(std::min(a, b)), vertex(std::max(a, b)));
          found = edges
                      .emplace(std::make_pair(std::min(a, b), std::max(a, b)),
                               std::make_pair(edge, 0))
                      .first;
        }
        ++found->second.second;
        builder.Add(wire, a < b ? found->second.first
                                : TopoDS::Edge(found->second.first.Reversed()));
      }
      wire.Closed(true);
      if (l == 0) {
        BRepBuilderAPI_MakeFace make(plane, wire, Standard_True);
        if (!make.IsDone()) throw Failure("STEP: a face could not be made");
        out = make.Face();
      } else {
        builder.Add(out, wire);
      }
    }
    builder.Add(shell, out);
  }
  bool closed = !edges.empty();
  for (const auto& [pair, edge] : edges) closed = closed && edge.second == 2;
  // Curves of the edges in each face's plane, for readers that want them.
  BRepLib::BuildCurves3d(shell);
  for (TopExp_Explorer it(shell, TopAbs_FACE); it.More(); it.Next()) {
    const TopoDS_Face& face = TopoDS::Face(it.Current());
    for (TopExp_Explorer e(face, TopAbs_EDGE); e.More(); e.Next()) {
      BRepLib::BuildPCurveForEdgeOnPlane(TopoDS::Edge(e.Current()), face);
    }
  }
  if (!closed) return shell;
  shell.Closed(true);
  TopoDS_Solid solid;
  builder.MakeSolid(solid);
  builder.Add(solid, shell);
  return solid;
}

// The STEP text of a shape. Reals are written with 17 significant digits,
// so each coordinate reads back as the double it was (OpenCASCADE's
// default keeps 13).
std::string WriteStep(const TopoDS_Shape& shape, const std::string& name) {
  STEPControl_Writer writer;
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  Interface_Static::SetCVal("write.step.product.name", name.c_str());
  if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone) {
    throw Failure("STEP: OpenCASCADE could not translate the shape");
  }
  const Handle(StepData_StepModel) model = writer.Model();
  // OpenCASCADE numbers each product it makes in the process ("box 4"):
  // the product is named as the file is, run after run.
  const Handle(TCollection_HAsciiString) product_name =
      new TCollection_HAsciiString(name.c_str());
  for (int k = 1; k <= model->NbEntities(); ++k) {
    const Handle(StepBasic_Product) product =
        Handle(StepBasic_Product)::DownCast(model->Value(k));
    if (!product.IsNull()) {
      product->SetId(product_name);
      product->SetName(product_name);
    }
  }
  APIHeaderSection_MakeHeader header(model);
  header.SetName(new TCollection_HAsciiString(name.c_str()));
  header.SetTimeStamp(new TCollection_HAsciiString("2000-01-01T00:00:00"));
  header.SetAuthorValue(1, new TCollection_HAsciiString(""));
  header.SetOriginatingSystem(new TCollection_HAsciiString("rangebrep"));
  StepData_StepWriter step(model);
  step.FloatWriter().SetFormat("%.16E");
  step.SendModel(StepAP214::Protocol());
  std::ostringstream out;
  if (!step.Print(out)) {
    throw Failure("STEP: OpenCASCADE could not write the file");
  }
  return out.str();
}

}  // namespace

bool StepAvailable() { return true; }

std::string FacesToStep(const std::vector<Eigen::Vector3d>& vertices,
                        const std::vector<StepFace>& faces,
                        const std::string& name) {
  const std::lock_guard<std::mutex> lock(StepMutex());
  SilenceMessages();
  try {
    return WriteStep(BuildShape(vertices, faces), name);
  } catch (const Standard_Failure& e) {
    throw Failure(std::string("STEP: OpenCASCADE failed: ") +
                  e.GetMessageString());
  }
}

StepContents ReadStepContents(const std::string& path) {
  const std::lock_guard<std::mutex> lock(StepMutex());
  SilenceMessages();
  StepContents contents;
  try {
    STEPControl_Reader reader;
    if (!std::filesystem::is_regular_file(path) ||
        reader.ReadFile(path.c_str()) != IFSelect_RetDone) {
      throw InputError(path, "not a STEP file OpenCASCADE can read");
    }
    reader.TransferRoots();
    const TopoDS_Shape shape = reader.OneShape();
    TopTools_IndexedMapOfShape map;
    auto count = [&](TopAbs_ShapeEnum type) {
      map.Clear();
      TopExp::MapShapes(shape, type, map);
      return map.Extent();
    };
    contents.faces = count(TopAbs_FACE);
    contents.edges = count(TopAbs_EDGE);
    contents.vertices = count(TopAbs_VERTEX);
    contents.solids = count(TopAbs_SOLID);
    contents.shells = count(TopAbs_SHELL);  // map keeps the shells
    for (int k = 1; k <= map.Extent(); ++k) {
      contents.closed_shells += BRep_Tool::IsClosed(map(k));
    }
    contents.valid = !shape.IsNull() && BRepCheck_Analyzer(shape).IsValid();
    GProp_GProps volume, area;
    if (contents.solids > 0) {
      BRepGProp::VolumeProperties(shape, volume);
      contents.volume = volume.Mass();
    }
    BRepGProp::SurfaceProperties(shape, area);
    contents.area = area.Mass();
  } catch (const Standard_Failure& e) {
    throw InputError(path, std::string("OpenCASCADE failed to read it: ") +
                               e.GetMessageString());
  }
  return contents;
}

}  // namespace rangebrep
