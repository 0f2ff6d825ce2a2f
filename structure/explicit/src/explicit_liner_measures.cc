// The explicit liner's measures (explicit_liner_measures.h): sensors, probes, stresses and the
// step margin from the liner's own state, on the host.

#include "tumbler/structure/explicit/explicit_liner_measures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tumbler/structure/explicit/cell_eigenvalue.h"
#include "tumbler/structure/explicit/explicit_liner.h"
#include "tumbler/structure/explicit_stability.h"
#include "tumbler/structure/explicit_step_rules.h"
#include "tumbler/structure/kernel/hex_cell_kernel.h"
#include "tumbler/structure/liner_measure_steps.h"

namespace tumbler::structure {

namespace {

using detail::kNodes;
using detail::kQuadPoints;
constexpr int kCellDofs = 3 * kNodes;
constexpr int kInverseJacobians = 9 * kQuadPoints;

/// Material index (into the setup's materials) of the steel inserts, which carry no rubber strain.
constexpr std::uint8_t kSteel = static_cast<std::uint8_t>(meshes::LinerMaterial::steel) - 1;

std::string point_text(const Vector3& p) {
  std::ostringstream s;
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

}  // namespace

ExplicitLinerMeasures::ExplicitLinerMeasures(const ExplicitLiner& liner)
    : liner_(liner), setup_(liner.setup()) {
  reset_stress_maxima();
}

const ContactSurface& ExplicitLinerMeasures::contact_surface() const {
  return setup_.surface;
}

const std::vector<double>& ExplicitLinerMeasures::u() const {
  if (u_revision_ != liner_.state_revision()) {
    u_ = liner_.displacements();
    u_revision_ = liner_.state_revision();
  }
  return u_;
}

void ExplicitLinerMeasures::gather(std::size_t c, double* ue) const {
  const std::vector<double>& uu = u();
  for (int a = 0; a < kNodes; ++a) {
    const std::size_t n = setup_.cell_nodes[c * kNodes + std::size_t(a)];
    for (int d = 0; d < 3; ++d)
      ue[3 * a + d] = uu[3 * n + std::size_t(d)];
  }
}

const std::vector<ExplicitLiner::CellStressValues>& ExplicitLinerMeasures::cell_stresses() const {
  if (stresses_revision_ == liner_.state_revision())
    return stresses_;
  // Evaluated where the state lives: on a device only the values cross, not u.
  stresses_ = liner_.cell_stresses();
  for (std::size_t c = 0; c < stresses_.size(); ++c)
    if (std::isnan(stresses_[c].von_mises)) {
      const Vector3& at = setup_.cell_center[c];
      std::ostringstream msg;
      msg << "liner: the cell centred at " << point_text(at)
          << " m is inverted (det F <= 0 at a Gauss point) at t = " << liner_.time() << " s";
      throw InvertedElementError(msg.str(), at);
    }
  stresses_revision_ = liner_.state_revision();
  return stresses_;
}

unsigned ExplicitLinerMeasures::add_lifter_sensor(const LifterSensorDefinition& def) {
  double size = 0.0;
  for (std::size_t c = 0; c < setup_.cell_count; ++c) {
    double vol = 0.0;
    for (int q = 0; q < kQuadPoints; ++q)
      vol += setup_.cell_jxw[c * kQuadPoints + std::size_t(q)];
    size = std::max(size, std::cbrt(vol));
  }
  sensors_.push_back({def, lifter_sensor_nodes(def, setup_.reference_position, setup_.cell_nodes,
                                               setup_.cell_center, size)});
  return unsigned(sensors_.size() - 1);
}

LifterSensorReading ExplicitLinerMeasures::read_lifter_sensor(unsigned index) const {
  if (index >= sensors_.size())
    throw std::out_of_range("read_lifter_sensor: no sensor " + std::to_string(index));
  const Sensor& s = sensors_[index];
  const std::vector<double>& uu = u();
  LifterSensorReading r;
  for (unsigned d = 0; d < 3; ++d) {
    r.tip_displacement[d] = uu[3 * s.nodes.tip_vertex + d];
    r.base_displacement[d] = uu[3 * s.nodes.base_vertex + d];
    r.deflection += (r.tip_displacement[d] - r.base_displacement[d]) * s.definition.tangential[d];
  }
  // The force the inside cells put on the section nodes: minus their internal forces there. The
  // cells' forces side by side (a full-length lifter has hundreds behind its section), then
  // summed in cell order, so the reading is the same on any thread count.
  u();  // the copy, before the threads read it
  const std::vector<std::uint32_t>& cells = s.nodes.inside_cells;
  const long n = long(cells.size());
  std::vector<double> fe(cells.size() * kCellDofs);
  long inverted = n;
#pragma omp parallel for schedule(static) reduction(min : inverted)
  for (long k = 0; k < n; ++k) {
    const std::uint32_t c = cells[std::size_t(k)];
    double ue[kCellDofs];
    gather(c, ue);
    if (detail::cell_damped_force(
            setup_.materials[setup_.cell_material[c]], setup_.mean_dilatation,
            &setup_.cell_inverse_jacobians[std::size_t(c) * kInverseJacobians],
            &setup_.cell_jxw[std::size_t(c) * kQuadPoints], ue, nullptr, 0.0,
            &fe[std::size_t(k) * kCellDofs]) >= 0)
      inverted = std::min(inverted, k);
  }
  if (inverted < n) {
    const Vector3& at = setup_.cell_center[cells[std::size_t(inverted)]];
    throw InvertedElementError("liner: the cell centred at " + point_text(at) +
                                   " m, behind lifter sensor " +
                                   std::to_string(s.definition.lifter) + ", is inverted",
                               at);
  }
  double force[3] = {0, 0, 0};
  for (std::size_t k = 0; k < cells.size(); ++k)
    for (int a = 0; a < kNodes; ++a)
      if (std::binary_search(s.nodes.section_vertices.begin(), s.nodes.section_vertices.end(),
                             setup_.cell_nodes[std::size_t(cells[k]) * kNodes + std::size_t(a)]))
        for (int d = 0; d < 3; ++d)
          force[d] -= fe[k * kCellDofs + std::size_t(3 * a + d)];
  set_section_force(s.definition, s.nodes, force, r);
  return r;
}

unsigned ExplicitLinerMeasures::add_point_probe(const PointProbeDefinition& def) {
  Probe probe;
  probe.direction = probe_direction(def);
  // The first rubber cell holding the point; a steel cell holding it only shapes the message.
  bool found = false, in_steel = false;
  double xi[3] = {0, 0, 0}, x[kNodes][3];
  for (std::size_t c = 0; c < setup_.cell_count && !found; ++c) {
    for (int a = 0; a < kNodes; ++a)
      for (int d = 0; d < 3; ++d)
        x[a][d] =
            setup_
                .reference_position[setup_.cell_nodes[c * kNodes + std::size_t(a)]][std::size_t(d)];
    if (!locate_in_hex(x, def.point, xi))
      continue;
    if (setup_.cell_material[c] == kSteel) {
      in_steel = true;
    } else {
      found = true;
      probe.cell = std::uint32_t(c);
    }
  }
  if (!found)
    throw std::invalid_argument("point probe: the point " + point_text(def.point) +
                                " is outside the rubber: " +
                                (in_steel ? "it lies in a steel insert, and a probe measures rubber"
                                          : "no lifter or plate cell holds it") +
                                " (reference configuration, shell frame, metres)");
  for (int a = 0; a < kNodes; ++a)
    probe.shape[a] = detail::shape_value(a, xi);
  detail::reference_gradients(x, xi, probe.gradients);
  probes_.push_back(probe);
  return unsigned(probes_.size() - 1);
}

PointProbeReading ExplicitLinerMeasures::read_point_probe(unsigned index) const {
  if (index >= probes_.size())
    throw std::out_of_range("read_point_probe: no probe " + std::to_string(index));
  const Probe& probe = probes_[index];
  double ue[kCellDofs];
  gather(probe.cell, ue);
  PointProbeReading r;
  for (int a = 0; a < kNodes; ++a)
    for (unsigned d = 0; d < 3; ++d)
      r.displacement[d] += probe.shape[a] * ue[3 * a + int(d)];
  // The gauge's stretch |F d| with F of the interpolated u at the point itself (not the cell's
  // mean-dilatation Fbar: a gauge sees the displacement field).
  const Mat3 F = detail::point_deformation_gradient(probe.gradients, ue);
  double stretch2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    double fd = 0.0;
    for (int j = 0; j < 3; ++j)
      fd += F.m[3 * i + j] * probe.direction[std::size_t(j)];
    stretch2 += fd * fd;
  }
  r.strain = std::sqrt(stretch2) - 1.0;
  detail::CellStress cs;
  if (!detail::cell_stress(
          setup_.materials[setup_.cell_material[probe.cell]], setup_.mean_dilatation,
          &setup_.cell_inverse_jacobians[std::size_t(probe.cell) * kInverseJacobians],
          &setup_.cell_jxw[std::size_t(probe.cell) * kQuadPoints], ue, &cs)) {
    const Vector3& at = setup_.cell_center[probe.cell];
    throw InvertedElementError("liner: the cell of the point probe at " +
                                   point_text(setup_.cell_center[probe.cell]) + " m is inverted",
                               at);
  }
  r.von_mises = cs.von_mises;
  r.pressure = cs.pressure;
  return r;
}

StressSummary ExplicitLinerMeasures::stress_summary() const {
  const std::vector<ExplicitLiner::CellStressValues>& cells = cell_stresses();
  StressSummary s;
  double best = -1.0;
  s.smallest_volume_ratio = 2.0;
  // In cell order, as LinerModel's: the first cell of an equal maximum names it.
  for (std::size_t c = 0; c < cells.size(); ++c) {
    s.strain_energy += cells[c].energy;
    s.max_strain_energy_density = std::max(s.max_strain_energy_density, cells[c].energy_density);
    if (cells[c].von_mises > best) {
      best = cells[c].von_mises;
      s.max_von_mises_at = setup_.cell_center[c];
    }
    if (cells[c].smallest_volume_ratio < s.smallest_volume_ratio) {
      s.smallest_volume_ratio = cells[c].smallest_volume_ratio;
      s.smallest_volume_ratio_at = setup_.cell_center[c];
    }
  }
  s.max_von_mises = std::max(best, 0.0);
  return s;
}

void ExplicitLinerMeasures::update_stress_maxima() {
  const std::vector<ExplicitLiner::CellStressValues>& cells = cell_stresses();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    cell_max_von_mises_[c] = std::max(cell_max_von_mises_[c], cells[c].von_mises);
    cell_max_abs_pressure_[c] = std::max(cell_max_abs_pressure_[c], std::abs(cells[c].pressure));
  }
}

