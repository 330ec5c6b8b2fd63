#include "geometry/cad_reader.h"

#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Tool.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace condor {
namespace {

// OpenCASCADE prints statistics to stdout through its default messenger. Called in the reader
// process, whose settings (this and Interface_Static's) end with it.
void silence_messenger() {
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
}

// Transfer what `reader` read into one shape; the readers convert to the session unit, set to
// millimetres here.
TopoDS_Shape transfer(XSControl_Reader& reader, IFSelect_ReturnStatus status,
                      const std::string& label) {
  if (status != IFSelect_RetDone)
    throw InvalidInput(label + ": cannot read the CAD file (not valid STEP/IGES, or damaged)");
  if (reader.TransferRoots() == 0 || reader.NbShapes() == 0)
    throw InvalidInput(label + ": the CAD file holds no shape");
  TopoDS_Shape shape = reader.OneShape();
  if (shape.IsNull()) throw InvalidInput(label + ": the CAD file holds no shape");
  return shape;
}

// Triangles of every face of `part`, in µm, not welded; faces wound by their orientation.
TriangleMesh triangles_of(const TopoDS_Shape& part, const std::string& label) {
  std::vector<double> xyz;
  std::vector<int> tri;
  int face_no = 0;
  for (TopExp_Explorer ex(part, TopAbs_FACE); ex.More(); ex.Next()) {
    ++face_no;
    const TopoDS_Face& face = TopoDS::Face(ex.Current());
    TopLoc_Location loc;
    const Handle(Poly_Triangulation) t = BRep_Tool::Triangulation(face, loc);
    if (t.IsNull() || t->NbTriangles() == 0)
      throw InvalidInput(label + ": face " + std::to_string(face_no) +
                         " does not tessellate (a damaged or degenerate surface)");
    const gp_Trsf xf = loc.Transformation();
    const int base = int(xyz.size() / 3);
    for (int i = 1; i <= t->NbNodes(); ++i) {
      const gp_Pnt p = t->Node(i).Transformed(xf);
      for (double c : {p.X(), p.Y(), p.Z()}) {
        if (!std::isfinite(c)) throw InvalidInput(label + ": a coordinate is not finite");
        xyz.push_back(c * 1000.0);  // mm -> µm
      }
    }
    const bool reversed = face.Orientation() == TopAbs_REVERSED;
    for (int i = 1; i <= t->NbTriangles(); ++i) {
      int a = 0, b = 0, c = 0;
      t->Triangle(i).Get(a, b, c);
      if (reversed) std::swap(b, c);
      for (int v : {a, b, c}) {
        if (v < 1 || v > t->NbNodes()) throw InvalidInput(label + ": a triangle has no node");
        tri.push_back(base + v - 1);
      }
    }
  }
  TriangleMesh m;
  m.vertices.resize(Eigen::Index(xyz.size() / 3), 3);
  for (std::size_t i = 0; i < xyz.size(); ++i)
    m.vertices(Eigen::Index(i / 3), Eigen::Index(i % 3)) = xyz[i];
  m.faces.resize(Eigen::Index(tri.size() / 3), 3);
  for (std::size_t i = 0; i < tri.size(); ++i)
    m.faces(Eigen::Index(i / 3), Eigen::Index(i % 3)) = tri[i];
  return m;
}

std::vector<TriangleMesh> tessellate(const TopoDS_Shape& shape, const CadTessellation& tess,
                                     const std::string& label) {
  if (!(tess.chord_um > 0.0) || !(tess.angle_rad > 0.0))
    throw InvalidInput(label + ": tessellation tolerances must be positive");
  BRepMesh_IncrementalMesh mesher(shape, tess.chord_um / 1000.0, false, tess.angle_rad, false);
  if (!mesher.IsDone()) throw InvalidInput(label + ": the CAD shape does not tessellate");
  // One part per solid; a file of bare shells or faces (a surface model) gives its shells.
  std::vector<TopoDS_Shape> shapes;
  for (TopExp_Explorer ex(shape, TopAbs_SOLID); ex.More(); ex.Next())
    shapes.push_back(ex.Current());
  if (shapes.empty())
    for (TopExp_Explorer ex(shape, TopAbs_SHELL); ex.More(); ex.Next())
      shapes.push_back(ex.Current());
  if (shapes.empty()) shapes.push_back(shape);
  std::vector<TriangleMesh> parts;
  for (std::size_t p = 0; p < shapes.size(); ++p)
    parts.push_back(triangles_of(shapes[p], label + ", solid " + std::to_string(p + 1)));
  return parts;
}

TopoDS_Shape read_shape(const CadReadRequest& r) {
  const std::string label = r.label;
  if (r.file != nullptr && r.step) {
    STEPControl_Reader reader;
    return transfer(reader, reader.ReadFile(r.file), label);
  }
  if (r.file != nullptr) {
    IGESControl_Reader reader;
    return transfer(reader, reader.ReadFile(r.file), label);
  }
  std::istringstream in{std::string(r.bytes, r.size)};
  STEPControl_Reader reader;
  return transfer(reader, reader.ReadStream(r.label, in), label);
}

}  // namespace
}  // namespace condor

extern "C" void condor_read_cad(const condor::CadReadRequest* request,
                                std::vector<condor::TriangleMesh>* parts) {
  using namespace condor;
  const std::string label = request->label;
  silence_messenger();
  try {
    Interface_Static::SetCVal("xstep.cascade.unit", "MM");
    *parts = tessellate(read_shape(*request), request->tess, label);
  } catch (const Standard_Failure& e) {
    const char* why = e.GetMessageString();
    throw InvalidInput(label + ": cannot read the CAD file (OpenCASCADE: " +
                       std::string(why && *why ? why : e.DynamicType()->Name()) + ")");
  }
}
