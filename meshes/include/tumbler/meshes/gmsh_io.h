#pragma once
/// @file gmsh_io.h
/// Gmsh .msh input and output of liner hex meshes, so that real liner designs (meshed in Gmsh
/// from a drawing) can replace the generated profile mesh, and generated meshes can be inspected
/// or edited in Gmsh.
///
/// Physical groups carry the ids. Their names are matched case-insensitively:
/// - volumes: "lifter", "plate", "steel" (LinerMaterial);
/// - surfaces: "bolted_face", "contact_surface", "axial_front", "axial_back" (LinerBoundary).

#include <string>

#include "tumbler/meshes/hex_mesh.h"

namespace tumbler::meshes {

/// Reads an ASCII Gmsh .msh file, format 2.2 (any 2.x) or 4.1.
///
/// Only 8-node hexahedra (type 5) become cells; 4-node quadrangles (type 3) on physical surfaces
/// become boundary faces; points and lines are ignored, as are quadrangles in no physical group.
/// Cells and faces keep the order of their element tags; only vertices used by a hexahedron are
/// kept, in the file's node order. Gmsh's hexahedron order (nodes 0-3 the bottom face
/// counterclockwise, 4-7 the top) is converted to deal.II's lexicographic order, and cells with a
/// negative orientation are mirrored. Boundary faces keep the file's vertex order when it walks
/// round the face, and are turned to point out of their cell. Faces get part = -1, lifter = -1;
/// cells get lifter -1.
///
/// Throws std::runtime_error naming the file (and the line where it applies) and the problem: a
/// missing or unreadable file; an unsupported format version or a binary file; malformed or
/// truncated sections; a volume element that is not an 8-node hexahedron (naming its type); a
/// surface element other than a 4-node quadrangle on a physical surface; a hexahedron in no
/// physical volume group, or in one without a name or with an unknown name; a physical volume or
/// surface group with an unknown name; a missing required group ("bolted_face" and
/// "contact_surface", listing the groups found); a boundary quadrangle that is not a face of any
/// hexahedron, is an interior face, or repeats another; a boundary face of the hexahedra that is
/// in no physical surface group (every boundary face needs an id); a face shared by more than two
/// hexahedra; a cell with a non-positive Jacobian at a corner after orientation.
HexMesh read_gmsh(const std::string& path);

/// Writes `mesh` as an ASCII Gmsh 4.1 file: one volume entity per material and one surface entity
/// per boundary id, each in the physical group of the names above (listed in $PhysicalNames),
/// coordinates with 17 significant digits, element tags in the mesh's cell and face order. So
/// read_gmsh(write_gmsh(m)) gives back m's vertices (when every vertex is used by a cell), cells
/// in the same vertex order, materials, and faces with their boundary ids (part and lifter are
/// not stored). Written to `path + ".partial"` and renamed when complete. Throws
/// std::runtime_error if the file cannot be written.
void write_gmsh(const HexMesh& mesh, const std::string& path);

}  // namespace tumbler::meshes
