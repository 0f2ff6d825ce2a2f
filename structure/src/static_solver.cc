// LinerModel's static Newton solver: the residual and consistent tangent assembled with deal.II's
// FEValues (an assembly independent of the explicit cell loop, so each checks the other), a
// Trilinos matrix, a direct or AMG-preconditioned CG solve and a backtracking line search.

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <cmath>
#include <sstream>

#include "liner_model_impl.h"

namespace tumbler::structure {

using namespace dealii;

namespace {

/// Surface force plus body force of a node at rest at displacement u (statics: no Coriolis).
Vector3 nodal_load(const LinerModel::Impl& m, const DistributedVector& u, const OwnedNode& node) {
  Vector3 x;
  for (unsigned d = 0; d < 3; ++d)
    x[d] = node.X[d] + u.local_element(node.dof[d]);
  const Vector3 b = m.body_acceleration(x, Vector3{0, 0, 0});
  Vector3 load;
  for (unsigned d = 0; d < 3; ++d)
    load[d] = m.f_external.local_element(node.dof[d]) + node.mass * b[d];
  return load;
}

/// The raw internal force by an FEValues assembly, independent of the cell kernel (full
/// integration): every DoF, no constraints. The check of the cell loop and the matrix-free force.
void model_force_fe_values(const LinerModel::Impl& m,
                           const DistributedVector& u,
                           DistributedVector& R) {
  const QGauss<3> quadrature(2);
  FEValues<3> fev(m.mapping, m.fe, quadrature, update_gradients | update_JxW_values);
  const unsigned nq = quadrature.size(), nd = m.fe.n_dofs_per_cell();
  std::vector<types::global_dof_index> dofs(nd);
  Vector<double> Re(nd);
  std::vector<Tensor<2, 3>> grad_u(nq);
  const FEValuesExtractors::Vector displacement(0);
  R = 0.0;
  std::size_t c = 0;
  LinerModel::Impl::Inversion inverted;
  for (const auto& cell : m.dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    fev.reinit(cell);
    cell->get_dof_indices(dofs);
    fev[displacement].get_function_gradients(u, grad_u);
    const MaterialConstants& mat = m.materials[cell->material_id() - 1];
    Re = 0.0;
    for (unsigned q = 0; q < nq; ++q) {
      Mat3 F;
      for (unsigned i = 0; i < 3; ++i)
        for (unsigned j = 0; j < 3; ++j)
          F.m[3 * i + j] = (i == j ? 1.0 : 0.0) + grad_u[q][i][j];
      Mat3 P;
      if (!first_piola(mat, F, &P)) {
        m.note_inverted(inverted, static_cast<unsigned>(c), static_cast<int>(q));
        P = zero<double>();
      }
      for (unsigned i = 0; i < nd; ++i) {
        const unsigned ci = m.fe.system_to_component_index(i).first;
        const Tensor<1, 3> gi = fev.shape_grad_component(i, q, ci);
        Re(i) +=
            fev.JxW(q) * (P.m[3 * ci] * gi[0] + P.m[3 * ci + 1] * gi[1] + P.m[3 * ci + 2] * gi[2]);
      }
    }
    R.add(dofs, Re);
    ++c;
  }
  R.compress(VectorOperation::add);
  m.raise_if_inverted(inverted);
}

/// Residual R = f_int(u) - f_ext - f_body(u) and, when K is given, its tangent dR/du, from the
/// cell kernel (the element tangent exact by dual numbers), with the Dirichlet conditions
/// applied: constrained rows of R are zero.
void assemble(const LinerModel::Impl& m,
              const DistributedVector& u,
              DistributedVector& R,
              TrilinosWrappers::SparseMatrix* K) {
  std::vector<types::global_dof_index> dofs(kCellDofs);
  Vector<double> Re(kCellDofs);
  FullMatrix<double> Ke(kCellDofs, kCellDofs);
  double ue[kCellDofs], fe_[kCellDofs], ke[kCellDofs * kCellDofs];
  LinerModel::Impl::Inversion inverted;
  R = 0.0;
  if (K != nullptr)
    *K = 0.0;
  for (std::size_t c = 0; c < m.cell_material.size(); ++c) {
    const unsigned* idx = &m.cell_local_dofs[c * kCellDofs];
    for (int i = 0; i < kCellDofs; ++i) {
      ue[i] = u.local_element(idx[i]);
      dofs[i] = m.cell_global_dofs[c * kCellDofs + i];
    }
    const MaterialConstants& mat = m.materials[m.cell_material[c]];
    const double* Jinv = &m.cell_inverse_jacobians[c * kInverseJacobianPerCell];
    const double* w = &m.cell_jxw[c * kQuadPoints];
    const int bad = K != nullptr
                        ? detail::cell_stiffness(mat, m.mean_dilatation, Jinv, w, ue, ke, fe_)
                        : detail::cell_elastic_force(mat, m.mean_dilatation, Jinv, w, ue, fe_);
    if (bad >= 0) {
      m.note_inverted(inverted, static_cast<unsigned>(c), bad);
      continue;
    }
    for (int i = 0; i < kCellDofs; ++i)
      Re(i) = fe_[i];
    if (K != nullptr) {
      for (int i = 0; i < kCellDofs; ++i)
        for (int j = 0; j < kCellDofs; ++j)
          Ke(i, j) = ke[kCellDofs * i + j];
      m.static_constraints.distribute_local_to_global(Ke, Re, dofs, *K, R);
    } else {
      m.static_constraints.distribute_local_to_global(Re, dofs, R);
    }
  }
  // Surface and body forces of the lumped nodes; their tangent (centrifugal, Euler). A periodic
  // follower's go to its leader's rows and columns (the two move as one; the body force per unit
  // mass does not depend on z).
  const double w2 = m.frame.omega * m.frame.omega, wd = m.frame.omega_dot;
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const OwnedNode& node = m.nodes[n];
    const OwnedNode& row = m.node_leader[n] >= 0 ? m.nodes[std::size_t(m.node_leader[n])] : node;
    const Vector3 load = nodal_load(m, u, node);
    for (unsigned d = 0; d < 3; ++d)
      if (!node.fixed[d])
        R.local_element(row.dof[d]) -= load[d];
    if (K != nullptr) {
      const auto gx = m.partitioner->local_to_global(row.dof[0]);
      const auto gy = m.partitioner->local_to_global(row.dof[1]);
      // b_x = ... + w^2 x + wd y, b_y = ... + w^2 y - wd x, and R = ... - m b.
      if (!node.fixed[0]) {
        K->add(gx, gx, -node.mass * w2);
        if (!node.fixed[1] && wd != 0.0)
          K->add(gx, gy, -node.mass * wd);
      }
      if (!node.fixed[1]) {
        K->add(gy, gy, -node.mass * w2);
        if (!node.fixed[0] && wd != 0.0)
          K->add(gy, gx, node.mass * wd);
      }
    }
  }
  R.compress(VectorOperation::add);
  if (K != nullptr)
    K->compress(VectorOperation::add);
  m.raise_if_inverted(inverted);
}

/// l2 norm of the loads f_ext + f_body at u over the free DoFs: the scale of the residual.
double load_norm(const LinerModel::Impl& m, const DistributedVector& u) {
  double s = 0.0;
  for (const OwnedNode& node : m.nodes) {
    const Vector3 load = nodal_load(m, u, node);
    for (unsigned d = 0; d < 3; ++d)
      if (!node.fixed[d])
        s += load[d] * load[d];
  }
  return std::sqrt(m.sum_over_ranks(s));
}

}  // namespace