void ExplicitLinerMeasures::reset_stress_maxima() {
  cell_max_von_mises_.assign(setup_.cell_count, 0.0);
  cell_max_abs_pressure_.assign(setup_.cell_count, 0.0);
}

void ExplicitLinerMeasures::set_stress_maxima(const std::vector<double>& von_mises,
                                              const std::vector<double>& abs_pressure) {
  if (von_mises.size() != setup_.cell_count || abs_pressure.size() != setup_.cell_count)
    throw std::invalid_argument("set_stress_maxima: " + std::to_string(von_mises.size()) + " and " +
                                std::to_string(abs_pressure.size()) + " values for " +
                                std::to_string(setup_.cell_count) + " cells");
  cell_max_von_mises_ = von_mises;
  cell_max_abs_pressure_ = abs_pressure;
}

StressSummary ExplicitLinerMeasures::stress_maxima() const {
  StressSummary s;
  double best = -1.0;
  for (std::size_t c = 0; c < cell_max_von_mises_.size(); ++c)
    if (cell_max_von_mises_[c] > best) {
      best = cell_max_von_mises_[c];
      s.max_von_mises_at = setup_.cell_center[c];
    }
  s.max_von_mises = std::max(best, 0.0);
  return s;
}

StepMargin ExplicitLinerMeasures::step_margin(double contact_stiffness,
                                              double contact_damping,
                                              double strain_floor) const {
  const long n = long(setup_.cell_count);
  std::vector<double> lambda(setup_.cell_count);
  std::vector<unsigned char> strained(setup_.cell_count);
  u();  // the copy, before the threads read it
#pragma omp parallel for schedule(dynamic, 64)
  for (long c = 0; c < n; ++c) {
    const std::size_t k = std::size_t(c);
    double ue[kCellDofs];
    gather(k, ue);
    Mat3 F[kQuadPoints];
    detail::deformation_gradients(&setup_.cell_inverse_jacobians[k * kInverseJacobians], ue, F);
    strained[k] = largest_green_strain(F) > strain_floor;
    lambda[k] = strained[k]
                    ? cell_largest_eigenvalue(
                          setup_.materials[setup_.cell_material[k]], setup_.mean_dilatation,
                          &setup_.cell_inverse_jacobians[k * kInverseJacobians],
                          &setup_.cell_jxw[k * kQuadPoints], &setup_.cell_node_mass[k * kNodes], ue)
                    : setup_.cell_lambda[k];
  }
  StepMargin out;
  out.largest_stiffening = 1.0;
  out.stiffest_cell = setup_.cell_count ? setup_.cell_center[0] : Vector3{0, 0, 0};
  // The nodes' cell stiffnesses, summed in cell order as the setup's.
  std::vector<double> C(setup_.node_count, 0.0);
  for (std::size_t c = 0; c < setup_.cell_count; ++c) {
    out.strained_cells += strained[c];
    const double ratio = lambda[c] / setup_.cell_lambda[c];
    if (ratio > out.largest_stiffening) {
      out.largest_stiffening = ratio;
      out.stiffest_cell = setup_.cell_center[c];
    }
    for (int a = 0; a < kNodes; ++a)
      C[setup_.cell_nodes[c * kNodes + std::size_t(a)]] +=
          lambda[c] * setup_.cell_node_mass[c * kNodes + std::size_t(a)];
  }
  out.critical_time_step = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < setup_.node_count; ++k) {
    if (!(setup_.mass[k] > 0.0))
      continue;
    const NodeOscillator o =
        node_oscillator(C[k], setup_.options, setup_.surface_vertex_of_node[k] >= 0,
                        contact_stiffness, contact_damping);
    const double step = central_difference_critical_step(o, setup_.mass[k]);
    if (step < out.critical_time_step) {
      out.critical_time_step = step;
      out.critical_node = setup_.reference_position[k];
    }
  }
  return out;
}

}  // namespace tumbler::structure
