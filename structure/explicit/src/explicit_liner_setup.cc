// The explicit liner's setup from the hex mesh (explicit_liner_setup.h).

#include "tumbler/structure/explicit/explicit_liner_setup.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "tumbler/structure/explicit/cell_eigenvalue.h"
#include "tumbler/structure/kernel/hex_cell_kernel.h"
#include "tumbler/structure/liner_mesh_topology.h"

namespace tumbler::structure {

using detail::kCellDofs;
using detail::kInverseJacobianPerCell;
using detail::kNodes;
using detail::kQuadPoints;

namespace {

void check_mesh(const meshes::HexMesh& mesh) {
  if (mesh.cells.empty())
    throw std::invalid_argument("liner mesh: no cells");
  if (mesh.cell_material.size() != mesh.cells.size())
    throw std::invalid_argument("liner mesh: one material id per cell expected");
  for (std::size_t c = 0; c < mesh.cells.size(); ++c) {
    const auto m = static_cast<unsigned>(mesh.cell_material[c]);
    if (m < 1 || m > 3)
      throw std::invalid_argument("liner mesh: cell " + std::to_string(c) + " has material id " +
                                  std::to_string(m) + ", allowed 1 (lifter), 2 (plate), 3 (steel)");
    for (std::uint32_t v : mesh.cells[c])
      if (v >= mesh.vertices.size())
        throw std::invalid_argument("liner mesh: cell " + std::to_string(c) + " names vertex " +
                                    std::to_string(v) + " of " +
                                    std::to_string(mesh.vertices.size()));
  }
}

/// The cells' reference geometry, lumped masses and Irons' bound.
void build_cells(const meshes::HexMesh& mesh, ExplicitLinerSetup& s) {
  const std::size_t n = mesh.cells.size();
  s.cell_count = n;
  s.cell_nodes.resize(n * kNodes);
  s.cell_inverse_jacobians.resize(n * kInverseJacobianPerCell);
  s.cell_jxw.resize(n * kQuadPoints);
  s.cell_node_mass.resize(n * kNodes);
  s.cell_lambda.resize(n);
  s.cell_material.resize(n);
  s.cell_center.resize(n);
  for (std::size_t c = 0; c < n; ++c) {
    double x[kNodes][3], vol[kNodes];
    Vector3 centre{0, 0, 0};
    for (int a = 0; a < kNodes; ++a) {
      s.cell_nodes[c * kNodes + std::size_t(a)] = mesh.cells[c][std::size_t(a)];
      for (int d = 0; d < 3; ++d) {
        x[a][d] = mesh.vertices[mesh.cells[c][std::size_t(a)]][std::size_t(d)];
        centre[std::size_t(d)] += x[a][d] / kNodes;
      }
    }
    s.cell_center[c] = centre;
    const double min_det =
        detail::cell_geometry(x, &s.cell_inverse_jacobians[c * kInverseJacobianPerCell],
                              &s.cell_jxw[c * kQuadPoints], vol);
    if (!(min_det > 0.0)) {
      std::ostringstream msg;
      msg << "liner mesh: cell centred at (" << centre[0] << ", " << centre[1] << ", " << centre[2]
          << ") m is inverted or degenerate (Jacobian determinant " << min_det << ")";
      throw InvertedElementError(msg.str(), centre);
    }
    s.cell_material[c] =
        static_cast<std::uint8_t>(static_cast<unsigned>(mesh.cell_material[c]) - 1);
    const MaterialConstants& mat = s.materials[s.cell_material[c]];
    for (int a = 0; a < kNodes; ++a)
      s.cell_node_mass[c * kNodes + std::size_t(a)] = mat.density * vol[a];
  }
  // Irons' bound at the reference state, cell by cell (a dense eigenvalue solve each).
  const long cells = static_cast<long>(n);
#pragma omp parallel for schedule(dynamic, 64)
  for (long c = 0; c < cells; ++c) {
    const double zero[kCellDofs] = {};
    const std::size_t k = std::size_t(c);
    s.cell_lambda[k] =
        cell_largest_eigenvalue(s.materials[s.cell_material[k]], s.mean_dilatation,
                                &s.cell_inverse_jacobians[k * kInverseJacobianPerCell],
                                &s.cell_jxw[k * kQuadPoints], &s.cell_node_mass[k * kNodes], zero);
  }
  // The nodes' lumped masses and cell stiffnesses, summed in cell order.
  for (std::size_t c = 0; c < n; ++c)
    for (int a = 0; a < kNodes; ++a) {
      const std::uint32_t node = s.cell_nodes[c * kNodes + std::size_t(a)];
      const double m = s.cell_node_mass[c * kNodes + std::size_t(a)];
      s.mass[node] += m;
      s.cell_stiffness[node] += s.cell_lambda[c] * m;
    }
}

void build_held_components(const meshes::HexMesh& mesh, ExplicitLinerSetup& s) {
  for (const DirichletCondition& d : s.options.dirichlet)
    for (const auto& face : mesh.faces)
      if (face.boundary == d.boundary)
        for (std::uint32_t vtx : face.vertices)
          s.held[vtx] |= static_cast<std::uint8_t>(d.component_mask & 7u);
  bool any = false;
  for (std::size_t i = 0; i < s.node_count; ++i) {
    any = any || s.held[i] != 0;
    if (!(s.mass[i] > 0.0))
      s.held[i] = 7u;  // a vertex no cell uses: no mass, no motion
  }
  if (!any)
    throw std::invalid_argument(
        "liner mesh: no displacement is held (no bolted_face boundary, or no Dirichlet condition "
        "matches a boundary of the mesh): the liner would float free; check the mesh's bolted_face "
        "group (Liner mesh/Gmsh file)");
}

void build_periodic_ties(const meshes::HexMesh& mesh, ExplicitLinerSetup& s) {
  s.leader.assign(s.node_count, -1);
  s.follower.assign(s.node_count, -1);
  if (s.options.axial != AxialConstraint::periodic)
    return;
  for (const auto& [front, back] : periodic_vertex_twins(mesh)) {
    s.leader[back] = std::int32_t(front);
    s.follower[front] = std::int32_t(back);
    // A node held on one face is held on the other: the bolted face's nodes on both ends.
    s.held[front] = s.held[back] = static_cast<std::uint8_t>(s.held[front] | s.held[back]);
  }
}

/// A ring shell: the bolted face's nodes move with it in x and y (bit 3 of held marks them), u_z
/// stays held; the face must be a cylinder about the axis.
void build_driven_nodes(const meshes::HexMesh& mesh, ExplicitLinerSetup& s) {
  s.driven_index.assign(s.node_count, -1);
  double z_low = std::numeric_limits<double>::infinity(), z_high = -z_low;
  for (const Vector3& x : s.reference_position) {
    z_low = std::min(z_low, x[2]);
    z_high = std::max(z_high, x[2]);
  }
  s.slice_length = z_high - z_low;
  if (s.options.shell.model != ShellModel::ring)
    return;
  double r_low = std::numeric_limits<double>::infinity(), r_high = 0.0;
  for (const auto& face : mesh.faces)
    if (face.boundary == meshes::LinerBoundary::bolted_face)
      for (std::uint32_t vtx : face.vertices)
        if (s.driven_index[vtx] < 0 && s.mass[vtx] > 0.0) {
          s.driven_index[vtx] = std::int32_t(s.driven_node.size());
          s.driven_node.push_back(vtx);
          s.held[vtx] = 4u | 8u;  // u_z held, x and y driven
          const Vector3& x = s.reference_position[vtx];
          const double r = std::hypot(x[0], x[1]);
          r_low = std::min(r_low, r);
          r_high = std::max(r_high, r);
        }
  if (s.driven_node.empty())
    throw std::invalid_argument(
        "Shell/Model: ring needs the mesh's bolted_face, and this mesh has none");
  if (r_high - r_low > 1e-4 * r_high) {
    std::ostringstream msg;
    msg << "Shell/Model: ring needs a bolted face on one radius about the axis; its nodes lie "
           "between r = "
        << r_low << " and " << r_high << " m";
    throw std::invalid_argument(msg.str());
  }
  s.bolted_face_radius = 0.5 * (r_low + r_high);
}

}  // namespace

ExplicitLinerSetup make_explicit_liner_setup(const meshes::HexMesh& mesh,
                                             const std::array<MaterialParameters, 3>& materials,
                                             const StructureOptions& options) {
  check_structure_options(options);
  check_mesh(mesh);
  ExplicitLinerSetup s;
  s.options = options;
  s.options.dirichlet = held_components(options);
  s.mean_dilatation = options.element == ElementFormulation::mean_dilatation;
  const char* subsection[3] = {"Rubber", "Rubber", "Insert"};
  for (int m = 0; m < 3; ++m) {
    check_material(materials[std::size_t(m)], subsection[m]);
    s.materials[std::size_t(m)] = make_constants(materials[std::size_t(m)]);
  }
  s.node_count = mesh.vertices.size();
  s.reference_position.assign(mesh.vertices.begin(), mesh.vertices.end());
  s.mass.assign(s.node_count, 0.0);
  s.cell_stiffness.assign(s.node_count, 0.0);
  s.held.assign(s.node_count, 0);
  build_cells(mesh, s);
  build_held_components(mesh, s);
  build_driven_nodes(mesh, s);
  build_periodic_ties(mesh, s);

  s.surface = contact_surface_of(mesh);
  s.surface_vertex_of_node.assign(s.node_count, -1);
  s.surface.dof.resize(s.surface.vertex_count());
  for (std::size_t i = 0; i < s.surface.vertex_count(); ++i) {
    const std::uint32_t node = s.surface.mesh_vertex[i];
    s.surface_vertex_of_node[node] = std::int32_t(i);
    s.surface.dof[i] = {3u * node, 3u * node + 1, 3u * node + 2};
  }
  return s;
}

std::size_t CellGroups::force_position(std::size_t c, int i) const {
  const std::size_t at = slot[c], l = std::size_t(lanes);
  return ((at / l) * kCellDofs + std::size_t(i)) * l + at % l;
}

CellGroups make_cell_groups(const ExplicitLinerSetup& setup, int lanes) {
  CellGroups g;
  g.lanes = lanes;
  const std::size_t L = std::size_t(lanes), n = setup.cell_count;
  for (std::uint8_t m = 0; m < setup.materials.size(); ++m) {
    std::vector<std::uint32_t> cells;
    for (std::size_t c = 0; c < n; ++c)
      if (setup.cell_material[c] == m)
        cells.push_back(std::uint32_t(c));
    for (std::size_t first = 0; first < cells.size(); first += L) {
      const std::size_t size = std::min(L, cells.size() - first);
      for (std::size_t l = 0; l < L; ++l)
        g.cells.push_back(cells[first + std::min(l, size - 1)]);
      g.size.push_back(static_cast<std::uint8_t>(size));
      g.material.push_back(m);
    }
  }
  g.group_count = g.size.size();
  g.inverse_jacobians.resize(g.group_count * kInverseJacobianPerCell * L);
  g.jxw.resize(g.group_count * kQuadPoints * L);
  g.dofs.resize(g.group_count * kCellDofs * L);
  g.slot.assign(n, 0);
  for (std::size_t k = 0; k < g.group_count; ++k)
    for (std::size_t l = 0; l < L; ++l) {
      const std::size_t c = g.cells[k * L + l];
      if (l < g.size[k])
        g.slot[c] = std::uint32_t(k * L + l);
      for (int i = 0; i < kInverseJacobianPerCell; ++i)
        g.inverse_jacobians[(k * kInverseJacobianPerCell + std::size_t(i)) * L + l] =
            setup.cell_inverse_jacobians[c * kInverseJacobianPerCell + std::size_t(i)];
      for (int q = 0; q < kQuadPoints; ++q)
        g.jxw[(k * kQuadPoints + std::size_t(q)) * L + l] =
            setup.cell_jxw[c * kQuadPoints + std::size_t(q)];
      for (int a = 0; a < kNodes; ++a)
        for (int d = 0; d < 3; ++d)
          g.dofs[(k * kCellDofs + std::size_t(3 * a + d)) * L + l] =
              3u * setup.cell_nodes[c * kNodes + std::size_t(a)] + std::uint32_t(d);
    }
  // Each DoF's shares of the force array, in cell order (a counting sort).
  const std::size_t dofs = setup.dof_count();
  g.share_start.assign(dofs + 1, 0);
  for (std::size_t c = 0; c < n; ++c)
    for (int a = 0; a < kNodes; ++a)
      for (int d = 0; d < 3; ++d)
        ++g.share_start[3 * setup.cell_nodes[c * kNodes + std::size_t(a)] + std::size_t(d) + 1];
  for (std::size_t k = 0; k < dofs; ++k)
    g.share_start[k + 1] += g.share_start[k];
  g.share.resize(n * kCellDofs);
  std::vector<std::uint32_t> next(g.share_start.begin(), g.share_start.end() - 1);
  for (std::size_t c = 0; c < n; ++c)
    for (int a = 0; a < kNodes; ++a)
      for (int d = 0; d < 3; ++d) {
        const std::size_t dof = 3 * setup.cell_nodes[c * kNodes + std::size_t(a)] + std::size_t(d);
        g.share[next[dof]++] = std::uint32_t(g.force_position(c, 3 * a + d));
      }
  return g;
}

}  // namespace tumbler::structure
