// LinerModel: setup from the hexahedral mesh, the critical step, explicit central differences,
// the coupler's surface arrays and the measures (sensors, reaction, stress, energy).

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <Eigen/Eigenvalues>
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
  return a == AxialConstraint::plane_strain ? "plane strain" : "free";
}
const char* to_string(InternalForceMethod m) {
  return m == InternalForceMethod::cell_loop ? "cell loop" : "matrix-free";
}
const char* to_string(ElementFormulation e) {
  return e == ElementFormulation::mean_dilatation ? "mean dilatation" : "full integration";
}
const char* to_string(LinearSolverKind k) { return k == LinearSolverKind::direct ? "direct" : "cg-amg"; }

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

LinerModel::Impl::Impl(const meshes::HexMesh& mesh, const std::array<MaterialParameters, 3>& mats,
                       const StructureOptions& opts, MPI_Comm communicator)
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
  const auto fixed = Utilities::MPI::sum(static_cast<unsigned long long>(constraints.n_constraints()), comm);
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
    boundary_of_face[sorted_face_key(face.vertices)] = static_cast<types::boundary_id>(face.boundary);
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
    DoFTools::make_zero_boundary_constraints(dof_handler, static_cast<types::boundary_id>(d.boundary),
                                             constraints, mask);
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
        group_jxw[g * kQuadPoints + std::size_t(q)].set(l, cell_jxw[c * kQuadPoints + std::size_t(q)]);
      for (int i = 0; i < kCellDofs; ++i)
        group_local_dofs[(g * kCellDofs + std::size_t(i)) * kLanes + std::size_t(l)] = cell_local_dofs[c * kCellDofs + std::size_t(i)];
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
      dof_share[next[cell_local_dofs[c * kCellDofs + std::size_t(i)]]++] = unsigned(force_position(c, i));
}

void LinerModel::Impl::build_cell_data() {
  const std::size_t n = triangulation.n_locally_owned_active_cells();
  cell_local_dofs.resize(n * kCellDofs);
  cell_global_dofs.resize(n * kCellDofs);
  cell_inverse_jacobians.resize(n * kInverseJacobianPerCell);
  cell_jxw.resize(n * kQuadPoints);
  cell_material.resize(n);
  cell_center.resize(n);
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
    const double min_det =
        detail::cell_geometry(x, &cell_inverse_jacobians[c * kInverseJacobianPerCell], &cell_jxw[c * kQuadPoints], vol);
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
    double ue[kCellDofs] = {}, fe_[kCellDofs], Ke[kCellDofs * kCellDofs];
    detail::cell_stiffness(mat, mean_dilatation, &cell_inverse_jacobians[c * kInverseJacobianPerCell], &cell_jxw[c * kQuadPoints], ue,
                           Ke, fe_);
    Eigen::Matrix<double, kCellDofs, kCellDofs> S;
    for (int i = 0; i < kCellDofs; ++i)
      for (int j = 0; j < kCellDofs; ++j)
        S(i, j) = 0.5 * (Ke[kCellDofs * i + j] + Ke[kCellDofs * j + i]) /
                  std::sqrt(mat.density * vol[i / 3] * mat.density * vol[j / 3]);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kCellDofs, kCellDofs>> eig(S, Eigen::EigenvaluesOnly);
    const double lambda = eig.eigenvalues().maxCoeff();
    for (unsigned a = 0; a < kNodes; ++a)
      cell_stiffness.local_element(cell_local_dofs[c * kCellDofs + 3 * a]) += lambda * mat.density * vol[a];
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
  round_off_force = std::numeric_limits<double>::epsilon() * std::sqrt(Utilities::MPI::sum(round_off_force, comm));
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
  MPI_Allreduce(MPI_IN_PLACE, dofs.data(), static_cast<int>(dofs.size()), MPI_UINT64_T, MPI_MAX, comm);
  surface.dof.resize(ns);
  for (std::size_t i = 0; i < ns; ++i)
    surface.dof[i] = {dofs[3 * i], dofs[3 * i + 1], dofs[3 * i + 2]};
  surface_forces.assign(3 * ns, 0.0);
}

void LinerModel::Impl::sum_over_ranks(std::vector<double>& values) const {
  if (Utilities::MPI::n_mpi_processes(comm) > 1)
    MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_SUM, comm);
}
double LinerModel::Impl::sum_over_ranks(double value) const { return Utilities::MPI::sum(value, comm); }

void LinerModel::Impl::largest_over_ranks(double local_value, const Vector3& local_at, double* value,
                                          Vector3* at) const {
  struct {
    double value;
    int rank;
  } mine{local_value, static_cast<int>(Utilities::MPI::this_mpi_process(comm))}, top{};
  MPI_Allreduce(&mine, &top, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm);
  *at = local_at;
  MPI_Bcast(at->data(), 3, MPI_DOUBLE, top.rank, comm);
  *value = top.value;
}

