#pragma once
/// @file hex_mesh_vtu.h
/// Dependency-free VTK XML output of a hex mesh, for looking at a liner mesh in ParaView before
/// it goes into a run (the liner frames of a run come from deal.II's DataOut instead).
///
/// Both writers write `path + ".partial"` and rename it to `path` once it is complete, so a crash
/// never leaves a file that looks complete. Coordinates are written with 17 significant digits.
/// Both throw std::runtime_error naming the file if it cannot be written.

#include <string>

#include "tumbler/meshes/hex_mesh.h"

namespace tumbler::meshes {

/// ASCII VTK XML unstructured grid of the cells (VTK_HEXAHEDRON = 12; VTK walks each face
/// counterclockwise, so the lexicographic vertices 2, 3 and 6, 7 are swapped on output), with
/// cell data "material" (LinerMaterial id) and "lifter" (HexMesh::cell_lifter).
void write_hex_mesh_vtu(const HexMesh& mesh, const std::string& path);

/// The boundary faces as VTK_QUAD (9) cells with cell data "boundary" (LinerBoundary id),
/// "part" (SurfacePart, -1 where not a contact face) and "lifter". Only the vertices the faces
/// use are written.
void write_boundary_vtu(const HexMesh& mesh, const std::string& path);

}  // namespace tumbler::meshes
