#include "tumbler/meshes/hex_mesh_vtu.h"

#include <array>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "hex_cell_geometry.h"

namespace tumbler::meshes {
namespace {

/// One unstructured grid: points, cells of one VTK type, and integer cell data arrays.
struct Grid {
  const std::vector<std::array<double, 3>>* points = nullptr;
  std::vector<std::uint32_t> connectivity;
  std::size_t nodes_per_cell = 0;
  int vtk_type = 0;
  std::vector<std::pair<const char*, std::vector<std::int32_t>>> cell_data;
};

void write_grid(const Grid& g, const std::string& path) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    if (!out)
      throw std::runtime_error("VTU file '" + path + "': cannot open '" + partial +
                               "' for writing");
    out.precision(17);
    const std::size_t cells = g.nodes_per_cell ? g.connectivity.size() / g.nodes_per_cell : 0;
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt64\">\n"
        << "<UnstructuredGrid>\n"
        << "<Piece NumberOfPoints=\"" << g.points->size() << "\" NumberOfCells=\"" << cells
        << "\">\n"
        << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& p : *g.points)
      out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    out << "</DataArray>\n</Points>\n<Cells>\n"
        << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t c = 0; c < cells; ++c) {
      for (std::size_t v = 0; v < g.nodes_per_cell; ++v)
        out << g.connectivity[c * g.nodes_per_cell + v] << (v + 1 < g.nodes_per_cell ? ' ' : '\n');
    }
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t c = 0; c < cells; ++c)
      out << (c + 1) * g.nodes_per_cell << '\n';
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t c = 0; c < cells; ++c)
      out << g.vtk_type << '\n';
    out << "</DataArray>\n</Cells>\n<CellData>\n";
    for (const auto& [name, values] : g.cell_data) {
      out << "<DataArray type=\"Int32\" Name=\"" << name << "\" format=\"ascii\">\n";
      for (std::int32_t x : values)
        out << x << '\n';
      out << "</DataArray>\n";
    }
    out << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    out.close();
    if (!out) {
      std::remove(partial.c_str());
      throw std::runtime_error("VTU file '" + path + "': writing '" + partial + "' failed");
    }
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    throw std::runtime_error("VTU file '" + path + "': cannot rename '" + partial + "' to it");
  }
}

}  // namespace

void write_hex_mesh_vtu(const HexMesh& mesh, const std::string& path) {
  Grid g;
  g.points = &mesh.vertices;
  g.nodes_per_cell = 8;
  g.vtk_type = 12;  // VTK_HEXAHEDRON
  g.connectivity.reserve(8 * mesh.cells.size());
  for (const auto& cell : mesh.cells) {
    for (std::uint8_t v : detail::kHexToGmsh)
      g.connectivity.push_back(cell[v]);
  }
  std::vector<std::int32_t> material(mesh.cell_material.size());
  for (std::size_t c = 0; c < material.size(); ++c)
    material[c] = static_cast<std::int32_t>(mesh.cell_material[c]);
  g.cell_data.push_back({"material", std::move(material)});
  g.cell_data.push_back({"lifter", mesh.cell_lifter});
  write_grid(g, path);
}

void write_boundary_vtu(const HexMesh& mesh, const std::string& path) {
  std::vector<std::array<double, 3>> points;
  std::unordered_map<std::uint32_t, std::uint32_t> index;
  Grid g;
  g.points = &points;
  g.nodes_per_cell = 4;
  g.vtk_type = 9;  // VTK_QUAD
  std::vector<std::int32_t> boundary, part, lifter;
  for (const BoundaryFace& f : mesh.faces) {
    for (std::uint8_t v : detail::kQuadToCyclic) {
      const auto [it, added] =
          index.emplace(f.vertices[v], static_cast<std::uint32_t>(points.size()));
      if (added)
        points.push_back(mesh.vertices.at(f.vertices[v]));
      g.connectivity.push_back(it->second);
    }
    boundary.push_back(static_cast<std::int32_t>(f.boundary));
    part.push_back(f.part);
    lifter.push_back(f.lifter);
  }
  g.cell_data.push_back({"boundary", std::move(boundary)});
  g.cell_data.push_back({"part", std::move(part)});
  g.cell_data.push_back({"lifter", std::move(lifter)});
  write_grid(g, path);
}

}  // namespace tumbler::meshes