void LinerModel::Impl::gather_cell(const DistributedVector& uu, std::size_t c, double* ue) const {
  const unsigned* idx = &cell_local_dofs[c * kCellDofs];
  for (int i = 0; i < kCellDofs; ++i)
    ue[i] = uu.local_element(idx[i]);
}

bool LinerModel::Impl::owned_cell_stress(const DistributedVector& uu, std::size_t c, detail::CellStress* out) const {
  double ue[kCellDofs];
  gather_cell(uu, c, ue);
  return detail::cell_stress(materials[cell_material[c]], mean_dilatation, &cell_inverse_jacobians[c * kInverseJacobianPerCell],
                             &cell_jxw[c * kQuadPoints], ue, out);
}

void LinerModel::Impl::note_inverted(Inversion& record, unsigned owned_cell, int q) const {
  if (record.cell >= 0)
    return;
  record.cell = owned_cell;
  record.q = q;
  record.where = cell_center[owned_cell];
}

void LinerModel::Impl::raise_if_inverted(const Inversion& record) const {
  struct {
    int flag;
    int rank;
  } mine{record.cell >= 0 ? 1 : 0, static_cast<int>(Utilities::MPI::this_mpi_process(comm))}, top{};
  MPI_Allreduce(&mine, &top, 1, MPI_2INT, MPI_MAXLOC, comm);
  if (top.flag == 0)
    return;
  double info[4] = {record.where[0], record.where[1], record.where[2], double(record.q)};
  MPI_Bcast(info, 4, MPI_DOUBLE, top.rank, comm);
  std::ostringstream msg;
  msg << "liner: the deformation inverts the rubber (det F <= 0) ";
  if (info[3] >= 0)
    msg << "at Gauss point " << int(info[3]) << " of";
  else
    msg << "in";
  msg << " the cell centred at (" << info[0] << ", " << info[1] << ", " << info[2]
      << ") m (reference position), time " << t << " s, step " << steps
      << "; the load or the time step (Structure/Time step safety) is too large for this mesh";
  throw InvertedElementError(msg.str(), Vector3{info[0], info[1], info[2]});
}

void LinerModel::Impl::group_force(const DistributedVector& uu, std::size_t g) const {
  using detail::kLanes;
  using detail::Lanes;
  // The group's nodal values lane by lane from its lane-major dof indices, and its forces back
  // the same way: whole SIMD registers, no per-lane inserts or extracts.
  const unsigned* idx = &group_local_dofs[g * kCellDofs * kLanes];
  Lanes ue[kCellDofs], fe[kCellDofs];
  for (int i = 0; i < kCellDofs; ++i)
    for (int l = 0; l < kLanes; ++l)
      ue[i].v[l] = uu.local_element(idx[i * kLanes + l]);
  const MaterialConstants& mat = materials[group_material[g]];
  const int bad = detail::cell_force(mat, mean_dilatation, &group_inverse_jacobians[g * kInverseJacobianPerCell],
                                     &group_jxw[g * kQuadPoints], ue, fe);
  double* out = &grouped_cell_force[g * kCellDofs * kLanes];
  group_inverted[g] = bad >= 0;
  if (bad < 0) {
    std::memcpy(out, fe, sizeof fe);
    return;
  }
  // Some cell of the group inverts: each cell alone, to say which and where.
  for (int l = 0; l < group_size[g]; ++l) {
    const std::size_t c = group_cells[g * kLanes + std::size_t(l)];
    double u1[kCellDofs], f1[kCellDofs] = {};  // an inverted cell returns before writing f1
    gather_cell(uu, c, u1);
    cell_inverted_at[c] = detail::cell_force(mat, mean_dilatation, &cell_inverse_jacobians[c * kInverseJacobianPerCell],
                                             &cell_jxw[c * kQuadPoints], u1, f1);
    for (int i = 0; i < kCellDofs; ++i)
      out[i * kLanes + l] = f1[i];
  }
}

