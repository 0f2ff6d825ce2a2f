// Tumbler - VTK XML output (see vtk_output.h).
#include "tumbler/coupling/io/vtk_output.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <locale>
#include <map>
#include <sstream>
#include <stdexcept>

namespace tumbler::coupling::io {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::runtime_error("VTK output '" + path + "': " + why);
}

// Moves the finished `path + ".partial"` to `path`.
void commit(const std::string& path, const std::string& partial) {
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(partial.c_str());
    fail(path, "cannot rename " + partial + ": " + why);
  }
}

// Collects VTK's error and warning messages of one writer (an object with
// an ErrorEvent observer reports to it instead of printing), so they end up
// in the exception.
class CollectMessages : public vtkCommand {
 public:
  static CollectMessages* New() { return new CollectMessages; }
  void Execute(vtkObject*, unsigned long, void* data) override {
    if (!data)
      return;
    std::string msg = static_cast<const char*>(data);
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' '))
      msg.pop_back();
    // VTK prefixes "ERROR: In file, line N\nclass (address): "; keep the last line.
    const std::size_t nl = msg.find_last_of('\n');
    if (nl != std::string::npos)
      msg = msg.substr(nl + 1);
    const std::size_t prefix = msg.find("): ");
    if (prefix != std::string::npos)
      msg = msg.substr(prefix + 3);
    if (!keep)
      return;
    if (!text.empty())
      text += "; ";
    text += msg;
  }
  std::string text;
  bool keep = true;
};

void write_polydata(const std::string& path, vtkPolyData* data) {
  if (path.empty())
    throw std::runtime_error("VTK output: empty file name");
  const std::string partial = path + ".partial";
  vtkNew<vtkXMLPolyDataWriter> writer;
  vtkNew<CollectMessages> messages;
  writer->AddObserver(vtkCommand::ErrorEvent, messages);
  writer->AddObserver(vtkCommand::WarningEvent, messages);
  // The pipeline's own report of the failure only repeats it (with a dump
  // of the request): silenced.
  vtkNew<CollectMessages> discard;
  discard->keep = false;
  if (vtkExecutive* exec = writer->GetExecutive()) {
    exec->AddObserver(vtkCommand::ErrorEvent, discard);
  }
  writer->SetFileName(partial.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetHeaderTypeToUInt64();
  writer->SetCompressorTypeToZLib();
  const int ok = writer->Write();
  if (ok != 1 || writer->GetErrorCode() != 0) {
    std::remove(partial.c_str());
    fail(path, "vtkXMLPolyDataWriter failed to write " + partial +
                   (messages->text.empty() ? std::string() : ": " + messages->text));
  }
  commit(path, partial);
}

template <class T>
void check_size(const std::string& path, const char* name, const std::vector<T>& v, std::size_t n) {
  if (!v.empty() && v.size() != n) {
    fail(path, std::string("'") + name + "' has " + std::to_string(v.size()) + " entries for " +
                   std::to_string(n) + " particles");
  }
}

vtkSmartPointer<vtkPoints> make_points(const std::vector<std::array<double, 3>>& xyz) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(xyz.size()));
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    points->SetPoint(static_cast<vtkIdType>(i), xyz[i].data());
  }
  return points;
}

vtkSmartPointer<vtkDoubleArray> make_scalars(const char* name,
                                             const std::vector<double>& v,
                                             double scale = 1.0) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    a->SetValue(static_cast<vtkIdType>(i), scale * v[i]);
  return a;
}

vtkSmartPointer<vtkIntArray> make_ints(const char* name, const std::vector<int>& v) {
  auto a = vtkSmartPointer<vtkIntArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

// The shortest decimal form that reads back as `value` (0.05, not
// 0.050000000000000003).
std::string shortest(double value) {
  std::string text;
  for (int digits = 6; digits <= 17; ++digits) {
    std::ostringstream s;
    s.imbue(std::locale::classic());
    s.precision(digits);
    s << value;
    text = s.str();
    std::istringstream back(text);
    back.imbue(std::locale::classic());
    double parsed = 0.0;
    if ((back >> parsed) && parsed == value)
      break;
  }
  return text;
}

}  // namespace

