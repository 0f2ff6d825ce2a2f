// LinerModel: point probes (virtual strain gauges in the rubber) and the running per-cell maxima
// of the stress that the coupler samples during a run.

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/geometry_info.h>
#include <deal.II/base/mpi.h>
#include <deal.II/fe/mapping.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "liner_model_impl.h"

namespace tumbler::structure {

using namespace dealii;

namespace {

/// "The cell holds the point" within this much of the cell size: unit-cell coordinates are
/// relative to the cell, and the bounding-box test's tolerance is relative to the box.
constexpr double kInsideTolerance = 1e-9;

/// Material index (into Impl::materials) of the steel inserts, which carry no rubber strain.
constexpr unsigned char kSteel = static_cast<unsigned char>(meshes::LinerMaterial::steel) - 1;

std::string point_text(const Vector3& p) {
  std::ostringstream s;
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

Vector3 gauge_direction(const PointProbeDefinition& def) {
  const Vector3& d = def.direction;
  const double length = std::hypot(d[0], d[1], d[2]);
  if (!(length > 0.0) || !std::isfinite(length))
    throw std::invalid_argument("point probe at " + point_text(def.point) +
                                " m: the gauge direction " + point_text(d) +
                                " is zero or not finite");
  return {d[0] / length, d[1] / length, d[2] / length};
}

/// The unit-cell coordinates of p in the cell (clamped onto the unit cube), or false when the cell
/// does not hold p. A trilinear cell lies in the bounding box of its vertices (each point is a convex
/// combination of the corners), so the box rules out most cells before the Newton inverse.
bool locate_in_cell(const Mapping<3>& mapping,
                    const DoFHandler<3>::active_cell_iterator& cell,
                    const Point<3>& p,
                    double xi[3]) {
  if (!cell->bounding_box().point_inside(p, kInsideTolerance))
    return false;
  Point<3> unit;
  try {
    unit = mapping.transform_real_to_unit_cell(cell, p);
  } catch (const Mapping<3>::ExcTransformationFailed&) {
    return false;  // Newton did not converge: the point is far outside this cell
  }
  if (!GeometryInfo<3>::is_inside_unit_cell(unit, kInsideTolerance))
    return false;
  for (int d = 0; d < 3; ++d)
    xi[d] = std::clamp(unit[d], 0.0, 1.0);
  return true;
}

}  // namespace

unsigned LinerModel::add_point_probe(const PointProbeDefinition& def) {
  Impl& m = *impl_;
  PointProbe probe;
  probe.point = def.point;
  probe.direction = gauge_direction(def);  // the same on every rank: all throw or none

  // The first owned rubber cell holding the point; a steel cell holding it only shapes the message.
  const Point<3> p(def.point[0], def.point[1], def.point[2]);
  long found = -1;
  bool in_steel = false;
  double xi[3] = {0, 0, 0}, x[kNodes][3];
  std::size_t c = 0;
  for (const auto& cell : m.dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    const std::size_t index = c++;
    if (!locate_in_cell(m.mapping, cell, p, xi))
      continue;
    if (m.cell_material[index] == kSteel) {
      in_steel = true;
      continue;
    }
    found = static_cast<long>(index);
    for (unsigned a = 0; a < kNodes; ++a)
      for (unsigned d = 0; d < 3; ++d)
        x[a][d] = cell->vertex(a)[d];
    break;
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