void LinerModel::Impl::cell_loop_force(const DistributedVector& uu, const DistributedVector* vv, double beta,
                                       DistributedVector& out) const {
  const long n = static_cast<long>(cell_material.size());
  const long groups = static_cast<long>(group_size.size());
  cell_inverted_at.resize(std::size_t(n));
  // The cells in parallel into a buffer, then each vector entry sums its cells' shares in cell
  // order: the same additions in the same order whatever the thread count, so a run is the same
  // bit for bit.
  if (vv != nullptr && beta > 0.0) {
    // The Rayleigh beta pass is a dual pass, one cell at a time.
#pragma omp parallel for schedule(static)
    for (long c = 0; c < n; ++c) {
      double ue[kCellDofs], ve[kCellDofs], fe[kCellDofs];
      const unsigned* idx = &cell_local_dofs[std::size_t(c) * kCellDofs];
      for (int i = 0; i < kCellDofs; ++i) {
        ue[i] = uu.local_element(idx[i]);
        ve[i] = vv->local_element(idx[i]);
      }
      cell_inverted_at[std::size_t(c)] = detail::cell_internal_force(
          materials[cell_material[std::size_t(c)]], mean_dilatation, &cell_inverse_jacobians[std::size_t(c) * kInverseJacobianPerCell],
          &cell_jxw[std::size_t(c) * kQuadPoints], ue, ve, beta, fe);
      for (int i = 0; i < kCellDofs; ++i)
        grouped_cell_force[force_position(std::size_t(c), i)] = fe[i];
    }
    for (long g = 0; g < groups; ++g)
      group_inverted[std::size_t(g)] = 1;  // every cell has its own verdict in cell_inverted_at
  } else {
#pragma omp parallel for schedule(static)
    for (long g = 0; g < groups; ++g)
      group_force(uu, std::size_t(g));
  }
  Inversion inverted;
  for (long g = 0; g < groups; ++g) {
    if (!group_inverted[std::size_t(g)])
      continue;
    for (int l = 0; l < group_size[std::size_t(g)]; ++l) {
      const std::size_t c = group_cells[std::size_t(g) * detail::kLanes + std::size_t(l)];
      if (cell_inverted_at[c] < 0)
        continue;
      note_inverted(inverted, static_cast<unsigned>(c), cell_inverted_at[c]);
      for (int i = 0; i < kCellDofs; ++i)
        grouped_cell_force[force_position(c, i)] = 0.0;
    }
  }
  out.zero_out_ghost_values();
  const long entries = static_cast<long>(dof_share_start.size()) - 1;
#pragma omp parallel for schedule(static)
  for (long k = 0; k < entries; ++k) {
    double sum = 0.0;
    for (unsigned e = dof_share_start[std::size_t(k)]; e < dof_share_start[std::size_t(k) + 1]; ++e)
      sum += grouped_cell_force[dof_share[e]];
    out.local_element(unsigned(k)) = sum;
  }
  out.compress(VectorOperation::add);
  raise_if_inverted(inverted);
}

void LinerModel::Impl::internal_force(InternalForceMethod method, DistributedVector& out) const {
  u.update_ghost_values();
  if (method == InternalForceMethod::matrix_free)
    matrix_free_force(u, out);
  else
    cell_loop_force(u, nullptr, 0.0, out);
}

Vector3 LinerModel::Impl::body_acceleration(const Vector3& x, const Vector3& vel) const {
  const Vector3& g = frame_gravity;
  const double w = frame.omega, wd = frame.omega_dot;
  // R(-theta) g + omega^2 (x, y, 0) - 2 omega e_z x v - omega_dot e_z x x
  return {g[0] + w * w * x[0] + 2.0 * w * vel[1] + wd * x[1], g[1] + w * w * x[1] - 2.0 * w * vel[0] - wd * x[0],
          g[2]};
}

// ------------------------------------------------------------------------------------------------

LinerModel::LinerModel(const meshes::HexMesh& mesh, const std::array<MaterialParameters, 3>& materials,
                       const StructureOptions& options, MPI_Comm communicator)
    : impl_(std::make_unique<Impl>(mesh, materials, options, communicator)) {}

LinerModel::~LinerModel() = default;

std::uint64_t LinerModel::dof_count() const { return impl_->dof_handler.n_dofs(); }
std::uint64_t LinerModel::cell_count() const { return impl_->triangulation.n_global_active_cells(); }
std::uint64_t LinerModel::locally_owned_dof_count() const { return impl_->owned_dofs.n_elements(); }
unsigned LinerModel::rank_count() const { return Utilities::MPI::n_mpi_processes(impl_->comm); }

NodeOscillator LinerModel::Impl::node_oscillator(const OwnedNode& node, bool with_contact, double contact_stiffness,
                                                 double contact_damping) const {
  NodeOscillator o;
  o.cell_stiffness = node.cell_stiffness;
  o.alpha = options.rayleigh_alpha;
  o.beta = options.rayleigh_beta;
  if (with_contact) {
    o.contact_stiffness = std::max(0.0, contact_stiffness);
    o.contact_damping = std::max(0.0, contact_damping);
  }
  return o;
}

double LinerModel::critical_time_step(double contact_stiffness, double contact_damping) const {
  const Impl& m = *impl_;
  double local = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < m.nodes.size(); ++n)
    local = std::min(local, central_difference_critical_step(
                                m.node_oscillator(m.nodes[n], m.node_on_surface[n], contact_stiffness, contact_damping),
                                m.nodes[n].mass));
  return Utilities::MPI::min(local, m.comm);
}

