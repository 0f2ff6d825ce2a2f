#pragma once
/// @file explicit_stability.h
/// Stability of central differences for one lumped node: the closed forms behind the liner's
/// critical step and its contact-surface mass scaling. No deal.II here.
///
/// Irons' bound, node by node: with the lumped mass m_i = sum over the node's cells of the
/// cell's share m_{e,i}, and lambda_e the largest eigenvalue of the cell's M_e^-1 K_e,
///   u^T K u = sum_e u_e^T K_e u_e <= sum_e lambda_e u_e^T M_e u_e = sum_i C_i u_i^2,
///   C_i = sum_{e containing i} lambda_e m_{e,i}  [N/m],
/// so the largest eigenvalue of M^-1 (K + diag k) is at most max_i (C_i + k_i) / m_i, whatever
/// mass has been added to m_i. (The bound with the largest lambda_e of the whole mesh, C_i =
/// lambda_max m_i, is the same for the lightest node but ignores that added mass leaves C_i
/// alone: a node scaled for its contact dashpot gets stiffer cells' share only once.)
///
/// A node of mass m with that cell stiffness C, Rayleigh damping (alpha M + beta K, bounded by
/// alpha m + beta C), and a contact spring k and dashpot c to a body that the node does not see
/// move (the charge's ball: its force is computed with the node's velocity of the previous half
/// step, the same lag as the alpha term) obeys
///   m u'' = -(C + k) u - (alpha m + beta C + c) u'.
/// Central differences with the damping at v^{n-1/2} are stable for
///   omega dt <= 2 (sqrt(1 + xi^2) - xi),  omega^2 = (C + k) / m,  2 xi omega = alpha + (beta C + c) / m,
/// which is the same as
///   omega^2 dt^2 / 4 + xi omega dt <= 1,
/// linear in m: it gives the least mass that makes the node stable at dt.

#include <cmath>
#include <limits>

namespace tumbler::structure {

/// One node's oscillator as central differences see it.
struct NodeOscillator {
  double cell_stiffness = 0;     ///< C = sum over the node's cells of lambda_e m_{e,i} [N/m]
  double alpha = 0;              ///< Rayleigh mass-proportional damping [1/s]
  double beta = 0;               ///< Rayleigh stiffness-proportional damping [s]
  double contact_stiffness = 0;  ///< k [N/m]
  double contact_damping = 0;    ///< c [N s/m]
};

/// The critical step 2/omega (sqrt(1 + xi^2) - xi) of a node of mass m [s].
inline double central_difference_critical_step(const NodeOscillator& o, double mass) {
  const double omega2 = (o.cell_stiffness + o.contact_stiffness) / mass;
  const double two_xi_omega = o.alpha + (o.beta * o.cell_stiffness + o.contact_damping) / mass;
  if (!(omega2 > 0.0))
    return two_xi_omega > 0.0 ? 2.0 / two_xi_omega : std::numeric_limits<double>::infinity();
  const double xi_omega = 0.5 * two_xi_omega;
  // The root of omega^2 dt^2 / 4 + xi omega dt = 1, written without cancellation.
  return 2.0 / (xi_omega + std::sqrt(xi_omega * xi_omega + omega2));
}

/// The least mass with which the node is stable at dt [kg]:
///   m (1 - alpha dt / 2) >= dt^2 (C + k) / 4 + dt (beta C + c) / 2;
/// infinity when the mass-proportional damping alone forbids dt (alpha dt >= 2).
inline double central_difference_stable_mass(const NodeOscillator& o, double dt) {
  const double free = 1.0 - 0.5 * dt * o.alpha;
  if (!(free > 0.0))
    return std::numeric_limits<double>::infinity();
  return (0.25 * dt * dt * (o.cell_stiffness + o.contact_stiffness) +
          0.5 * dt * (o.beta * o.cell_stiffness + o.contact_damping)) /
         free;
}

}  // namespace tumbler::structure
