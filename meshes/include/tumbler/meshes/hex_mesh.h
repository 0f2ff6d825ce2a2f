#pragma once
/// @file hex_mesh.h
/// A hexahedral volume mesh of the rubber liner with boundary and material ids, laid out so that
/// a deal.II Triangulation can be built from it directly:
/// `Triangulation<3>::create_triangulation(vertices, cells, SubCellData)` with each cell's
/// vertices, material id and each boundary quad copied over unchanged.
///
/// Vertex order is deal.II's lexicographic order. Cell vertex (i, j, k), i, j, k in {0, 1}, is
/// cells[c][i + 2 j + 4 k]; the directions i, j, k form a right-handed frame at every corner, so
/// the trilinear map has a positive Jacobian. Face vertex (i, j) is vertices[i + 2 j], ordered so
/// that (v1 - v0) x (v2 - v0) points out of the rubber.
///
/// Note that deal.II's lexicographic order differs from Gmsh's and VTK's (both walk the bottom
/// face counterclockwise, then the top): vertices 2 and 3, and 6 and 7, swap places.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tumbler::meshes {

/// Boundary ids of the liner mesh (stored in HexMesh::faces).
enum class LinerBoundary : std::uint8_t {
  bolted_face = 1,      ///< the plates' back, bolted to the rigid shell at r = R + plate thickness
  contact_surface = 2,  ///< every face the charge can touch: lifters and plates between them
  axial_front = 3,      ///< the cut at z = z0
  axial_back = 4        ///< the cut at z = z1
};

/// Material ids of cells.
enum class LinerMaterial : std::uint8_t {
  lifter = 1,  ///< rubber of a lifter
  plate = 2,   ///< rubber of the liner plates
  steel = 3    ///< a steel insert or cap inside or on top of a lifter
};

/// "bolted face", "contact surface", "axial front", "axial back"; "unknown" otherwise.
const char* to_string(LinerBoundary boundary);
/// "lifter", "plate", "steel"; "unknown" otherwise.
const char* to_string(LinerMaterial material);

/// One boundary quad.
struct BoundaryFace {
  std::array<std::uint32_t, 4> vertices{};  ///< deal.II lexicographic quad order, normal outward
  LinerBoundary boundary = LinerBoundary::contact_surface;
  /// Contact faces: static_cast<int8_t>(SurfacePart) of the surface the face samples, so that
  /// wear and loads can be reported per lifter face; -1 unknown or not a contact face.
  std::int8_t part = -1;
  /// Contact faces: lifter k for a face of lifter k, k for the plate after lifter k (as in
  /// ProfileOutline::lifter); -1 unknown or not a contact face.
  std::int32_t lifter = -1;
};

/// The liner's volume mesh in the shell frame (z along the mill axis, lengths in metres).
/// Invariants: cell_material and cell_lifter have one entry per cell; faces holds every boundary
/// face (a cell face no other cell shares) exactly once and nothing else.
struct HexMesh {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<std::uint32_t, 8>> cells;  ///< deal.II lexicographic order
  std::vector<LinerMaterial> cell_material;
  /// Lifter k for lifter and steel cells of lifter k; k for plate cells under lifter k or in the
  /// gap after it; -1 unknown (e.g. a mesh read from a file).
  std::vector<std::int32_t> cell_lifter;
  std::vector<BoundaryFace> faces;

  std::size_t cell_count() const { return cells.size(); }
  std::size_t vertex_count() const { return vertices.size(); }
};

}  // namespace tumbler::meshes