double LinerModel::Impl::surface_mass_deficit(double dt, double contact_stiffness, double contact_damping,
                                              std::vector<std::pair<std::size_t, double>>* raise) const {
  const double dt_bare = dt / options.time_step_safety;
  double deficit = 0.0;
  bool interior_unstable = false;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const NodeOscillator o = node_oscillator(nodes[n], node_on_surface[n], contact_stiffness, contact_damping);
    if (!node_on_surface[n]) {
      // Only the contact surface gets mass: a node inside must be stable at dt as it is.
      interior_unstable = interior_unstable || central_difference_critical_step(o, nodes[n].mass) < dt_bare;
      continue;
    }
    // A hair above the closed form, so that round-off in the critical step's own closed form
    // cannot put dt above it once the mass is set.
    const double stable_mass = central_difference_stable_mass(o, dt_bare) * (1 + 1e-12);
    if (!std::isfinite(stable_mass)) {
      interior_unstable = true;
    } else if (nodes[n].mass < stable_mass) {
      deficit += stable_mass - nodes[n].mass;
      if (raise)
        raise->emplace_back(n, stable_mass);
    }
  }
  if (Utilities::MPI::max(interior_unstable ? 1 : 0, comm) > 0)
    return std::numeric_limits<double>::infinity();
  return Utilities::MPI::sum(deficit, comm);
}

double LinerModel::contact_surface_mass_needed(double dt, double contact_stiffness, double contact_damping) const {
  return impl_->surface_mass_deficit(dt, contact_stiffness, contact_damping, nullptr);
}

double LinerModel::scale_contact_surface_mass(double dt, double contact_stiffness, double contact_damping) {
  Impl& m = *impl_;
  if (m.started)
    throw std::logic_error("LinerModel::scale_contact_surface_mass: only before the first step");
  std::vector<std::pair<std::size_t, double>> raise;
  const double added = m.surface_mass_deficit(dt, contact_stiffness, contact_damping, &raise);
  if (!std::isfinite(added))
    throw TimeStepError("liner time step " + std::to_string(dt) +
                            " s is above what the cells inside the liner (or its Rayleigh alpha) allow with any "
                            "contact-surface mass",
                        m.options.time_step_safety * critical_time_step());
  for (const auto& [n, stable_mass] : raise)
    m.nodes[n].mass = stable_mass;
  m.added_mass += added;
  return added;
}

double LinerModel::mass() const {
  double local = 0.0;
  for (const OwnedNode& node : impl_->nodes)
    local += node.mass;
  return Utilities::MPI::sum(local, impl_->comm);
}

double LinerModel::added_mass() const { return impl_->added_mass; }

void LinerModel::set_time_step(double dt, double contact_stiffness, double contact_damping) {
  const double stable = impl_->options.time_step_safety * critical_time_step(contact_stiffness, contact_damping);
  if (!(dt > 0.0) || dt > stable) {
    std::ostringstream msg;
    msg << "liner time step " << dt << " s is not in (0, " << stable
        << "] s: the stable step is " << stable << " s (Structure/Time step safety = "
        << impl_->options.time_step_safety << " x the critical step of central differences for this mesh, rubber"
        << (contact_stiffness > 0 || contact_damping > 0 ? ", damping and contact spring and dashpot" : " and damping")
        << ")";
    throw TimeStepError(msg.str(), stable);
  }
  impl_->dt_previous = impl_->started ? impl_->dt : dt;
  impl_->dt = dt;
}

double LinerModel::time_step() const { return impl_->dt; }
double LinerModel::time() const { return impl_->t; }
std::uint64_t LinerModel::step_count() const { return impl_->steps; }
void LinerModel::set_frame(const FrameState& frame) {
  Impl& m = *impl_;
  m.frame = frame;
  const double c = std::cos(frame.angle), s = std::sin(frame.angle);
  const Vector3& g = frame.gravity;
  m.frame_gravity = {c * g[0] + s * g[1], -s * g[0] + c * g[1], g[2]};
}
const FrameState& LinerModel::frame() const { return impl_->frame; }
const ContactSurface& LinerModel::contact_surface() const { return impl_->surface; }
const std::vector<double>& LinerModel::surface_forces() const { return impl_->surface_forces; }

void LinerModel::set_surface_forces(const std::vector<double>& forces) {
  Impl& m = *impl_;
  if (forces.size() != m.surface_forces.size())
    throw std::invalid_argument("set_surface_forces: " + std::to_string(m.surface_forces.size()) +
                                " values (3 per surface vertex) expected, got " + std::to_string(forces.size()));
  m.surface_forces = forces;
  m.f_external = 0.0;
  for (std::size_t i = 0; i < m.surface_node.size(); ++i) {
    const int n = m.surface_node[i];
    if (n < 0)
      continue;
    for (unsigned d = 0; d < 3; ++d)
      m.f_external.local_element(m.nodes[n].dof[d]) = forces[3 * i + d];
  }
}

