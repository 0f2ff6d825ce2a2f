#pragma once
/// @file hex_mesh_quality.h
/// Figures of merit of a hex mesh (for reports and for refusing bad meshes before a run) and its
/// boundary as triangles (for the charge solver's walls and for checks).

#include <array>
#include <cstddef>

#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/meshes/surface_mesh.h"

namespace tumbler::meshes {

/// Counts and shape measures of a hex mesh. Corner Jacobians are those of the trilinear map from
/// the reference cube [0, 1]^3, i.e. the determinant of the three edges leaving a corner.
struct HexMeshQuality {
  std::size_t cells = 0, vertices = 0, boundary_faces = 0;
  std::array<std::size_t, 3> cells_by_material{};  ///< lifter, plate, steel
  std::array<std::size_t, 4> faces_by_boundary{};  ///< in LinerBoundary order 1..4
  /// Smallest corner Jacobian determinant over all cells and corners [m^3]; <= 0 means an
  /// inverted or degenerate cell.
  double min_jacobian = 0.0;
  /// Smallest det(J) / (|e1| |e2| |e3|) over all corners: 1 for a box, in (0, 1] for valid cells,
  /// about the sine of the smallest corner angle for an extruded quad.
  double min_scaled_jacobian = 0.0;
  /// Largest (longest edge / shortest edge) of a cell.
  double max_aspect_ratio = 0.0;
  double min_edge = 0.0, max_edge = 0.0;  ///< over all cell edges [m]
  /// Total volume, exact for trilinear cells (2-point Gauss rule per direction) [m^3].
  double volume = 0.0;
};

/// Measures the mesh. All minima and maxima are 0 for a mesh without cells. Throws
/// std::out_of_range if a cell refers to a vertex that does not exist.
HexMeshQuality measure_quality(const HexMesh& mesh);

/// The mesh's boundary faces with the given id as a triangle mesh: two triangles per face,
/// (v0, v1, v3) and (v0, v3, v2), with normals pointing out of the rubber (into the mill for the
/// contact surface), so the charge solver can use it as its wall. Only the vertices the faces use
/// are copied, in order of first use. triangle_tag is the face's index in mesh.faces.
SurfaceMesh boundary_surface(const HexMesh& mesh, LinerBoundary boundary);

}  // namespace tumbler::meshes
