#pragma once
/// @file explicit_stability.h
/// Stability of central differences for one lumped node: the closed forms behind the liner's
/// critical step and its contact-surface mass scaling. No deal.II here.
///
/// A node of mass m with a stiffness bound omega_e^2 from its cells, Rayleigh damping
/// (alpha M + beta K), and a contact spring k and dashpot c to a body that the node does not
/// see move (the charge's ball: its force is computed with the node's velocity of the previous
/// half step, the same lag as the alpha term) obeys
///   m u'' = -(m omega_e^2 + k) u - (alpha m + beta m omega_e^2 + c) u'.
/// Central differences with the damping at v^{n-1/2} are stable for
///   omega dt <= 2 (sqrt(1 + xi^2) - xi),  omega^2 = omega_e^2 + k/m,  2 xi omega = alpha + beta omega_e^2 + c/m,
/// which is the same as
///   omega^2 dt^2 / 4 + xi omega dt <= 1.
/// The second form is linear in 1/m: it gives the least mass that makes the node stable at dt.

#include <cmath>
#include <limits>

namespace tumbler::structure {

/// One node's oscillator as central differences see it.
struct NodeOscillator {
  double omega2_cells = 0;  ///< omega_e^2, bound of the node's cell eigenvalues [1/s^2]
  double alpha = 0;         ///< Rayleigh mass-proportional damping [1/s]
  double beta = 0;          ///< Rayleigh stiffness-proportional damping [s]
  double contact_stiffness = 0;  ///< k [N/m]
  double contact_damping = 0;    ///< c [N s/m]
};

/// The critical step 2/omega (sqrt(1 + xi^2) - xi) of a node of mass m [s].
inline double central_difference_critical_step(const NodeOscillator& o, double mass) {
  const double omega2 = o.omega2_cells + o.contact_stiffness / mass;
  const double two_xi_omega = o.alpha + o.beta * o.omega2_cells + o.contact_damping / mass;
  if (!(omega2 > 0.0))
    return two_xi_omega > 0.0 ? 2.0 / two_xi_omega : std::numeric_limits<double>::infinity();
  const double xi_omega = 0.5 * two_xi_omega;
  // The root of omega^2 dt^2 / 4 + xi omega dt = 1, written without cancellation.
  return 2.0 / (xi_omega + std::sqrt(xi_omega * xi_omega + omega2));
}

/// The least mass with which the node is stable at dt [kg]; infinity when its cells alone
/// (omega_e, alpha, beta) already forbid dt, so that no mass would do.
inline double central_difference_stable_mass(const NodeOscillator& o, double dt) {
  const double a = 0.25 * dt * dt;
  const double cells = a * o.omega2_cells + 0.5 * dt * (o.alpha + o.beta * o.omega2_cells);
  const double contact = a * o.contact_stiffness + 0.5 * dt * o.contact_damping;
  if (!(cells < 1.0))
    return std::numeric_limits<double>::infinity();
  return contact / (1.0 - cells);
}

}  // namespace tumbler::structure