void LinerModel::step() {
  Impl& m = *impl_;
  if (!(m.dt > 0.0))
    throw std::logic_error("LinerModel::step: set_time_step first");
  const double beta = m.options.rayleigh_beta, alpha = m.options.rayleigh_alpha;
  m.u.update_ghost_values();
  if (beta > 0.0) {
    m.v.update_ghost_values();
    m.cell_loop_force(m.u, &m.v, beta, m.f);
  } else if (m.options.internal_force == InternalForceMethod::matrix_free) {
    m.matrix_free_force(m.u, m.f);
  } else {
    m.cell_loop_force(m.u, nullptr, 0.0, m.f);
  }
  // a^n = M^-1 (f_ext + f_body - f_int - alpha M v^{n-1/2}); the first step advances v by dt/2.
  // v^{n+1/2} = v^{n-1/2} + (dt_{n-1/2} + dt_{n+1/2}) / 2 a^n (a change of step keeps second order).
  const double h = m.started ? 0.5 * (m.dt_previous + m.dt) : 0.5 * m.dt;
  // The nodes in parallel, in fixed blocks whose powers are summed in block order: the sums do
  // not depend on the thread count either.
  constexpr std::size_t kBlock = 256;
  const long blocks = static_cast<long>((m.nodes.size() + kBlock - 1) / kBlock);
  m.block_power.resize(std::size_t(blocks));
#pragma omp parallel for schedule(static)
  for (long block = 0; block < blocks; ++block) {
    double external_power = 0, internal_power = 0, body_power = 0, damping_power = 0;
    const std::size_t end = std::min(m.nodes.size(), std::size_t(block + 1) * kBlock);
    for (std::size_t k = std::size_t(block) * kBlock; k < end; ++k) {
      const OwnedNode& node = m.nodes[k];
      Vector3 x, vel;
      for (unsigned d = 0; d < 3; ++d) {
        x[d] = node.X[d] + m.u.local_element(node.dof[d]);
        vel[d] = m.v.local_element(node.dof[d]);
      }
      const Vector3 b = m.body_acceleration(x, vel);
      for (unsigned d = 0; d < 3; ++d) {
        const unsigned i = node.dof[d];
        const double v_old = vel[d];
        double v_new = 0.0;
        const double external_i = m.f_external.local_element(i), internal_i = m.f.local_element(i);
        if (!node.fixed[d])
          v_new = v_old + h * ((external_i - internal_i) / node.mass + b[d] - alpha * v_old);
        m.v_previous.local_element(i) = v_old;
        m.v.local_element(i) = v_new;
        m.u.local_element(i) += m.dt * v_new;
        // Power at the integer step with v^n = (v^{n-1/2} + v^{n+1/2}) / 2.
        const double vn = m.started ? 0.5 * (v_old + v_new) : v_old;
        external_power += external_i * vn;
        internal_power += internal_i * vn;
        body_power += node.mass * b[d] * vn;
        damping_power += alpha * node.mass * v_old * vn;
      }
    }
    m.block_power[std::size_t(block)] = {external_power, damping_power, body_power, internal_power};
  }
  double powers[4] = {0, 0, 0, 0};
  for (const std::array<double, 4>& p : m.block_power)
    for (int k = 0; k < 4; ++k)
      powers[k] += p[std::size_t(k)];
  const double span = h;
  if (m.rank_count > 1)
    MPI_Allreduce(MPI_IN_PLACE, powers, 4, MPI_DOUBLE, MPI_SUM, m.comm);
  m.work.external_work += span * powers[0];
  m.work.damping_dissipation += span * powers[1];
  m.work.body_force_work += span * powers[2];
  m.work.strain += span * powers[3];  // internal work, rubber's share
  // The counters now run to t_n + dt/2; energies() reports t_n and takes the half step back.
  for (int k = 0; k < 4; ++k)
    m.last_power[k] = powers[k];
  m.dt_previous = m.dt;
  ++m.steps_since_start;
  m.started = true;
  m.t += m.dt;
  ++m.steps;
}

std::vector<double> LinerModel::Impl::gather_surface(const DistributedVector& values, bool add_reference) const {
  std::vector<double> out(3 * surface_node.size(), 0.0);
  for (std::size_t i = 0; i < surface_node.size(); ++i) {
    const int n = surface_node[i];
    if (n >= 0)
      for (unsigned d = 0; d < 3; ++d)
        out[3 * i + d] = (add_reference ? nodes[n].X[d] : 0.0) + values.local_element(nodes[n].dof[d]);
  }
  sum_over_ranks(out);
  return out;
}

std::vector<double> LinerModel::surface_positions() const { return impl_->gather_surface(impl_->u, true); }

std::vector<double> LinerModel::surface_velocities() const { return impl_->gather_surface(impl_->v, false); }

Vector3 LinerModel::vertex_displacement(std::uint32_t vertex) const {
  const Impl& m = *impl_;
  if (vertex >= m.mesh_vertex_count)
    throw std::out_of_range("vertex_displacement: no mesh vertex " + std::to_string(vertex));
  std::vector<double> d(3, 0.0);
  const int n = m.node_of_mesh_vertex[vertex];
  if (n >= 0)
    for (unsigned k = 0; k < 3; ++k)
      d[k] = m.u.local_element(m.nodes[n].dof[k]);
  m.sum_over_ranks(d);
  return {d[0], d[1], d[2]};
}

