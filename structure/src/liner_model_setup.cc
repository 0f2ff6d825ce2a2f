// The liner model built: the triangulation, DoFs, constraints, cell data, lumped mass, nodes and contact surface.

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#include "liner_model_impl.h"
#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/structure/liner_mesh_topology.h"

namespace tumbler::structure {

using namespace dealii;

namespace {

std::array<std::uint32_t, 4> sorted_face_key(std::array<std::uint32_t, 4> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

LinerModel::Impl::Impl(const meshes::HexMesh& mesh,
                       const std::array<MaterialParameters, 3>& mats,
                       const StructureOptions& opts,
                       MPI_Comm communicator)
    : comm(communicator),
      options(opts),
      triangulation(communicator),
      fe(FE_Q<3>(1), 3),
      dof_handler(triangulation) {
  check_structure_options(options);
  mean_dilatation = options.element == ElementFormulation::mean_dilatation;
  const char* subsection[3] = {"Rubber", "Rubber", "Insert"};
  for (int m = 0; m < 3; ++m) {
    check_material(mats[m], subsection[m]);
    materials[m] = make_constants(mats[m]);
  }
  options.dirichlet = held_components(options);
  build_triangulation(mesh);
  distribute_dofs();
  setup_matrix_free();
  build_cell_data();
  build_nodes_and_surface(mesh);
  rank_count = Utilities::MPI::n_mpi_processes(comm);
  build_periodic_ties(mesh);
  const auto fixed =
      Utilities::MPI::sum(static_cast<unsigned long long>(constraints.n_constraints()), comm);
  if (fixed == 0)
    throw std::invalid_argument(
        "liner mesh: no displacement is held (no bolted_face boundary, or no Dirichlet condition "
        "matches a boundary of the mesh): the liner would float free; check the mesh's bolted_face "
        "group (Liner mesh/Gmsh file)");
}

void LinerModel::Impl::build_triangulation(const meshes::HexMesh& mesh) {
  if (mesh.cells.empty())
    throw std::invalid_argument("liner mesh: no cells");
  if (mesh.cell_material.size() != mesh.cells.size())
    throw std::invalid_argument("liner mesh: one material id per cell expected");
  mesh_vertex_count = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh_vertices.assign(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<Point<3>> points(mesh.vertices.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i] = Point<3>(mesh.vertices[i][0], mesh.vertices[i][1], mesh.vertices[i][2]);
  std::vector<CellData<3>> cells(mesh.cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c) {
    for (unsigned k = 0; k < 8; ++k)
      cells[c].vertices[k] = mesh.cells[c][k];
    const auto m = static_cast<unsigned>(mesh.cell_material[c]);
    if (m < 1 || m > 3)
      throw std::invalid_argument("liner mesh: cell " + std::to_string(c) + " has material id " +
                                  std::to_string(m) + ", allowed 1 (lifter), 2 (plate), 3 (steel)");
    cells[c].material_id = m;
  }
  triangulation.create_triangulation(points, cells, SubCellData());
  // Each mesh cell by its sorted vertices: the owned cells' order need not be the mesh's
  // (set_stress_maxima takes values in mesh order).
  mesh_cell_keys.resize(mesh.cells.size());
  for (std::size_t c = 0; c < mesh.cells.size(); ++c) {
    std::copy(mesh.cells[c].begin(), mesh.cells[c].end(), mesh_cell_keys[c].begin());
    std::sort(mesh_cell_keys[c].begin(), mesh_cell_keys[c].end());
  }

  std::map<std::array<std::uint32_t, 4>, types::boundary_id> boundary_of_face;
  for (const auto& face : mesh.faces)
    boundary_of_face[sorted_face_key(face.vertices)] =
        static_cast<types::boundary_id>(face.boundary);
  for (const auto& cell : triangulation.active_cell_iterators())
    for (const unsigned f : cell->face_indices())
      if (cell->face(f)->at_boundary()) {
        std::array<std::uint32_t, 4> key;
        for (unsigned k = 0; k < 4; ++k)
          key[k] = cell->face(f)->vertex_index(k);
        const auto it = boundary_of_face.find(sorted_face_key(key));
        cell->face(f)->set_boundary_id(it == boundary_of_face.end() ? 0 : it->second);
      }

  vertex_on_bolted_face.assign(mesh_vertex_count, 0);
  for (const auto& face : mesh.faces)
    if (face.boundary == meshes::LinerBoundary::bolted_face)
      for (auto vtx : face.vertices)
        vertex_on_bolted_face[vtx] = 1;
}

void LinerModel::Impl::distribute_dofs() {
  dof_handler.distribute_dofs(fe);
  owned_dofs = dof_handler.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler, relevant_dofs);
  constraints.clear();
  constraints.reinit(relevant_dofs);
  for (const auto& d : options.dirichlet) {
    ComponentMask mask(3, false);
    for (unsigned c = 0; c < 3; ++c)
      if ((d.component_mask >> c) & 1u)
        mask.set(c, true);
    DoFTools::make_zero_boundary_constraints(
        dof_handler, static_cast<types::boundary_id>(d.boundary), constraints, mask);
  }
  constraints.close();
}

void LinerModel::Impl::build_cell_groups() {
  using detail::kLanes;
  const std::size_t n = cell_material.size();
  group_cells.clear();
  group_size.clear();
  group_material.clear();
  for (unsigned char m = 0; m < materials.size(); ++m) {
    std::vector<unsigned> cells;
    for (std::size_t c = 0; c < n; ++c)
      if (cell_material[c] == m)
        cells.push_back(unsigned(c));
    for (std::size_t first = 0; first < cells.size(); first += kLanes) {
      const std::size_t size = std::min<std::size_t>(kLanes, cells.size() - first);
      for (std::size_t l = 0; l < std::size_t(kLanes); ++l)
        group_cells.push_back(cells[first + std::min(l, size - 1)]);
      group_size.push_back(static_cast<unsigned char>(size));
      group_material.push_back(m);
    }
  }
  const std::size_t groups = group_size.size();
  group_inverse_jacobians.resize(groups * kInverseJacobianPerCell);
  group_jxw.resize(groups * kQuadPoints);
  group_local_dofs.resize(groups * kCellDofs * kLanes);
  cell_slot.assign(n, 0);
  for (std::size_t g = 0; g < groups; ++g)
    for (int l = 0; l < kLanes; ++l) {
      const std::size_t c = group_cells[g * kLanes + std::size_t(l)];
      if (l < group_size[g])
        cell_slot[c] = unsigned(g * kLanes + std::size_t(l));
      for (int i = 0; i < kInverseJacobianPerCell; ++i)
        group_inverse_jacobians[g * kInverseJacobianPerCell + std::size_t(i)].set(
            l, cell_inverse_jacobians[c * kInverseJacobianPerCell + std::size_t(i)]);
      for (int q = 0; q < kQuadPoints; ++q)
        group_jxw[g * kQuadPoints + std::size_t(q)].set(l,
                                                        cell_jxw[c * kQuadPoints + std::size_t(q)]);
      for (int i = 0; i < kCellDofs; ++i)
        group_local_dofs[(g * kCellDofs + std::size_t(i)) * kLanes + std::size_t(l)] =
            cell_local_dofs[c * kCellDofs + std::size_t(i)];
    }
  grouped_cell_force.assign(groups * kCellDofs * kLanes, 0.0);
  group_inverted.assign(groups, 0);

  // Each local vector entry's shares of grouped_cell_force, in cell order (a counting sort).
  const std::size_t entries = partitioner->locally_owned_size() + partitioner->n_ghost_indices();
  dof_share_start.assign(entries + 1, 0);
  for (std::size_t i = 0; i < n * kCellDofs; ++i)
    ++dof_share_start[cell_local_dofs[i] + 1];
  for (std::size_t k = 0; k < entries; ++k)
    dof_share_start[k + 1] += dof_share_start[k];
  dof_share.resize(n * kCellDofs);
  std::vector<unsigned> next(dof_share_start.begin(), dof_share_start.end() - 1);
  for (std::size_t c = 0; c < n; ++c)
    for (int i = 0; i < kCellDofs; ++i)
      dof_share[next[cell_local_dofs[c * kCellDofs + std::size_t(i)]]++] =
          unsigned(force_position(c, i));
}

void LinerModel::Impl::build_cell_data() {
  const std::size_t n = triangulation.n_locally_owned_active_cells();
  cell_local_dofs.resize(n * kCellDofs);
  cell_global_dofs.resize(n * kCellDofs);
  cell_inverse_jacobians.resize(n * kInverseJacobianPerCell);
  cell_jxw.resize(n * kQuadPoints);
  cell_material.resize(n);
  cell_center.resize(n);
  cell_lambda.resize(n);
  cell_node_mass.resize(n * kNodes);
  cell_vertices.resize(n * kNodes);
  cell_active_index.resize(n);
  cell_max_von_mises.assign(n, 0.0);
  cell_max_abs_pressure.assign(n, 0.0);
  round_off_force = 0.0;

  DistributedVector mass(partitioner), cell_stiffness(partitioner);
  std::size_t c = 0;
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    double x[kNodes][3], vol[kNodes];
    Vector3 centre{0, 0, 0};
    for (unsigned a = 0; a < kNodes; ++a)
      for (unsigned d = 0; d < 3; ++d) {
        x[a][d] = cell->vertex(a)[d];
        centre[d] += x[a][d] / kNodes;
      }
    cell_center[c] = centre;
    const double min_det = detail::cell_geometry(
        x, &cell_inverse_jacobians[c * kInverseJacobianPerCell], &cell_jxw[c * kQuadPoints], vol);
    if (!(min_det > 0.0)) {
      std::ostringstream msg;
      msg << "liner mesh: cell centred at (" << centre[0] << ", " << centre[1] << ", " << centre[2]
          << ") m is inverted or degenerate (Jacobian determinant " << min_det << ")";
      throw InvertedElementError(msg.str(), centre);
    }
    cell_material[c] = static_cast<unsigned char>(cell->material_id() - 1);
    for (unsigned a = 0; a < kNodes; ++a)
      for (unsigned d = 0; d < 3; ++d) {
        const auto g = cell->vertex_dof_index(a, d);
        cell_global_dofs[c * kCellDofs + 3 * a + d] = g;
        cell_local_dofs[c * kCellDofs + 3 * a + d] = partitioner->global_to_local(g);
      }
    const MaterialConstants& mat = materials[cell_material[c]];
    for (unsigned a = 0; a < kNodes; ++a)
      for (unsigned d = 0; d < 3; ++d)
        mass.local_element(cell_local_dofs[c * kCellDofs + 3 * a + d]) += mat.density * vol[a];

    // Irons' bound: the largest eigenvalue of M^-1 K is at most the largest over the cells of
    // M_e^-1 K_e (lumped M_e, K_e at the reference state).
    for (unsigned a = 0; a < kNodes; ++a)
      cell_node_mass[c * kNodes + a] = mat.density * vol[a];
    const double zero[kCellDofs] = {};
    const double lambda = cell_lambda[c] = cell_lambda_at(c, zero);
    for (unsigned a = 0; a < kNodes; ++a)
      cell_stiffness.local_element(cell_local_dofs[c * kCellDofs + 3 * a]) +=
          lambda * mat.density * vol[a];
    double cell_volume = 0.0;
    for (int q = 0; q < kQuadPoints; ++q)
      cell_volume += cell_jxw[c * kQuadPoints + q];
    const double r = p_wave_modulus(mat) * std::pow(cell_volume, 2.0 / 3.0);
    round_off_force += r * r;
    for (unsigned a = 0; a < kNodes; ++a)
      cell_vertices[c * kNodes + a] = cell->vertex_index(a);
    cell_active_index[c] = cell->active_cell_index();
    ++c;
  }
  round_off_force = std::numeric_limits<double>::epsilon() *
                    std::sqrt(Utilities::MPI::sum(round_off_force, comm));
  build_cell_groups();
  mass.compress(VectorOperation::add);
  mass.update_ghost_values();
  cell_stiffness.compress(VectorOperation::add);
  cell_stiffness.update_ghost_values();

  // Owned nodes with their masses and fixed components.
  nodes.clear();
  node_of_mesh_vertex.assign(mesh_vertex_count, -1);
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    for (unsigned a = 0; a < kNodes; ++a) {
      const unsigned vtx = cell->vertex_index(a);
      if (node_of_mesh_vertex[vtx] >= 0 || !owned_dofs.is_element(cell->vertex_dof_index(a, 0)))
        continue;
      OwnedNode node;
      for (unsigned d = 0; d < 3; ++d) {
        const auto g = cell->vertex_dof_index(a, d);
        node.dof[d] = partitioner->global_to_local(g);
        node.fixed[d] = constraints.is_constrained(g);
        node.X[d] = cell->vertex(a)[d];
      }
      node.mass = mass.local_element(node.dof[0]);
      node.cell_stiffness = cell_stiffness.local_element(node.dof[0]);
      node_of_mesh_vertex[vtx] = static_cast<std::int32_t>(nodes.size());
      nodes.push_back(node);
    }
  }

