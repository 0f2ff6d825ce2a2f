/// @file liner_model_stability.cc
/// Irons' bound of the explicit step at the current deformation (LinerModel::step_margin) and the
/// cell eigenvalue it is built from, shared with the setup's bound at the reference state.

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "liner_model_impl.h"
#include "tumbler/structure/explicit/cell_eigenvalue.h"
#include "tumbler/structure/liner_measure_steps.h"

namespace tumbler::structure {

using dealii::Utilities::MPI::min;

double LinerModel::Impl::cell_lambda_at(std::size_t c, const double* ue) const {
  return cell_largest_eigenvalue(materials[cell_material[c]], mean_dilatation,
                                 &cell_inverse_jacobians[c * kInverseJacobianPerCell],
                                 &cell_jxw[c * kQuadPoints], &cell_node_mass[c * kNodes], ue);
}

StepMargin LinerModel::step_margin(double contact_stiffness,
                                   double contact_damping,
                                   double strain_floor) const {
  const Impl& m = *impl_;
  m.u.update_ghost_values();
  const long n = static_cast<long>(m.cell_material.size());
  std::vector<double> lambda(static_cast<std::size_t>(n));
  std::vector<unsigned char> strained(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(dynamic, 64)
  for (long c = 0; c < n; ++c) {
    double ue[kCellDofs];
    m.gather_cell(m.u, std::size_t(c), ue);
    Mat3 F[kQuadPoints];
    detail::deformation_gradients(
        &m.cell_inverse_jacobians[std::size_t(c) * kInverseJacobianPerCell], ue, F);
    strained[std::size_t(c)] = largest_green_strain(F) > strain_floor;
    lambda[std::size_t(c)] = strained[std::size_t(c)] ? m.cell_lambda_at(std::size_t(c), ue)
                                                      : m.cell_lambda[std::size_t(c)];
  }
  StepMargin out;
  DistributedVector C(m.partitioner);
  double stiffening = 1.0;
  Vector3 stiffest = m.cell_center.empty() ? Vector3{0, 0, 0} : m.cell_center[0];
  std::uint64_t count = 0;
  for (std::size_t c = 0; c < std::size_t(n); ++c) {
    count += strained[c];
    const double ratio = lambda[c] / m.cell_lambda[c];
    if (ratio > stiffening) {
      stiffening = ratio;
      stiffest = m.cell_center[c];
    }
    for (unsigned a = 0; a < kNodes; ++a)
      C.local_element(m.cell_local_dofs[c * kCellDofs + 3 * a]) +=
          lambda[c] * m.cell_node_mass[c * kNodes + a];
  }
  C.compress(dealii::VectorOperation::add);
  double least = std::numeric_limits<double>::infinity();
  Vector3 least_at{0, 0, 0};
  for (std::size_t k = 0; k < m.nodes.size(); ++k) {
    NodeOscillator o =
        m.node_oscillator(m.nodes[k], m.node_on_surface[k], contact_stiffness, contact_damping);
    o.cell_stiffness = C.local_element(m.nodes[k].dof[0]);
    const double step = central_difference_critical_step(o, m.nodes[k].mass);
    if (step < least) {
      least = step;
      least_at = m.nodes[k].X;
    }
  }
  double neg;
  m.largest_over_ranks(-least, least_at, &neg, &out.critical_node);
  out.critical_time_step = -neg;
  m.largest_over_ranks(stiffening, stiffest, &out.largest_stiffening, &out.stiffest_cell);
  out.strained_cells = dealii::Utilities::MPI::sum(count, m.comm);
  return out;
}

}  // namespace tumbler::structure