void LinerModel::set_displacement(const std::function<Vector3(const Vector3&)>& field) {
  Impl& m = *impl_;
  for (const OwnedNode& node : m.nodes) {
    const Vector3 val = field(node.X);
    for (unsigned d = 0; d < 3; ++d)
      m.u.local_element(node.dof[d]) = node.fixed[d] ? 0.0 : val[d];
  }
  // The state jumped: the work counters restart, from the strain energy of the new state (taken
  // when energies are next asked for, so that setting a bad state is not itself an error).
  m.work = EnergyReport{};
  for (double& p : m.last_power)
    p = 0.0;
  m.strain_reset_pending = true;
}

void LinerModel::set_velocity(const std::function<Vector3(const Vector3&)>& field) {
  Impl& m = *impl_;
  for (const OwnedNode& node : m.nodes) {
    const Vector3 val = field(node.X);
    for (unsigned d = 0; d < 3; ++d) {
      m.v.local_element(node.dof[d]) = node.fixed[d] ? 0.0 : val[d];
      m.v_previous.local_element(node.dof[d]) = m.v.local_element(node.dof[d]);
    }
  }
  m.started = false;
  m.steps_since_start = 0;
  reset_work_counters();
}

std::vector<double> LinerModel::internal_force(InternalForceMethod method, bool assembled) const {
  const Impl& m = *impl_;
  DistributedVector out(m.partitioner);
  m.u.update_ghost_values();
  if (assembled)
    m.assembled_force(m.u, out);
  else
    m.internal_force(method, out);
  std::vector<double> whole(3 * static_cast<std::size_t>(m.mesh_vertex_count), 0.0);
  for (std::uint32_t vtx = 0; vtx < m.mesh_vertex_count; ++vtx) {
    const int n = m.node_of_mesh_vertex[vtx];
    if (n >= 0)
      for (unsigned d = 0; d < 3; ++d)
        whole[3 * vtx + d] = out.local_element(m.nodes[n].dof[d]);
  }
  m.sum_over_ranks(whole);
  return whole;
}

void LinerModel::evaluate_internal_force(InternalForceMethod method, unsigned repetitions) {
  Impl& m = *impl_;
  for (unsigned r = 0; r < repetitions; ++r)
    m.internal_force(method, m.f);
}

// ---- Measures ----------------------------------------------------------------------------------

unsigned LinerModel::add_lifter_sensor(const LifterSensorDefinition& def) {
  Impl& m = *impl_;
  LifterSensor sensor;
  sensor.definition = def;
  // Typical cell size, to judge whether a sensor point lies in the rubber.
  double local_size = 0.0;
  for (std::size_t c = 0; c < m.cell_jxw.size() / kQuadPoints; ++c) {
    double vol = 0.0;
    for (int q = 0; q < kQuadPoints; ++q)
      vol += m.cell_jxw[c * kQuadPoints + q];
    local_size = std::max(local_size, std::cbrt(vol));
  }
  const double size = Utilities::MPI::max(local_size, m.comm);
  auto nearest = [&](const Vector3& p, const char* what) {
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t at = 0;
    for (std::uint32_t i = 0; i < m.mesh_vertex_count; ++i) {
      const auto& x = m.mesh_vertices[i];
      const double d = std::hypot(x[0] - p[0], x[1] - p[1], x[2] - p[2]);
      if (d < best) {
        best = d;
        at = i;
      }
    }
    if (best > 2.0 * size) {
      std::ostringstream msg;
      msg << "Sensors/Lifter: lifter sensor " << def.lifter << ": the " << what << " point (" << p[0] << ", " << p[1] << ", "
          << p[2] << ") m is " << best << " m from the nearest mesh vertex, more than two cell sizes ("
          << 2.0 * size << " m): it is not in the rubber";
      throw std::invalid_argument(msg.str());
    }
    return at;
  };
  sensor.tip_vertex = nearest(def.tip, "tip");
  // The base node in the tip node's axial layer, so both come from the same cross-section.
  sensor.base_vertex = nearest(Vector3{def.base[0], def.base[1], m.mesh_vertices[sensor.tip_vertex][2]}, "base");

  // Section: the node layer closest to the section radius under the lifter's footprint.
  auto radius = [](const Vector3& x) { return std::hypot(x[0], x[1]); };
  auto in_footprint = [&](const Vector3& x) {
    double da = std::atan2(x[1], x[0]) - def.lifter_angle;
    da = std::remainder(da, 2.0 * M_PI);
    return std::abs(da) <= def.footprint_half_angle * (1.0 + 1e-9) + 1e-12;
  };
  double layer = std::numeric_limits<double>::infinity(), gap = layer;
  for (std::uint32_t i = 0; i < m.mesh_vertex_count; ++i) {
    const auto& x = m.mesh_vertices[i];
    if (!in_footprint(x))
      continue;
    const double g = std::abs(radius(x) - def.section_radius);
    if (g < gap) {
      gap = g;
      layer = radius(x);
    }
  }
  const double tol = 1e-6 * std::max(1.0, std::abs(layer));
  std::vector<char> on_section(m.mesh_vertex_count, 0);
  for (std::uint32_t i = 0; i < m.mesh_vertex_count; ++i) {
    const auto& x = m.mesh_vertices[i];
    if (in_footprint(x) && std::abs(radius(x) - layer) <= tol) {
      on_section[i] = 1;
      sensor.section_vertices.push_back(i);
    }
  }
  if (sensor.section_vertices.empty())
    throw std::invalid_argument("Sensors/Section depth: lifter sensor " + std::to_string(def.lifter) +
                                ": the section behind the lifter catches no mesh node");
  // Inside cells: owned cells with every vertex at or inside the layer and a vertex on it.
  std::size_t c = 0;
  for (const auto& cell : m.dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    bool inside = true, touches = false;
    for (unsigned a = 0; a < kNodes; ++a) {
      const Point<3> p = cell->vertex(a);
      if (std::hypot(p[0], p[1]) > layer + tol)
        inside = false;
      if (on_section[cell->vertex_index(a)])
        touches = true;
    }
    // Only cells behind the lifter: a plate cell beside the footprint that touches its edge node
    // carries force sideways through the plate, not through the section.
    if (inside && touches && in_footprint(m.cell_center[c]))
      sensor.inside_cells.push_back(static_cast<unsigned>(c));
    ++c;
  }
  m.sensors.push_back(sensor);
  return static_cast<unsigned>(m.sensors.size() - 1);
}

