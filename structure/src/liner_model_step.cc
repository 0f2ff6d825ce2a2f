// The explicit step: the cell loop internal force, the stable step and mass scaling, central differences in the turning frame.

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
#include "tumbler/structure/explicit_step_rules.h"

namespace tumbler::structure {

using namespace dealii;

void LinerModel::Impl::sum_over_ranks(std::vector<double>& values) const {
  if (Utilities::MPI::n_mpi_processes(comm) > 1)
    MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_SUM,
                  comm);
}
double LinerModel::Impl::sum_over_ranks(double value) const {
  return Utilities::MPI::sum(value, comm);
}

void LinerModel::Impl::largest_over_ranks(double local_value,
                                          const Vector3& local_at,
                                          double* value,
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

bool LinerModel::Impl::owned_cell_stress(const DistributedVector& uu,
                                         std::size_t c,
                                         detail::CellStress* out) const {
  double ue[kCellDofs];
  gather_cell(uu, c, ue);
  return detail::cell_stress(materials[cell_material[c]], mean_dilatation,
                             &cell_inverse_jacobians[c * kInverseJacobianPerCell],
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
  throw inverted_cell_error(Vector3{info[0], info[1], info[2]}, int(info[3]), t, steps);
}

void LinerModel::Impl::group_elastic_force(const DistributedVector& uu, std::size_t g) const {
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
  const int bad = detail::cell_elastic_force(mat, mean_dilatation,
                                             &group_inverse_jacobians[g * kInverseJacobianPerCell],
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
    cell_inverted_at[c] = detail::cell_elastic_force(
        mat, mean_dilatation, &cell_inverse_jacobians[c * kInverseJacobianPerCell],
        &cell_jxw[c * kQuadPoints], u1, f1);
    for (int i = 0; i < kCellDofs; ++i)
      out[i * kLanes + l] = f1[i];
  }
}

void LinerModel::Impl::model_force_by_cell_loop(const DistributedVector& uu,
                                                const DistributedVector* vv,
                                                double beta,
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
      cell_inverted_at[std::size_t(c)] = detail::cell_damped_force(
          materials[cell_material[std::size_t(c)]], mean_dilatation,
          &cell_inverse_jacobians[std::size_t(c) * kInverseJacobianPerCell],
          &cell_jxw[std::size_t(c) * kQuadPoints], ue, ve, beta, fe);
      for (int i = 0; i < kCellDofs; ++i)
        grouped_cell_force[force_position(std::size_t(c), i)] = fe[i];
    }
    for (long g = 0; g < groups; ++g)
      group_inverted[std::size_t(g)] = 1;  // every cell has its own verdict in cell_inverted_at
  } else {
#pragma omp parallel for schedule(static)
    for (long g = 0; g < groups; ++g)
      group_elastic_force(uu, std::size_t(g));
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

void LinerModel::Impl::model_internal_force(InternalForceMethod method,
                                            DistributedVector& out) const {
  u.update_ghost_values();
  if (method == InternalForceMethod::matrix_free)
    model_force_matrix_free(u, out);
  else
    model_force_by_cell_loop(u, nullptr, 0.0, out);
}

Vector3 LinerModel::Impl::body_acceleration(const Vector3& x, const Vector3& vel) const {
  const Vector3& g = frame_gravity;
  const double w = frame.omega, wd = frame.omega_dot;
  // R(-theta) g + omega^2 (x, y, 0) - 2 omega e_z x v - omega_dot e_z x x
  return {g[0] + w * w * x[0] + 2.0 * w * vel[1] + wd * x[1],
          g[1] + w * w * x[1] - 2.0 * w * vel[0] - wd * x[0], g[2]};
}

NodeOscillator LinerModel::Impl::node_oscillator(const OwnedNode& node,
                                                 bool with_contact,
                                                 double contact_stiffness,
                                                 double contact_damping) const {
  return structure::node_oscillator(node.cell_stiffness, options, with_contact, contact_stiffness,
                                    contact_damping);
}

double LinerModel::critical_time_step(double contact_stiffness, double contact_damping) const {
  const Impl& m = *impl_;
  double local = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < m.nodes.size(); ++n)
    local = std::min(local, central_difference_critical_step(
                                m.node_oscillator(m.nodes[n], m.node_on_surface[n],
                                                  contact_stiffness, contact_damping),
                                m.nodes[n].mass));
  return Utilities::MPI::min(local, m.comm);
}

double LinerModel::Impl::surface_mass_deficit(
    double dt,
    double contact_stiffness,
    double contact_damping,
    std::vector<std::pair<std::size_t, double>>* raise) const {
  SurfaceMassDeficit d = structure::surface_mass_deficit(
      nodes.size(), dt / options.time_step_safety, [&](std::size_t n) {
        return ScaledNode{
            nodes[n].mass, node_on_surface[n] != 0,
            node_oscillator(nodes[n], node_on_surface[n], contact_stiffness, contact_damping)};
      });
  if (Utilities::MPI::max(d.interior_unstable ? 1 : 0, comm) > 0)
    return std::numeric_limits<double>::infinity();
  if (raise)
    *raise = std::move(d.raise);
  return Utilities::MPI::sum(d.deficit, comm);
}

double LinerModel::contact_surface_mass_needed(double dt,
                                               double contact_stiffness,
                                               double contact_damping) const {
  return impl_->surface_mass_deficit(dt, contact_stiffness, contact_damping, nullptr);
}

double LinerModel::scale_contact_surface_mass(double dt,
                                              double contact_stiffness,
                                              double contact_damping) {
  Impl& m = *impl_;
  if (m.started)
    throw std::logic_error("LinerModel::scale_contact_surface_mass: only before the first step");
  std::vector<std::pair<std::size_t, double>> raise;
  const double added = m.surface_mass_deficit(dt, contact_stiffness, contact_damping, &raise);
  if (!std::isfinite(added))
    throw interior_time_step_error(dt, m.options.time_step_safety * critical_time_step());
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

double LinerModel::added_mass() const {
  return impl_->added_mass;
}

void LinerModel::set_time_step(double dt, double contact_stiffness, double contact_damping) {
  const double stable =
      impl_->options.time_step_safety * critical_time_step(contact_stiffness, contact_damping);
  check_time_step(dt, stable, impl_->options, contact_stiffness, contact_damping);
  impl_->dt_previous = impl_->started ? impl_->dt : dt;
  impl_->dt = dt;
}

double LinerModel::time_step() const {
  return impl_->dt;
}
double LinerModel::time() const {
  return impl_->t;
}
std::uint64_t LinerModel::step_count() const {
  return impl_->steps;
}
void LinerModel::set_frame(const FrameState& frame) {
  Impl& m = *impl_;
  m.frame = frame;
  const double c = std::cos(frame.angle), s = std::sin(frame.angle);
  const Vector3& g = frame.gravity;
  m.frame_gravity = {c * g[0] + s * g[1], -s * g[0] + c * g[1], g[2]};
}
const FrameState& LinerModel::frame() const {
  return impl_->frame;
}
const ContactSurface& LinerModel::contact_surface() const {
  return impl_->surface;
}
const std::vector<double>& LinerModel::surface_forces() const {
  return impl_->surface_forces;
}

void LinerModel::set_surface_forces(const std::vector<double>& forces) {
  Impl& m = *impl_;
  if (forces.size() != m.surface_forces.size())
    throw std::invalid_argument("set_surface_forces: " + std::to_string(m.surface_forces.size()) +
                                " values (3 per surface vertex) expected, got " +
                                std::to_string(forces.size()));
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
    m.model_force_by_cell_loop(m.u, &m.v, beta, m.f);
  } else if (m.options.internal_force == InternalForceMethod::matrix_free) {
    m.model_force_matrix_free(m.u, m.f);
  } else {
    m.model_force_by_cell_loop(m.u, nullptr, 0.0, m.f);
  }
  // a^n = M^-1 (f_ext + f_body - f_int - alpha M v^{n-1/2}); the first step advances v by dt/2.
  // v^{n+1/2} = v^{n-1/2} + (dt_{n-1/2} + dt_{n+1/2}) / 2 a^n (a change of step keeps second order).
  const double h = m.started ? 0.5 * (m.dt_previous + m.dt) : 0.5 * m.dt;
  // The body acceleration at a node's current position and velocity v^{n-1/2} (returned in vel).
  auto body_acceleration_at_node = [&m](const OwnedNode& node, Vector3& vel) {
    Vector3 x;
    for (unsigned d = 0; d < 3; ++d) {
      x[d] = node.X[d] + m.u.local_element(node.dof[d]);
      vel[d] = m.v.local_element(node.dof[d]);
    }
    return m.body_acceleration(x, vel);
  };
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
      if (m.node_leader[k] >= 0)
        continue;  // a follower moves with its leader, after this loop
      const OwnedNode& node = m.nodes[k];
      // A tied pair moves as one node: both masses, both nodes' forces (the body force per unit
      // mass is the same at both ends: it does not depend on z).
      const OwnedNode* twin =
          m.node_follower[k] >= 0 ? &m.nodes[std::size_t(m.node_follower[k])] : nullptr;
      const double mass = twin ? node.mass + twin->mass : node.mass;
      Vector3 vel;
      const Vector3 b = body_acceleration_at_node(node, vel);
      for (unsigned d = 0; d < 3; ++d) {
        const unsigned i = node.dof[d];
        const double v_old = vel[d];
        double v_new = 0.0;
        const double external_i = m.f_external.local_element(i), internal_i = m.f.local_element(i);
        const double pair_force =
            twin ? m.f_external.local_element(twin->dof[d]) - m.f.local_element(twin->dof[d]) : 0.0;
        if (!node.fixed[d])
          v_new =
              v_old + h * ((external_i - internal_i + pair_force) / mass + b[d] - alpha * v_old);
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
  // The followers take their leaders' new velocity and displacement; their own forces and mass
  // do work at that velocity (in tie order, after the blocks: the same sums on any thread count).
  for (const auto& [leader, follower] : m.periodic_ties) {
    const OwnedNode& node = m.nodes[follower];
    Vector3 vel;
    const Vector3 b = body_acceleration_at_node(node, vel);
    for (unsigned d = 0; d < 3; ++d) {
      const unsigned i = node.dof[d], li = m.nodes[leader].dof[d];
      const double v_old = vel[d], v_new = m.v.local_element(li);
      m.v_previous.local_element(i) = v_old;
      m.v.local_element(i) = v_new;
      m.u.local_element(i) = m.u.local_element(li);
      const double vn = m.started ? 0.5 * (v_old + v_new) : v_old;
      powers[0] += m.f_external.local_element(i) * vn;
      powers[3] += m.f.local_element(i) * vn;
      powers[2] += node.mass * b[d] * vn;
      powers[1] += alpha * node.mass * v_old * vn;
    }
  }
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

void LinerModel::Impl::copy_to_followers() {
  for (const auto& [leader, follower] : periodic_ties)
    for (unsigned d = 0; d < 3; ++d) {
      const unsigned i = nodes[follower].dof[d], li = nodes[leader].dof[d];
      u.local_element(i) = u.local_element(li);
      v.local_element(i) = v.local_element(li);
      v_previous.local_element(i) = v_previous.local_element(li);
    }
}

std::vector<double> LinerModel::Impl::gather_surface(const DistributedVector& values,
                                                     bool add_reference) const {
  std::vector<double> out(3 * surface_node.size(), 0.0);
  for (std::size_t i = 0; i < surface_node.size(); ++i) {
    const int n = surface_node[i];
    if (n >= 0)
      for (unsigned d = 0; d < 3; ++d)
        out[3 * i + d] =
            (add_reference ? nodes[n].X[d] : 0.0) + values.local_element(nodes[n].dof[d]);
  }
  sum_over_ranks(out);
  return out;
}

std::vector<double> LinerModel::surface_positions() const {
  return impl_->gather_surface(impl_->u, true);
}

std::vector<double> LinerModel::surface_velocities() const {
  return impl_->gather_surface(impl_->v, false);
}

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
  m.copy_to_followers();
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
  m.copy_to_followers();
  m.started = false;
  m.steps_since_start = 0;
  reset_work_counters();
}

void LinerModel::set_state(const std::vector<double>& u, const std::vector<double>& v) {
  Impl& m = *impl_;
  const std::size_t n = 3 * std::size_t(m.mesh_vertex_count);
  if (u.size() != n || v.size() != n)
    throw std::invalid_argument("LinerModel::set_state: " + std::to_string(n) +
                                " values (3 per mesh vertex) expected, got " +
                                std::to_string(u.size()) + " and " + std::to_string(v.size()));
  for (std::uint32_t vtx = 0; vtx < m.mesh_vertex_count; ++vtx) {
    const int k = m.node_of_mesh_vertex[vtx];
    if (k < 0)
      continue;
    for (unsigned d = 0; d < 3; ++d) {
      const unsigned i = m.nodes[std::size_t(k)].dof[d];
      m.u.local_element(i) = u[3 * vtx + d];
      m.v.local_element(i) = v[3 * vtx + d];
    }
  }
}

std::vector<double> LinerModel::internal_force(InternalForceMethod method, bool assembled) const {
  const Impl& m = *impl_;
  DistributedVector out(m.partitioner);
  m.u.update_ghost_values();
  if (assembled)
    m.model_force_assembled(m.u, out);
  else
    m.model_internal_force(method, out);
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
    m.model_internal_force(method, m.f);
}

}  // namespace tumbler::structure
