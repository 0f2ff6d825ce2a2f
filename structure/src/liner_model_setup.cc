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

namespace tumbler::structure {

using namespace dealii;

const char* to_string(AxialConstraint a) {
  switch (a) {
    case AxialConstraint::plane_strain:
      return "plane strain";
    case AxialConstraint::free:
      return "free";
    case AxialConstraint::periodic:
      return "periodic";
  }
  return "?";
}
const char* to_string(InternalForceMethod m) {
  return m == InternalForceMethod::cell_loop ? "cell loop" : "matrix-free";
}
const char* to_string(ElementFormulation e) {
  return e == ElementFormulation::mean_dilatation ? "mean dilatation" : "full integration";
}
const char* to_string(LinearSolverKind k) {
  return k == LinearSolverKind::direct ? "direct" : "cg-amg";
}

namespace {

std::array<std::uint32_t, 4> sorted_face_key(std::array<std::uint32_t, 4> v) {
  std::sort(v.begin(), v.end());
  return v;
}

void check_options(const StructureOptions& o) {
  auto fail = [](const std::string& parameter, const std::string& what) {
    throw std::invalid_argument("Structure/" + parameter + ": " + what);
  };
  if (!(o.time_step_safety > 0.0 && o.time_step_safety <= 1.0))
    fail("Time step safety", "must lie in (0, 1], got " + std::to_string(o.time_step_safety));
  if (!(o.rayleigh_alpha >= 0.0) || !std::isfinite(o.rayleigh_alpha))
    fail("Rayleigh alpha", "must be >= 0 [1/s], got " + std::to_string(o.rayleigh_alpha));
  if (!(o.rayleigh_beta >= 0.0) || !std::isfinite(o.rayleigh_beta))
    fail("Rayleigh beta", "must be >= 0 [s], got " + std::to_string(o.rayleigh_beta));
  if (!(o.newton_tolerance > 0.0 && o.newton_tolerance < 1.0))
    fail("Newton tolerance", "must lie in (0, 1), got " + std::to_string(o.newton_tolerance));
  if (o.newton_max_iterations == 0)
    fail("Newton iterations", "must be at least 1");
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
  check_options(options);
  mean_dilatation = options.element == ElementFormulation::mean_dilatation;
  const char* subsection[3] = {"Rubber", "Rubber", "Insert"};
  for (int m = 0; m < 3; ++m) {
    check_material(mats[m], subsection[m]);
    materials[m] = make_constants(mats[m]);
  }
  if (options.dirichlet.empty()) {
    options.dirichlet.push_back({meshes::LinerBoundary::bolted_face, 7u});
    if (options.axial == AxialConstraint::plane_strain) {
      options.dirichlet.push_back({meshes::LinerBoundary::axial_front, 4u});
      options.dirichlet.push_back({meshes::LinerBoundary::axial_back, 4u});
    }
  }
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
  surface = ContactSurface{};
  std::vector<std::int64_t> surface_index(mesh_vertex_count, -1);
  for (std::uint32_t fi = 0; fi < mesh.faces.size(); ++fi) {
    const auto& face = mesh.faces[fi];
    if (face.boundary != meshes::LinerBoundary::contact_surface)
      continue;
    std::uint32_t s[4];
    for (int k = 0; k < 4; ++k) {
      const auto vtx = face.vertices[k];
      if (surface_index[vtx] < 0) {
        surface_index[vtx] = static_cast<std::int64_t>(surface.mesh_vertex.size());
        surface.mesh_vertex.push_back(vtx);
        surface.reference_position.push_back(mesh.vertices[vtx]);
      }
      s[k] = static_cast<std::uint32_t>(surface_index[vtx]);
    }
    // Lexicographic quad 0 1 2 3 is the cycle 0 1 3 2; both triangles keep the outward normal.
    surface.triangles.push_back({s[0], s[1], s[3]});
    surface.triangles.push_back({s[0], s[3], s[2]});
    surface.triangle_face.push_back(fi);
    surface.triangle_face.push_back(fi);
  }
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
  std::vector<std::uint8_t> side(mesh_vertex_count, 0);  // 1 front, 2 back
  for (const auto& face : mesh.faces)
    for (std::uint32_t vtx : face.vertices) {
      if (face.boundary == meshes::LinerBoundary::axial_front)
        side[vtx] |= 1u;
      else if (face.boundary == meshes::LinerBoundary::axial_back)
        side[vtx] |= 2u;
    }
  // The front nodes by (x, y) in bins of a tolerance, so that each back node finds its twin among
  // the few in its own and the neighbouring bins.
  double extent = 0.0;
  for (const Vector3& x : mesh_vertices)
    extent = std::max({extent, std::abs(x[0]), std::abs(x[1])});
  const double tol = 1e-9 * std::max(extent, 1e-3), bin = 1e3 * tol;
  auto key = [&](double x, double y) {
    return std::make_pair(static_cast<long long>(std::floor(x / bin)),
                          static_cast<long long>(std::floor(y / bin)));
  };
  std::map<std::pair<long long, long long>, std::vector<unsigned>> front;
  std::size_t front_count = 0, back_count = 0;
  const std::vector<std::int32_t>& node_of = node_of_mesh_vertex;
  for (std::uint32_t vtx = 0; vtx < mesh_vertex_count; ++vtx)
    if (side[vtx] == 1u && node_of[vtx] >= 0) {
      front[key(mesh_vertices[vtx][0], mesh_vertices[vtx][1])].push_back(unsigned(node_of[vtx]));
      ++front_count;
    }
  for (std::uint32_t vtx = 0; vtx < mesh_vertex_count; ++vtx) {
    if (side[vtx] != 2u || node_of[vtx] < 0)
      continue;
    ++back_count;
    const Vector3& X = mesh_vertices[vtx];
    const auto k = key(X[0], X[1]);
    long twin = -1;
    for (long long i = -1; i <= 1 && twin < 0; ++i)
      for (long long j = -1; j <= 1 && twin < 0; ++j) {
        const auto it = front.find({k.first + i, k.second + j});
        if (it == front.end())
          continue;
        for (unsigned f : it->second)
          if (std::hypot(nodes[f].X[0] - X[0], nodes[f].X[1] - X[1]) <= tol)
            twin = long(f);
      }
    if (twin < 0) {
      std::ostringstream msg;
      msg << "Structure/Axial constraint = periodic: the liner mesh's back face has a node at ("
          << X[0] << ", " << X[1] << ", " << X[2]
          << ") m with no node of the front face at the same (x, y); a periodic slice needs "
             "axial faces that match node for node (an extruded mesh)";
      throw std::invalid_argument(msg.str());
    }
    if (node_follower[std::size_t(twin)] >= 0)
      throw std::invalid_argument(
          "Structure/Axial constraint = periodic: two nodes of the liner mesh's back face share "
          "one (x, y) of the front face; the axial faces must match node for node");
    node_leader[std::size_t(node_of[vtx])] = std::int32_t(twin);
    node_follower[std::size_t(twin)] = node_of[vtx];
    periodic_ties.emplace_back(unsigned(twin), unsigned(node_of[vtx]));
  }
  if (front_count != back_count || front_count == 0) {
    std::ostringstream msg;
    msg << "Structure/Axial constraint = periodic: the liner mesh's front face has " << front_count
        << " nodes and its back face " << back_count
        << "; a periodic slice needs axial faces that match node for node (an extruded mesh)";
    throw std::invalid_argument(msg.str());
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
