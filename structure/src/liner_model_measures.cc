// What the liner model measures: lifter sensors, point probes, stresses, reactions and energies.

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
#include "tumbler/structure/liner_measure_steps.h"

namespace tumbler::structure {

using namespace dealii;

// ---- Measures ----------------------------------------------------------------------------------

unsigned LinerModel::add_lifter_sensor(const LifterSensorDefinition& def) {
  Impl& m = *impl_;
  // Typical cell size, to judge whether a sensor point lies in the rubber.
  double local_size = 0.0;
  for (std::size_t c = 0; c < m.cell_jxw.size() / kQuadPoints; ++c) {
    double vol = 0.0;
    for (int q = 0; q < kQuadPoints; ++q)
      vol += m.cell_jxw[c * kQuadPoints + q];
    local_size = std::max(local_size, std::cbrt(vol));
  }
  const double size = Utilities::MPI::max(local_size, m.comm);
  LifterSensor sensor;
  sensor.definition = def;
  // The owned cells' inside cells: each rank sums the section force of its own.
  sensor.nodes = lifter_sensor_nodes(def, m.mesh_vertices, m.cell_vertices, m.cell_center, size);
  m.sensors.push_back(sensor);
  return static_cast<unsigned>(m.sensors.size() - 1);
}

LifterSensorReading LinerModel::read_lifter_sensor(unsigned index) const {
  const Impl& m = *impl_;
  if (index >= m.sensors.size())
    throw std::out_of_range("read_lifter_sensor: no sensor " + std::to_string(index));
  const LifterSensor& s = m.sensors[index];
  LifterSensorReading r;
  r.tip_displacement = vertex_displacement(s.nodes.tip_vertex);
  r.base_displacement = vertex_displacement(s.nodes.base_vertex);
  for (unsigned d = 0; d < 3; ++d)
    r.deflection += (r.tip_displacement[d] - r.base_displacement[d]) * s.definition.tangential[d];

  // The force the inside cells put on the section nodes: minus their internal forces there.
  std::vector<double> force(3, 0.0);
  m.u.update_ghost_values();
  double ue[kCellDofs], fe_[kCellDofs];
  Impl::Inversion inverted;
  for (std::uint32_t c : s.nodes.inside_cells) {
    m.gather_cell(m.u, c, ue);
    const int bad =
        detail::cell_damped_force(m.materials[m.cell_material[c]], m.mean_dilatation,
                                  &m.cell_inverse_jacobians[c * kInverseJacobianPerCell],
                                  &m.cell_jxw[c * kQuadPoints], ue, nullptr, 0.0, fe_);
    if (bad >= 0) {
      m.note_inverted(inverted, c, bad);
      continue;
    }
    for (int a = 0; a < kNodes; ++a)
      if (std::binary_search(s.nodes.section_vertices.begin(), s.nodes.section_vertices.end(),
                             m.cell_vertices[c * kNodes + a]))
        for (unsigned d = 0; d < 3; ++d)
          force[d] -= fe_[3 * a + d];
  }
  m.raise_if_inverted(inverted);
  m.sum_over_ranks(force);
  set_section_force(s.definition, s.nodes, force.data(), r);
  return r;
}

Vector3 LinerModel::bolted_face_reaction() const {
  const Impl& m = *impl_;
  DistributedVector element_force(m.partitioner);
  m.u.update_ghost_values();
  if (m.options.rayleigh_beta > 0.0) {
    // The bolts also carry the stiffness-proportional damping force the step applies.
    m.v.update_ghost_values();
    m.model_force_by_cell_loop(m.u, &m.v, m.options.rayleigh_beta, element_force);
  } else {
    m.model_force_by_cell_loop(m.u, nullptr, 0.0, element_force);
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
        r[d] += -element_force.local_element(node.dof[d]) + node.mass * b[d] +
                m.f_external.local_element(node.dof[d]);
  }
  return {m.sum_over_ranks(r[0]), m.sum_over_ranks(r[1]), m.sum_over_ranks(r[2])};
}

StressSummary LinerModel::stress_summary() const {
  const Impl& m = *impl_;
  m.u.update_ghost_values();
  double best = -1.0, energy = 0.0, max_w = 0.0, least_J = 2.0;
  Vector3 at{0, 0, 0}, least_J_at{0, 0, 0};
  m.for_each_cell_stress(m.u, [&](std::size_t c, const detail::CellStress& cs) {
    energy += cs.energy;
    max_w = std::max(max_w, cs.energy_density);
    if (cs.von_mises > best) {
      best = cs.von_mises;
      at = m.cell_center[c];
    }
    if (cs.smallest_volume_ratio < least_J) {
      least_J = cs.smallest_volume_ratio;
      least_J_at = m.cell_center[c];
    }
  });
  StressSummary s;
  m.largest_over_ranks(best, at, &s.max_von_mises, &s.max_von_mises_at);
  // The smallest ratio is the largest of its negative.
  double neg_J;
  m.largest_over_ranks(-least_J, least_J_at, &neg_J, &s.smallest_volume_ratio_at);
  s.smallest_volume_ratio = -neg_J;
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
  if (m.strain_reset_pending) {
    m.strain_reset_pending = false;
    m.strain_at_reset = m.strain_energy_of(m.u);
  }
  // After a step the state holds u^{n+1} and v^{n+1/2}; the energies are those of step n, with
  // u^n = u^{n+1} - dt v^{n+1/2} and v^n the mean of the two half-step velocities (right after the
  // first step, v^0 itself), so that the kinetic and the strain energy belong to one instant.
  double strain;
  if (m.started) {
    DistributedVector un(m.u);
    un.add(-m.dt, m.v);
    strain = m.strain_energy_of(un);
  } else {
    strain = m.strain_energy_of(m.u);
  }
  double kinetic = 0.0;
  for (const OwnedNode& node : m.nodes)
    for (unsigned d = 0; d < 3; ++d) {
      const double vn =
          !m.started ? m.v.local_element(node.dof[d])
          : m.steps_since_start == 1
              ? m.v_previous.local_element(node.dof[d])
              : 0.5 * (m.v.local_element(node.dof[d]) + m.v_previous.local_element(node.dof[d]));
      kinetic += 0.5 * node.mass * vn * vn;
    }
  return energies_at_step(m.work, m.last_power, m.started ? 0.5 * m.dt : 0.0, strain,
                          m.strain_at_reset, m.sum_over_ranks(kinetic));
}

void LinerModel::reset_work_counters() {
  impl_->work = EnergyReport{};
  for (double& p : impl_->last_power)
    p = 0.0;
  impl_->strain_reset_pending = false;
  impl_->strain_at_reset = energies().strain;
}

}  // namespace tumbler::structure