void LinerModel::Impl::model_force_assembled(const DistributedVector& uu,
                                             DistributedVector& out) const {
  if (mean_dilatation)
    throw std::logic_error(
        "the FEValues check assembles full integration only; set Structure element to full "
        "integration");
  model_force_fe_values(*this, uu, out);
}

StaticSolveReport LinerModel::solve_static() {
  Impl& m = *impl_;
  DynamicSparsityPattern dsp(m.relevant_dofs);
  DoFTools::make_sparsity_pattern(m.dof_handler, dsp, m.static_constraints, false);
  SparsityTools::distribute_sparsity_pattern(dsp, m.owned_dofs, m.comm, m.relevant_dofs);
  TrilinosWrappers::SparseMatrix K;
  K.reinit(m.owned_dofs, m.owned_dofs, dsp, m.comm);

  DistributedVector R(m.partitioner), delta(m.partitioner), rhs(m.partitioner),
      trial(m.partitioner);
  StaticSolveReport report;
  m.u.update_ghost_values();
  assemble(m, m.u, R, &K);
  double norm = R.l2_norm();
  report.initial_residual = norm;
  report.residual_history.push_back(norm);
  const double scale = std::max(norm, load_norm(m, m.u));
  const double goal = m.options.newton_tolerance * scale;
  // The Euler term (domega/dt != 0) makes the tangent unsymmetric: GMRES instead of CG then.
  const bool symmetric = m.frame.omega_dot == 0.0;

  // Round-off floor: the stresses are differences of terms of the size of the moduli, so the
  // residual cannot fall below about eps * modulus * area per entry. Below 100 times that estimate
  // (Impl::round_off_force) a residual that Newton no longer halves is as converged as the
  // arithmetic allows, even if a smaller tolerance was asked for; the report says so.
  const double floor = 100.0 * m.round_off_force;
  int stalls = 0;
  while (norm > goal && !report.stopped_at_round_off &&
         report.iterations < m.options.newton_max_iterations) {
    const double previous = norm;
    rhs = R;
    rhs *= -1.0;
    rhs.zero_out_ghost_values();
    delta = 0.0;
    if (m.options.linear_solver == LinearSolverKind::direct) {
      SolverControl control(1, 0);
      TrilinosWrappers::SolverDirect solver(
          control, TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Klu"));
      solver.solve(K, delta, rhs);
    } else {
      TrilinosWrappers::PreconditionAMG amg;
      TrilinosWrappers::PreconditionAMG::AdditionalData data;
      data.elliptic = symmetric;
      data.smoother_sweeps = 2;
      data.aggregation_threshold = 1e-3;
      // Deal.II 9.4 takes the near-null space as component masks: the three translations.
      DoFTools::extract_constant_modes(m.dof_handler, ComponentMask(3, true), data.constant_modes);
      amg.initialize(K, data);
      // Inexact Newton: the linear residual 1e-4 of the Newton residual, or a tenth of the goal.
      SolverControl control(5000, std::max(0.1 * goal, 1e-4 * rhs.l2_norm()));
      try {
        if (symmetric) {
          SolverCG<DistributedVector> cg(control);
          cg.solve(K, delta, rhs, amg);
        } else {
          SolverGMRES<DistributedVector> gmres(control);
          gmres.solve(K, delta, rhs, amg);
        }
      } catch (const SolverControl::NoConvergence& e) {
        std::ostringstream msg;
        msg << "static solve: the linear solver (Structure/Linear solver = cg-amg) did not "
               "converge in "
            << e.last_step << " iterations (residual " << e.last_residual << ", goal "
            << control.tolerance() << "); try Structure/Linear solver = direct";
        throw std::runtime_error(msg.str());
      }
    }
    // Dirichlet DoFs stay, a periodic follower moves with its leader.
    if (m.periodic_ties.empty())
      m.static_constraints.set_zero(delta);
    else
      m.static_constraints.distribute(delta);

    // Backtracking line search on the residual norm; a step that inverts a cell (on any rank:
    // the error is raised on all of them together) is halved too.
    double step = 1.0, trial_norm = 0.0;
    for (int halvings = 0;; ++halvings) {
      trial = m.u;
      trial.add(step, delta);
      trial.update_ghost_values();
      bool inverted = false;
      try {
        assemble(m, trial, R, nullptr);
        trial_norm = R.l2_norm();
      } catch (const InvertedElementError&) {
        inverted = true;
      }
      if (!inverted && trial_norm <= (1.0 - 1e-4 * step) * norm)
        break;
      if (halvings == 12) {
        if (!inverted && trial_norm < norm)
          break;  // a small decrease is still progress
        if (norm < floor) {
          report.stopped_at_round_off = true;  // no direction lowers a residual made of round-off
          break;
        }
        std::ostringstream msg;
        msg << "static solve: the line search found no step along the Newton direction that "
            << (inverted ? "keeps every cell valid" : "lowers the residual")
            << " (Newton iteration " << report.iterations + 1 << ", residual " << norm
            << " N); the load may exceed what the liner can "
            << "carry, or apply it in more increments (Liner load/Load steps)";
        throw std::runtime_error(msg.str());
      }
      step *= 0.5;
    }
    if (report.stopped_at_round_off)
      break;
    m.u = trial;
    m.u.update_ghost_values();
    ++report.iterations;
    assemble(m, m.u, R, &K);
    norm = R.l2_norm();
    report.residual_history.push_back(norm);
    stalls = norm > 0.5 * previous ? stalls + 1 : 0;
    report.stopped_at_round_off = norm > goal && stalls >= 1 && norm < floor;
  }
  report.final_residual = norm;
  report.converged = norm <= goal || report.stopped_at_round_off;
  if (!report.converged) {
    std::ostringstream msg;
    msg << "static solve did not converge in " << report.iterations
        << " Newton iterations: residual";
    for (double r : report.residual_history)
      msg << ' ' << r;
    msg << " N, goal " << goal << " N (Structure/Newton tolerance " << m.options.newton_tolerance
        << ", Structure/Newton iterations " << m.options.newton_max_iterations << ")";
    throw std::runtime_error(msg.str());
  }
  m.v = 0.0;
  m.v_previous = 0.0;
  m.started = false;
  // The state jumped without explicit steps: the work counters start afresh from here.
  reset_work_counters();
  return report;
}

}  // namespace tumbler::structure