  u.reinit(partitioner);
  v.reinit(partitioner);
  v_previous.reinit(partitioner);
  f.reinit(partitioner);
  f_external.reinit(partitioner);
}

void LinerModel::Impl::build_nodes_and_surface(const meshes::HexMesh& mesh) {
  surface = contact_surface_of(mesh);
  const std::size_t ns = surface.mesh_vertex.size();
  std::vector<std::uint64_t> dofs(3 * ns, 0);
  surface_node.assign(ns, -1);
  node_on_surface.assign(nodes.size(), 0);
  for (std::size_t i = 0; i < ns; ++i) {
    const int n = node_of_mesh_vertex[surface.mesh_vertex[i]];
    surface_node[i] = n;
    if (n < 0)
      continue;
    node_on_surface[std::size_t(n)] = 1;
    for (unsigned d = 0; d < 3; ++d)
      dofs[3 * i + d] = partitioner->local_to_global(nodes[n].dof[d]);
  }
  MPI_Allreduce(MPI_IN_PLACE, dofs.data(), static_cast<int>(dofs.size()), MPI_UINT64_T, MPI_MAX,
                comm);
  surface.dof.resize(ns);
  for (std::size_t i = 0; i < ns; ++i)
    surface.dof[i] = {dofs[3 * i], dofs[3 * i + 1], dofs[3 * i + 2]};
  surface_forces.assign(3 * ns, 0.0);
}

void LinerModel::Impl::build_periodic_ties(const meshes::HexMesh& mesh) {
  node_leader.assign(nodes.size(), -1);
  node_follower.assign(nodes.size(), -1);
  periodic_ties.clear();
  static_constraints.clear();
  static_constraints.reinit(relevant_dofs);
  static_constraints.merge(constraints);
  if (options.axial != AxialConstraint::periodic) {
    static_constraints.close();
    return;
  }
  if (rank_count > 1)
    throw std::invalid_argument(
        "Structure/Axial constraint = periodic runs on one MPI rank (the tied faces' nodes are "
        "not exchanged between ranks); got " +
        std::to_string(rank_count) + " ranks");
  for (const auto& [front, back] : periodic_vertex_twins(mesh)) {
    const std::int32_t leader = node_of_mesh_vertex[front], follower = node_of_mesh_vertex[back];
    node_leader[std::size_t(follower)] = leader;
    node_follower[std::size_t(leader)] = follower;
    periodic_ties.emplace_back(unsigned(leader), unsigned(follower));
  }
  std::sort(periodic_ties.begin(), periodic_ties.end());
  // A node held on one face is held on the other: the bolted face's nodes on both ends. The
  // static solve sees each free follower DoF as its leader's.
  for (const auto& [leader, follower] : periodic_ties)
    for (unsigned d = 0; d < 3; ++d) {
      const bool fixed = nodes[leader].fixed[d] || nodes[follower].fixed[d];
      nodes[leader].fixed[d] = nodes[follower].fixed[d] = fixed;
      const auto g = partitioner->local_to_global(nodes[follower].dof[d]),
                 gl = partitioner->local_to_global(nodes[leader].dof[d]);
      if (fixed) {
        // Held on one face only (a Dirichlet condition or a mesh's groups that differ at the two
        // ends): the static solve holds both, as the explicit step does.
        for (const auto dof : {g, gl})
          if (!static_constraints.is_constrained(dof))
            static_constraints.add_line(dof);
        continue;
      }
      static_constraints.add_line(g);
      static_constraints.add_entry(g, gl, 1.0);
    }
  static_constraints.close();
}

// ------------------------------------------------------------------------------------------------

LinerModel::LinerModel(const meshes::HexMesh& mesh,
                       const std::array<MaterialParameters, 3>& materials,
                       const StructureOptions& options,
                       MPI_Comm communicator)
    : impl_(std::make_unique<Impl>(mesh, materials, options, communicator)) {}

LinerModel::~LinerModel() = default;

std::uint64_t LinerModel::dof_count() const {
  return impl_->dof_handler.n_dofs();
}
std::uint64_t LinerModel::cell_count() const {
  return impl_->triangulation.n_global_active_cells();
}
std::uint64_t LinerModel::locally_owned_dof_count() const {
  return impl_->owned_dofs.n_elements();
}
unsigned LinerModel::rank_count() const {
  return Utilities::MPI::n_mpi_processes(impl_->comm);
}

}  // namespace tumbler::structure
