#pragma once
/// @file explicit_liner_setup.h
/// The explicit liner model built from the project's own hex mesh, without deal.II: the nodes
/// (one per mesh vertex, three DoFs each, DoF 3 n + d), their lumped masses, held components and
/// periodic ties, the cells' reference geometry at the Gauss points, Irons' bound per node, and the
/// contact surface. Plain host arrays: the execution policies' backends copy what they need.
///
/// The conventions are the deal.II model's (liner_model.h), which this setup is tested against:
/// the same lumped (row-sum) mass, the same held components (the bolted face fully, the axial faces
/// along z for plane strain, or the options' own Dirichlet conditions), the same periodic ties
/// (each back-face node follows its front-face twin), and the same contact surface (two triangles
/// per contact face, vertices in first-seen order).

#include <array>
#include <cstdint>
#include <vector>

#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/structure/hyperelastic_material.h"
#include "tumbler/structure/liner_types.h"

namespace tumbler::structure {

struct ExplicitLinerSetup {
  StructureOptions options;  ///< with the default Dirichlet conditions filled in
  bool mean_dilatation = true;
  std::array<MaterialConstants, 3> materials{};  ///< per LinerMaterial id - 1

  // Nodes: one per mesh vertex. A vertex no cell uses has no mass and is held.
  std::size_t node_count = 0;
  std::vector<Vector3> reference_position;
  std::vector<double> mass;  ///< lumped [kg]
  /// C_i of explicit_stability.h: sum over the node's cells of lambda_e m_{e,i} [N/m].
  std::vector<double> cell_stiffness;
  std::vector<std::uint8_t> held;  ///< bit d: component d is held at zero
  /// AxialConstraint::periodic: per node the node it follows (its front-face twin, for a back-face
  /// node) or -1, and the node that follows it or -1.
  std::vector<std::int32_t> leader, follower;
  std::vector<std::int32_t> surface_vertex_of_node;  ///< index into surface, -1 off the surface
  /// ShellModel::ring: the bolted face's nodes, which move with the shell in x and y (u_z held);
  /// per node its index among them or -1. Empty with a rigid shell.
  std::vector<std::uint32_t> driven_node;
  std::vector<std::int32_t> driven_index;
  double bolted_face_radius = 0.0;  ///< [m], with a ring shell
  double slice_length = 0.0;        ///< the mesh's axial extent [m]

  // Cells, in mesh order.
  std::size_t cell_count = 0;
  std::vector<std::uint32_t> cell_nodes;       ///< 8 per cell (deal.II lexicographic order)
  std::vector<double> cell_inverse_jacobians;  ///< kInverseJacobianPerCell per cell
  std::vector<double> cell_jxw;                ///< kQuadPoints per cell
  std::vector<double> cell_node_mass;          ///< the lumped mass shares m_{e,a}, 8 per cell [kg]
  std::vector<double> cell_lambda;          ///< Irons: largest eigenvalue of M_e^-1 K_e(0) [1/s^2]
  std::vector<std::uint8_t> cell_material;  ///< index into materials
  std::vector<Vector3> cell_center;         ///< reference centre [m]

  ContactSurface surface;  ///< dof[i] = {3 n, 3 n + 1, 3 n + 2} of the surface vertex's node

  std::size_t dof_count() const { return 3 * node_count; }
};

/// Builds the setup. Throws std::invalid_argument (naming the mesh or the Structure/ or Shell/
/// parameter) for a mesh with no cells, a bad material id, an inverted cell, no held component,
/// axial faces that a periodic slice cannot tie, or (with a ring shell) a bolted face that is not
/// a cylinder about the axis; MaterialError for a bad material.
ExplicitLinerSetup make_explicit_liner_setup(const meshes::HexMesh& mesh,
                                             const std::array<MaterialParameters, 3>& materials,
                                             const StructureOptions& options);

/// The cells laid out for a cell loop that evaluates `lanes` cells of one material at once (the
/// CPU's SIMD lanes; 1 for a GPU thread per cell): group g holds cells cells[lanes g + l], the last
/// group of a material padded by repeating its last cell. Lane-major arrays: value i of the cell in
/// lane l of group g is at (count_per_cell g + i) lanes + l.
struct CellGroups {
  int lanes = 1;
  std::size_t group_count = 0;
  std::vector<std::uint32_t> cells;
  std::vector<std::uint8_t> size, material;
  std::vector<std::uint32_t> dofs;        ///< kCellDofs per cell
  std::vector<double> inverse_jacobians;  ///< kInverseJacobianPerCell per cell
  std::vector<double> jxw;                ///< kQuadPoints per cell
  /// For each DoF k the positions in the groups' force array (kCellDofs per cell, lane-major) of
  /// its cells' shares, in cell order: share[share_start[k]] .. share[share_start[k + 1] - 1].
  /// Each DoF sums its shares in the order a serial scatter over the cells would add them.
  std::vector<std::uint32_t> share_start, share;
  /// Where force component i of cell c lies in the groups' force array.
  std::vector<std::uint32_t> slot;  ///< lanes g + l of cell c
  std::size_t force_position(std::size_t c, int i) const;
};
CellGroups make_cell_groups(const ExplicitLinerSetup& setup, int lanes);

}  // namespace tumbler::structure
