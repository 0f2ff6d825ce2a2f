#pragma once
/// @file block_mesh.h
/// Test meshes: a box of nx x ny x nz hexahedra with optionally distorted interior nodes, and
/// boundary ids chosen per face so that tests can put symmetry rollers or clamps where they need;
/// a coarse liner slice.

#include <array>
#include <cmath>
#include <cstdint>

#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/meshes/liner_hex_mesh.h"

namespace tumbler::structure::testing {

/// Boundary ids of the six faces: x = 0, x = L, y = 0, y = W, z = 0, z = H.
struct BlockBoundaries {
  meshes::LinerBoundary x0 = meshes::LinerBoundary::bolted_face;
  meshes::LinerBoundary x1 = meshes::LinerBoundary::contact_surface;
  meshes::LinerBoundary y0 = meshes::LinerBoundary::axial_front;
  meshes::LinerBoundary y1 = meshes::LinerBoundary::contact_surface;
  meshes::LinerBoundary z0 = meshes::LinerBoundary::axial_back;
  meshes::LinerBoundary z1 = meshes::LinerBoundary::contact_surface;
};

/// Box [0, L] x [0, W] x [0, H]. distortion > 0 moves interior nodes by up to that fraction of a
/// cell size in a fixed pseudo-random pattern (the cells stay valid for distortion < 0.25).
inline meshes::HexMesh block_mesh(double L,
                                  double W,
                                  double H,
                                  unsigned nx,
                                  unsigned ny,
                                  unsigned nz,
                                  double distortion = 0.0,
                                  BlockBoundaries b = {},
                                  meshes::LinerMaterial material = meshes::LinerMaterial::lifter) {
  meshes::HexMesh mesh;
  auto id = [&](unsigned i, unsigned j, unsigned k) {
    return static_cast<std::uint32_t>(i + (nx + 1) * (j + (ny + 1) * k));
  };
  for (unsigned k = 0; k <= nz; ++k)
    for (unsigned j = 0; j <= ny; ++j)
      for (unsigned i = 0; i <= nx; ++i) {
        double x = L * i / nx, y = W * j / ny, z = H * k / nz;
        if (distortion > 0 && i > 0 && i < nx && j > 0 && j < ny && k > 0 && k < nz) {
          const double s = std::sin(12.9898 * i + 78.233 * j + 37.719 * k);
          const double c = std::cos(4.1414 * i + 1.618 * j + 2.718 * k);
          x += distortion * L / nx * s;
          y += distortion * W / ny * c;
          z += distortion * H / nz * s * c;
        }
        mesh.vertices.push_back({x, y, z});
      }
  for (unsigned k = 0; k < nz; ++k)
    for (unsigned j = 0; j < ny; ++j)
      for (unsigned i = 0; i < nx; ++i) {
        mesh.cells.push_back({id(i, j, k), id(i + 1, j, k), id(i, j + 1, k), id(i + 1, j + 1, k),
                              id(i, j, k + 1), id(i + 1, j, k + 1), id(i, j + 1, k + 1),
                              id(i + 1, j + 1, k + 1)});
        mesh.cell_material.push_back(material);
        mesh.cell_lifter.push_back(0);
      }
  auto face = [&](std::array<std::uint32_t, 4> v, meshes::LinerBoundary id_) {
    meshes::BoundaryFace f;
    f.vertices = v;
    f.boundary = id_;
    mesh.faces.push_back(f);
  };
  for (unsigned k = 0; k < nz; ++k)
    for (unsigned j = 0; j < ny; ++j) {
      face({id(0, j, k), id(0, j + 1, k), id(0, j, k + 1), id(0, j + 1, k + 1)}, b.x0);
      face({id(nx, j, k), id(nx, j + 1, k), id(nx, j, k + 1), id(nx, j + 1, k + 1)}, b.x1);
    }
  for (unsigned k = 0; k < nz; ++k)
    for (unsigned i = 0; i < nx; ++i) {
      face({id(i, 0, k), id(i + 1, 0, k), id(i, 0, k + 1), id(i + 1, 0, k + 1)}, b.y0);
      face({id(i, ny, k), id(i + 1, ny, k), id(i, ny, k + 1), id(i + 1, ny, k + 1)}, b.y1);
    }
  for (unsigned j = 0; j < ny; ++j)
    for (unsigned i = 0; i < nx; ++i) {
      face({id(i, j, 0), id(i + 1, j, 0), id(i, j + 1, 0), id(i + 1, j + 1, 0)}, b.z0);
      face({id(i, j, nz), id(i + 1, j, nz), id(i, j + 1, nz), id(i + 1, j + 1, nz)}, b.z1);
    }
  return mesh;
}

/// A coarse pilot-mill liner slice: 12 lifters, fast enough for dynamics in a unit test; its length
/// in axial_layers layers of cells.
inline meshes::HexMesh coarse_liner(double size = 0.03,
                                    double length = 0.05,
                                    int axial_layers = 1) {
  meshes::LinerProfile p;
  meshes::HexMeshControls c;
  c.profile_element_size = size;
  c.thickness_element_size = 0.02;
  c.axial_element_size = length / axial_layers;
  c.z0 = 0;
  c.z1 = length;
  return meshes::make_liner_hex_mesh(p, c);
}

}  // namespace tumbler::structure::testing