LifterSensorReading LinerModel::read_lifter_sensor(unsigned index) const {
  const Impl& m = *impl_;
  if (index >= m.sensors.size())
    throw std::out_of_range("read_lifter_sensor: no sensor " + std::to_string(index));
  const LifterSensor& s = m.sensors[index];
  LifterSensorReading r;
  r.tip_displacement = vertex_displacement(s.tip_vertex);
  r.base_displacement = vertex_displacement(s.base_vertex);
  for (unsigned d = 0; d < 3; ++d)
    r.deflection += (r.tip_displacement[d] - r.base_displacement[d]) * s.definition.tangential[d];

  // The force the inside cells put on the section nodes: minus their internal forces there.
  std::vector<double> force(3, 0.0);
  m.u.update_ghost_values();
  double ue[kCellDofs], fe_[kCellDofs];
  Impl::Inversion inverted;
  for (unsigned c : s.inside_cells) {
    m.gather_cell(m.u, c, ue);
    const int bad = detail::cell_internal_force(m.materials[m.cell_material[c]], m.mean_dilatation, &m.cell_inverse_jacobians[c * kInverseJacobianPerCell],
                                                &m.cell_jxw[c * kQuadPoints], ue, nullptr, 0.0, fe_);
    if (bad >= 0) {
      m.note_inverted(inverted, c, bad);
      continue;
    }
    for (int a = 0; a < kNodes; ++a)
      if (std::binary_search(s.section_vertices.begin(), s.section_vertices.end(), m.cell_vertices[c * kNodes + a]))
        for (unsigned d = 0; d < 3; ++d)
          force[d] -= fe_[3 * a + d];
  }
  m.raise_if_inverted(inverted);
  m.sum_over_ranks(force);
  r.section_force = {force[0], force[1], force[2]};
  for (unsigned d = 0; d < 3; ++d) {
    r.section_tangential += force[d] * s.definition.tangential[d];
    r.section_radial += force[d] * s.definition.radial_inward[d];
  }
  r.section_nodes = s.section_vertices.size();
  return r;
}

Vector3 LinerModel::bolted_face_reaction() const {
  const Impl& m = *impl_;
  DistributedVector element_force(m.partitioner);
  m.u.update_ghost_values();
  if (m.options.rayleigh_beta > 0.0) {
    // The bolts also carry the stiffness-proportional damping force the step applies.
    m.v.update_ghost_values();
    m.cell_loop_force(m.u, &m.v, m.options.rayleigh_beta, element_force);
  } else {
    m.cell_loop_force(m.u, nullptr, 0.0, element_force);
  }
  // On a bolted node the rubber pushes on the shell with its elements' force, -f_int, plus the
  // body and surface forces of the node's own lumped mass, which the bolt must also carry.
  double r[3] = {0, 0, 0};
  for (std::uint32_t vtx = 0; vtx < m.mesh_vertex_count; ++vtx) {
    const int n = m.node_of_mesh_vertex[vtx];
    if (n < 0 || !m.vertex_on_bolted_face[vtx])
      continue;
    const OwnedNode& node = m.nodes[n];
    Vector3 x, vel{0, 0, 0};
    for (unsigned d = 0; d < 3; ++d)
      x[d] = node.X[d] + m.u.local_element(node.dof[d]);
    const Vector3 b = m.body_acceleration(x, vel);
    // Only held components carry a reaction; a free one moves with its node.
    for (unsigned d = 0; d < 3; ++d)
      if (node.fixed[d])
        r[d] += -element_force.local_element(node.dof[d]) + node.mass * b[d] + m.f_external.local_element(node.dof[d]);
  }
  return {m.sum_over_ranks(r[0]), m.sum_over_ranks(r[1]), m.sum_over_ranks(r[2])};
}

