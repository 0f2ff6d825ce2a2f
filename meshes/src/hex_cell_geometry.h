#pragma once
/// @file hex_cell_geometry.h
/// Internal: corner Jacobians and local faces of a trilinear hexahedron in deal.II's lexicographic
/// vertex order, shared by the Gmsh reader (which must orient cells) and the quality measures.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "tumbler/meshes/hex_mesh.h"

namespace tumbler::meshes::detail {

using Vec3 = std::array<double, 3>;

inline Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline double norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}

/// The corner positions of cell c.
inline std::array<Vec3, 8> cell_corners(const HexMesh& mesh, std::size_t c) {
  std::array<Vec3, 8> x;
  for (int v = 0; v < 8; ++v)
    x[v] = mesh.vertices[mesh.cells[c][v]];
  return x;
}

/// The three edge vectors leaving corner (i, j, k) along +i, +j, +k of the reference cube, i.e.
/// the columns of the trilinear map's Jacobian at that corner (reference cube [0, 1]^3).
inline std::array<Vec3, 3> corner_edges(const std::array<Vec3, 8>& x, int corner) {
  const int i = corner & 1, j = (corner >> 1) & 1, k = (corner >> 2) & 1;
  auto at = [&](int a, int b, int c) { return x[a + 2 * b + 4 * c]; };
  return {sub(at(1, j, k), at(0, j, k)), sub(at(i, 1, k), at(i, 0, k)),
          sub(at(i, j, 1), at(i, j, 0))};
}

/// det J at a corner [m^3].
inline double corner_jacobian(const std::array<Vec3, 8>& x, int corner) {
  const std::array<Vec3, 3> e = corner_edges(x, corner);
  return dot(cross(e[0], e[1]), e[2]);
}

/// Jacobian determinant at the cell centre; its sign is the cell's orientation.
inline double centre_jacobian(const std::array<Vec3, 8>& x) {
  Vec3 d[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (int v = 0; v < 8; ++v) {
    const int i = v & 1, j = (v >> 1) & 1, k = (v >> 2) & 1;
    const double s[3] = {i ? 0.25 : -0.25, j ? 0.25 : -0.25, k ? 0.25 : -0.25};
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c)
        d[a][c] += s[a] * x[v][c];
    }
  }
  return dot(cross(d[0], d[1]), d[2]);
}

/// The six faces of a hex in deal.II's order (x = 0, x = 1, y = 0, y = 1, z = 0, z = 1), each in
/// the face's own lexicographic order. Orientation is not consistent; callers orient them.
inline constexpr std::uint8_t kHexFaces[6][4] = {{0, 2, 4, 6}, {1, 3, 5, 7}, {0, 1, 4, 5},
                                                 {2, 3, 6, 7}, {0, 1, 2, 3}, {4, 5, 6, 7}};

/// Gmsh's and VTK's hexahedron order (bottom counterclockwise, then top) from deal.II's
/// lexicographic order and back: the permutation swaps 2 <-> 3 and 6 <-> 7, so it is its own
/// inverse. other[n] = lexicographic[kHexToGmsh[n]].
inline constexpr std::uint8_t kHexToGmsh[8] = {0, 1, 3, 2, 4, 5, 7, 6};

/// Lexicographic quad (i + 2 j) to a cyclic walk (Gmsh, VTK) and back: swaps 2 <-> 3.
inline constexpr std::uint8_t kQuadToCyclic[4] = {0, 1, 3, 2};

}  // namespace tumbler::meshes::detail