void write_particles_vtp(const std::string& path, const ParticleFrame& frame) {
  const std::size_t n = frame.position.size();
  check_size(path, "velocity", frame.velocity, n);
  check_size(path, "radius", frame.radius, n);
  check_size(path, "material", frame.material, n);
  check_size(path, "id", frame.id, n);

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(make_points(frame.position));

  // One vertex cell per point: offsets 0..n, connectivity 0..n-1.
  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> connectivity;
  offsets->SetNumberOfTuples(static_cast<vtkIdType>(n + 1));
  connectivity->SetNumberOfTuples(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i <= n; ++i)
    offsets->SetValue(static_cast<vtkIdType>(i), static_cast<vtkIdType>(i));
  for (std::size_t i = 0; i < n; ++i)
    connectivity->SetValue(static_cast<vtkIdType>(i), static_cast<vtkIdType>(i));
  vtkNew<vtkCellArray> verts;
  verts->SetData(offsets, connectivity);
  poly->SetVerts(verts);

  vtkPointData* pd = poly->GetPointData();
  if (!frame.velocity.empty()) {
    vtkNew<vtkDoubleArray> v;
    v->SetName("velocity");
    v->SetNumberOfComponents(3);
    v->SetNumberOfTuples(static_cast<vtkIdType>(n));
    for (std::size_t i = 0; i < n; ++i)
      v->SetTypedTuple(static_cast<vtkIdType>(i), frame.velocity[i].data());
    pd->AddArray(v);
    pd->SetActiveVectors("velocity");
  }
  if (!frame.radius.empty()) {
    pd->AddArray(make_scalars("radius", frame.radius));
    pd->AddArray(make_scalars("diameter", frame.radius, 2.0));
    pd->SetActiveScalars("diameter");
  }
  if (!frame.material.empty())
    pd->AddArray(make_ints("material", frame.material));
  if (!frame.id.empty())
    pd->AddArray(make_ints("id", frame.id));
  for (const auto& [name, values] : frame.scalars) {
    check_size(path, name.c_str(), values, n);
    pd->AddArray(make_scalars(name.c_str(), values));
  }

  write_polydata(path, poly);
}

void write_surface_vtp(
    const std::string& path,
    const std::vector<std::array<double, 3>>& vertices,
    const std::vector<std::array<int, 3>>& triangles,
    const std::vector<std::pair<std::string, std::vector<double>>>& cell_scalars) {
  const std::size_t nv = vertices.size();
  const std::size_t nt = triangles.size();
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k : triangles[t]) {
      if (k < 0 || static_cast<std::size_t>(k) >= nv) {
        fail(path, "triangle " + std::to_string(t) + " refers to vertex " + std::to_string(k) +
                       " of " + std::to_string(nv));
      }
    }
  }
  for (const auto& [name, values] : cell_scalars) {
    if (name.empty())
      fail(path, "cell array without a name");
    if (values.size() != nt) {
      fail(path, "cell array '" + name + "' has " + std::to_string(values.size()) + " values for " +
                     std::to_string(nt) + " triangles");
    }
  }

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(make_points(vertices));

  vtkNew<vtkIdTypeArray> offsets;
  vtkNew<vtkIdTypeArray> connectivity;
  offsets->SetNumberOfTuples(static_cast<vtkIdType>(nt + 1));
  connectivity->SetNumberOfTuples(static_cast<vtkIdType>(3 * nt));
  for (std::size_t t = 0; t <= nt; ++t)
    offsets->SetValue(static_cast<vtkIdType>(t), static_cast<vtkIdType>(3 * t));
  for (std::size_t t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      connectivity->SetValue(static_cast<vtkIdType>(3 * t + k), triangles[t][k]);
    }
  }
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, connectivity);
  poly->SetPolys(polys);

  vtkCellData* cd = poly->GetCellData();
  for (const auto& [name, values] : cell_scalars) {
    cd->AddArray(make_scalars(name.c_str(), values));
  }
  write_polydata(path, poly);
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& frames) {
  if (path.empty())
    throw std::runtime_error("VTK output: empty .pvd file name");
  std::error_code ec;
  fs::path folder = fs::absolute(fs::path(path), ec).parent_path();

  std::ostringstream xml;
  xml.imbue(std::locale::classic());
  xml << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <Collection>\n";
  std::map<double, int> parts;
  for (const auto& [time, file] : frames) {
    if (file.empty())
      fail(path, "frame without a file name");
    std::string name = file;
    const fs::path p(file);
    if (p.is_absolute() && !ec) {
      const fs::path rel = p.lexically_relative(folder);
      if (!rel.empty())
        name = rel.generic_string();
    }
    const int part = parts[time]++;
    xml << "    <DataSet timestep=\"" << shortest(time) << "\" group=\"\" part=\"" << part
        << "\" file=\"" << xml_escape(name) << "\"/>\n";
  }
  xml << "  </Collection>\n"
      << "</VTKFile>\n";

  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out)
      fail(path, "cannot create " + partial + ": " + std::strerror(errno));
    out << xml.str();
    out.flush();
    if (!out) {
      out.close();
      std::remove(partial.c_str());
      fail(path, "cannot write " + partial);
    }
  }
  commit(path, partial);
}

}  // namespace tumbler::coupling::io