StressSummary LinerModel::stress_summary() const {
  const Impl& m = *impl_;
  m.u.update_ghost_values();
  double best = -1.0, energy = 0.0, max_w = 0.0;
  Vector3 at{0, 0, 0};
  m.for_each_cell_stress(m.u, [&](std::size_t c, const detail::CellStress& cs) {
    energy += cs.energy;
    max_w = std::max(max_w, cs.energy_density);
    if (cs.von_mises > best) {
      best = cs.von_mises;
      at = m.cell_center[c];
    }
  });
  StressSummary s;
  m.largest_over_ranks(best, at, &s.max_von_mises, &s.max_von_mises_at);
  s.strain_energy = m.sum_over_ranks(energy);
  s.max_strain_energy_density = Utilities::MPI::max(max_w, m.comm);
  return s;
}

double LinerModel::Impl::strain_energy_of(const DistributedVector& uu) const {
  uu.update_ghost_values();
  double energy = 0.0;
  for_each_cell_stress(uu, [&](std::size_t, const detail::CellStress& cs) { energy += cs.energy; });
  return sum_over_ranks(energy);
}

EnergyReport LinerModel::energies() const {
  const Impl& m = *impl_;
  EnergyReport e = m.work;
  // Internal work accumulated in work.strain; the stored strain energy is computed afresh, and the
  // difference between the two is what stiffness-proportional damping dissipated.
  // The counters run half a step past t_n: take that half step of every power back.
  const double back = m.started ? 0.5 * m.dt : 0.0;
  e.external_work -= back * m.last_power[0];
  e.damping_dissipation -= back * m.last_power[1];
  e.body_force_work -= back * m.last_power[2];
  const double internal_work = m.work.strain - back * m.last_power[3];
  // After a step the state holds u^{n+1} and v^{n+1/2}; the energies are those of step n, with
  // u^n = u^{n+1} - dt v^{n+1/2} and v^n the mean of the two half-step velocities, so that the
  // kinetic and the strain energy belong to the same instant.
  if (m.strain_reset_pending) {
    m.strain_reset_pending = false;
    m.strain_at_reset = m.strain_energy_of(m.u);
  }
  if (m.started) {
    DistributedVector un(m.u);
    un.add(-m.dt, m.v);
    e.strain = m.strain_energy_of(un);
  } else {
    e.strain = m.strain_energy_of(m.u);
  }
  double kinetic = 0.0;
  for (const OwnedNode& node : m.nodes)
    for (unsigned d = 0; d < 3; ++d) {
      // v^n: the mean of the half-step velocities; right after the first step, v^0 itself.
      const double vn = !m.started ? m.v.local_element(node.dof[d])
                        : m.steps_since_start == 1
                            ? m.v_previous.local_element(node.dof[d])
                            : 0.5 * (m.v.local_element(node.dof[d]) + m.v_previous.local_element(node.dof[d]));
      kinetic += 0.5 * node.mass * vn * vn;
    }
  e.kinetic = m.sum_over_ranks(kinetic);
  e.damping_dissipation += internal_work - (e.strain - m.strain_at_reset);
  return e;
}

void LinerModel::reset_work_counters() {
  impl_->work = EnergyReport{};
  for (double& p : impl_->last_power)
    p = 0.0;
  impl_->strain_reset_pending = false;
  impl_->strain_at_reset = energies().strain;
}

LifterSensorDefinition lifter_sensor_definition(const meshes::LinerProfile& profile, unsigned k, double z,
                                                double section_depth) {
  meshes::check_profile(profile);
  if (k >= profile.lifter_count)
    throw std::invalid_argument("Sensors/Lifter: lifter " + std::to_string(k) + " does not exist; the liner has " +
                                std::to_string(profile.lifter_count) + " lifters (0 to " +
                                std::to_string(static_cast<int>(profile.lifter_count) - 1) + ")");
  if (!(section_depth >= 0.0 && section_depth <= profile.plate_thickness))
    throw std::invalid_argument("Sensors/Section depth: " + std::to_string(section_depth) +
                                " m is not in [0, plate thickness = " + std::to_string(profile.plate_thickness) +
                                "] m");
  LifterSensorDefinition d;
  d.lifter = k;
  const auto points = meshes::lifter_tip_and_base(profile, k, z);
  d.tip = points[0];
  d.base = points[1];
  d.lifter_angle = (180.0 + profile.first_lifter_angle_deg + 360.0 * k / profile.lifter_count) * M_PI / 180.0;
  d.tangential = {-std::sin(d.lifter_angle), std::cos(d.lifter_angle), 0.0};
  d.radial_inward = {-std::cos(d.lifter_angle), -std::sin(d.lifter_angle), 0.0};
  d.section_radius = profile.liner_radius + section_depth;
  d.footprint_half_angle = std::asin(0.5 * profile.lifter_base_width / profile.liner_radius);
  return d;
}

}  // namespace tumbler::structure
