// LinerModel: point probes (virtual strain gauges in the rubber) and the running per-cell maxima
// of the stress that the coupler samples during a run.

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "liner_model_impl.h"

namespace tumbler::structure {

using namespace dealii;

namespace {

/// Material index (into Impl::materials) of the steel inserts, which carry no rubber strain.
constexpr unsigned char kSteel = static_cast<unsigned char>(meshes::LinerMaterial::steel) - 1;

std::string point_text(const Vector3& p) {
  std::ostringstream s;
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

}  // namespace

unsigned LinerModel::add_point_probe(const PointProbeDefinition& def) {
  Impl& m = *impl_;
  PointProbe probe;
  probe.point = def.point;
  probe.direction = probe_direction(def);  // the same on every rank: all throw or none

  // The first owned rubber cell holding the point; a steel cell holding it only shapes the message.
  long found = -1;
  bool in_steel = false;
  double xi[3] = {0, 0, 0}, x[kNodes][3];
  for (std::size_t c = 0; c < m.cell_material.size() && found < 0; ++c) {
    for (unsigned a = 0; a < kNodes; ++a)
      for (unsigned d = 0; d < 3; ++d)
        x[a][d] = m.mesh_vertices[m.cell_vertices[c * kNodes + a]][d];
    if (!locate_in_hex(x, def.point, xi))
      continue;
    if (m.cell_material[c] == kSteel)
      in_steel = true;
    else
      found = static_cast<long>(c);
  }

  // One owner, the lowest rank holding the point, so that the summed reading counts it once.
  const int rank = static_cast<int>(Utilities::MPI::this_mpi_process(m.comm));
  const int ranks = static_cast<int>(Utilities::MPI::n_mpi_processes(m.comm));
  const int owner = Utilities::MPI::min(found >= 0 ? rank : ranks, m.comm);
  if (owner == ranks) {
    const bool steel = Utilities::MPI::max(in_steel ? 1 : 0, m.comm) > 0;
    throw std::invalid_argument("point probe: the point " + point_text(def.point) +
                                " is outside the rubber: " +
                                (steel ? "it lies in a steel insert, and a probe measures rubber"
                                       : "no lifter or plate cell holds it") +
                                " (reference configuration, shell frame, metres)");
  }
  if (rank == owner) {
    probe.owned = true;
    probe.cell = static_cast<unsigned>(found);
    for (int a = 0; a < kNodes; ++a)
      probe.shape[a] = detail::shape_value(a, xi);
    detail::reference_gradients(x, xi, probe.gradients);
  }
  m.probes.push_back(probe);
  return static_cast<unsigned>(m.probes.size() - 1);
}

PointProbeReading LinerModel::read_point_probe(unsigned index) const {
  const Impl& m = *impl_;
  if (index >= m.probes.size())
    throw std::out_of_range("read_point_probe: no probe " + std::to_string(index));
  const PointProbe& probe = m.probes[index];
  m.u.update_ghost_values();
  // strain, von Mises, pressure, u_x, u_y, u_z: the owner's values, zeros elsewhere, summed.
  std::vector<double> values(6, 0.0);
  Impl::Inversion inverted;
  if (probe.owned) {
    double ue[kCellDofs];
    m.gather_cell(m.u, probe.cell, ue);
    for (int a = 0; a < kNodes; ++a)
      for (int d = 0; d < 3; ++d)
        values[3 + d] += probe.shape[a] * ue[3 * a + d];
    // The gauge's stretch |F d| with F of the interpolated u at the point itself (not the cell's
    // mean-dilatation Fbar: a gauge sees the displacement field).
    const Mat3 F = detail::point_deformation_gradient(probe.gradients, ue);
    double stretch2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      double fd = 0.0;
      for (int j = 0; j < 3; ++j)
        fd += F.m[3 * i + j] * probe.direction[j];
      stretch2 += fd * fd;
    }
    values[0] = std::sqrt(stretch2) - 1.0;
    detail::CellStress cs;
    if (m.owned_cell_stress(m.u, probe.cell, &cs)) {
      values[1] = cs.von_mises;
      values[2] = cs.pressure;
    } else {
      m.note_inverted(inverted, probe.cell, -1);
    }
  }
  m.raise_if_inverted(inverted);
  m.sum_over_ranks(values);
  PointProbeReading r;
  r.strain = values[0];
  r.von_mises = values[1];
  r.pressure = values[2];
  r.displacement = {values[3], values[4], values[5]};
  return r;
}

void LinerModel::update_stress_maxima() {
  Impl& m = *impl_;
  m.u.update_ghost_values();
  m.for_each_cell_stress(m.u, [&](std::size_t c, const detail::CellStress& cs) {
    m.cell_max_von_mises[c] = std::max(m.cell_max_von_mises[c], cs.von_mises);
    m.cell_max_abs_pressure[c] = std::max(m.cell_max_abs_pressure[c], std::abs(cs.pressure));
  });
}

void LinerModel::reset_stress_maxima() {
  Impl& m = *impl_;
  std::fill(m.cell_max_von_mises.begin(), m.cell_max_von_mises.end(), 0.0);
  std::fill(m.cell_max_abs_pressure.begin(), m.cell_max_abs_pressure.end(), 0.0);
}

void LinerModel::set_stress_maxima(const std::vector<double>& von_mises,
                                   const std::vector<double>& abs_pressure) {
  Impl& m = *impl_;
  if (von_mises.size() != m.mesh_cell_keys.size() || abs_pressure.size() != von_mises.size())
    throw std::invalid_argument("set_stress_maxima: " + std::to_string(von_mises.size()) + " and " +
                                std::to_string(abs_pressure.size()) + " values for " +
                                std::to_string(m.mesh_cell_keys.size()) + " mesh cells");
  if (m.cell_mesh_index.empty() && !m.cell_material.empty()) {
    std::map<std::array<std::uint32_t, kNodes>, std::uint32_t> mesh_cell;
    for (std::size_t c = 0; c < m.mesh_cell_keys.size(); ++c)
      mesh_cell.emplace(m.mesh_cell_keys[c], std::uint32_t(c));
    m.cell_mesh_index.resize(m.cell_material.size());
    for (std::size_t c = 0; c < m.cell_material.size(); ++c) {
      std::array<std::uint32_t, kNodes> key;
      std::copy(&m.cell_vertices[c * kNodes], &m.cell_vertices[c * kNodes] + kNodes, key.begin());
      std::sort(key.begin(), key.end());
      m.cell_mesh_index[c] = mesh_cell.at(key);
    }
  }
  for (std::size_t c = 0; c < m.cell_mesh_index.size(); ++c) {
    m.cell_max_von_mises[c] = von_mises[m.cell_mesh_index[c]];
    m.cell_max_abs_pressure[c] = abs_pressure[m.cell_mesh_index[c]];
  }
}

StressSummary LinerModel::stress_maxima() const {
  const Impl& m = *impl_;
  double best = -1.0;  // below any maximum, so a rank with cells always names one of them
  Vector3 at{0, 0, 0};
  for (std::size_t c = 0; c < m.cell_max_von_mises.size(); ++c)
    if (m.cell_max_von_mises[c] > best) {
      best = m.cell_max_von_mises[c];
      at = m.cell_center[c];
    }
  StressSummary s;
  m.largest_over_ranks(best, at, &s.max_von_mises, &s.max_von_mises_at);
  return s;
}

}  // namespace tumbler::structure
