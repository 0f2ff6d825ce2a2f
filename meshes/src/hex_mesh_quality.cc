#include "tumbler/meshes/hex_mesh_quality.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "hex_cell_geometry.h"

namespace tumbler::meshes {
namespace {

using detail::Vec3;

// The twelve edges of a lexicographic hex: four along each of i, j, k.
constexpr std::uint8_t kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                        {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

/// Volume of a trilinear hex: det J is at most quadratic in each reference coordinate, so the
/// 2-point Gauss rule per direction integrates it exactly.
double hex_volume(const std::array<Vec3, 8>& x) {
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  double vol = 0.0;
  for (double a : g) {
    for (double b : g) {
      for (double c : g) {
        const double p[3] = {a, b, c};
        Vec3 d[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
        for (int v = 0; v < 8; ++v) {
          const int bit[3] = {v & 1, (v >> 1) & 1, (v >> 2) & 1};
          double w[3];
          for (int e = 0; e < 3; ++e)
            w[e] = bit[e] ? p[e] : 1.0 - p[e];
          for (int e = 0; e < 3; ++e) {
            // d(shape)/d(reference e): the other two factors times +-1.
            const double f = (bit[e] ? 1.0 : -1.0) * w[(e + 1) % 3] * w[(e + 2) % 3];
            for (int comp = 0; comp < 3; ++comp)
              d[e][comp] += f * x[v][comp];
          }
        }
        vol += 0.125 * detail::dot(detail::cross(d[0], d[1]), d[2]);
      }
    }
  }
  return vol;
}

}  // namespace

HexMeshQuality measure_quality(const HexMesh& mesh) {
  HexMeshQuality q;
  q.cells = mesh.cell_count();
  q.vertices = mesh.vertex_count();
  q.boundary_faces = mesh.faces.size();
  for (LinerMaterial m : mesh.cell_material) {
    const int i = static_cast<int>(m) - 1;
    if (i >= 0 && i < 3)
      ++q.cells_by_material[i];
  }
  for (const BoundaryFace& f : mesh.faces) {
    const int i = static_cast<int>(f.boundary) - 1;
    if (i >= 0 && i < 4)
      ++q.faces_by_boundary[i];
  }
  if (mesh.cells.empty())
    return q;

  constexpr double inf = std::numeric_limits<double>::infinity();
  q.min_jacobian = inf;
  q.min_scaled_jacobian = inf;
  q.min_edge = inf;
  for (std::size_t c = 0; c < mesh.cells.size(); ++c) {
    for (std::uint32_t v : mesh.cells[c]) {
      if (v >= mesh.vertices.size()) {
        throw std::out_of_range("measure_quality: cell " + std::to_string(c) + " uses vertex " +
                                std::to_string(v) + " of " + std::to_string(mesh.vertices.size()));
      }
    }
    const std::array<Vec3, 8> x = detail::cell_corners(mesh, c);
    for (int corner = 0; corner < 8; ++corner) {
      const std::array<Vec3, 3> e = detail::corner_edges(x, corner);
      const double det = detail::dot(detail::cross(e[0], e[1]), e[2]);
      const double lengths = detail::norm(e[0]) * detail::norm(e[1]) * detail::norm(e[2]);
      q.min_jacobian = std::min(q.min_jacobian, det);
      q.min_scaled_jacobian = std::min(q.min_scaled_jacobian, lengths > 0.0 ? det / lengths : 0.0);
    }
    double shortest = inf, longest = 0.0;
    for (const auto& edge : kEdges) {
      const double len = detail::norm(detail::sub(x[edge[1]], x[edge[0]]));
      shortest = std::min(shortest, len);
      longest = std::max(longest, len);
    }
    q.min_edge = std::min(q.min_edge, shortest);
    q.max_edge = std::max(q.max_edge, longest);
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, shortest > 0.0 ? longest / shortest : inf);
    q.volume += hex_volume(x);
  }
  return q;
}

SurfaceMesh boundary_surface(const HexMesh& mesh, LinerBoundary boundary) {
  SurfaceMesh s;
  std::unordered_map<std::uint32_t, std::uint32_t> index;
  auto local = [&](std::uint32_t v) {
    const auto [it, added] = index.emplace(v, static_cast<std::uint32_t>(s.vertices.size()));
    if (added)
      s.vertices.push_back(mesh.vertices.at(v));
    return it->second;
  };
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const BoundaryFace& face = mesh.faces[f];
    if (face.boundary != boundary)
      continue;
    std::array<std::uint32_t, 4> v;
    for (int i = 0; i < 4; ++i)
      v[i] = local(face.vertices[i]);
    // Both triangles keep the orientation of (v1 - v0) x (v2 - v0).
    s.triangles.push_back({v[0], v[1], v[3]});
    s.triangles.push_back({v[0], v[3], v[2]});
    s.triangle_tag.push_back(static_cast<std::int32_t>(f));
    s.triangle_tag.push_back(static_cast<std::int32_t>(f));
  }
  return s;
}

}  // namespace tumbler::meshes
