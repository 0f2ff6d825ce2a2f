#pragma once
/// @file sph_viscosity.h
/// The viscous terms of the SPH momentum equation, per pair: Monaghan's artificial viscosity
/// (numerical, for stability in violent flow) and Morris' laminar term (the fluid's own
/// viscosity), and the apparent viscosity of a viscoplastic slurry.

#include <cmath>

#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

/// Acceleration of i from j by Monaghan's artificial viscosity:
///   -m_j Pi_ij grad_i W, Pi_ij = -alpha c0 mu_ij / rho_mean, mu_ij = h v_ij . r_ij / (r^2 + eta^2)
/// for approaching pairs (v_ij . r_ij < 0), zero otherwise (Monaghan 1992).
TUMBLER_HD_INLINE Vec3 monaghan_artificial_viscosity(real alpha_c0_h,
                                                     real mass_j,
                                                     real rho_i,
                                                     real rho_j,
                                                     Vec3 v_ij,
                                                     Vec3 r_ij,
                                                     real r2,
                                                     real gradient_factor,
                                                     real eta2) {
  const real approach = dot(v_ij, r_ij);
  if (approach >= 0)
    return Vec3{0, 0, 0};
  const real pi_ij = -alpha_c0_h * approach / (r2 + eta2) / (real(0.5) * (rho_i + rho_j));
  return (-mass_j * pi_ij * gradient_factor) * r_ij;
}

/// Acceleration of i from j by Morris' laminar viscous term (Morris, Fox and Zhu 1997):
///   m_j 4 mu_i mu_j / (mu_i + mu_j) / (rho_i rho_j) F_ij r^2 / (r^2 + eta^2) v_ij,
/// with mu the dynamic viscosities [Pa s]: 2 mu for a Newtonian fluid, exact for the Laplacian of
/// a linear or quadratic velocity field in the continuum limit (Couette and Poiseuille flows,
/// test_sph_flows). Between particles of different viscosities (a viscoplastic pulp's plug and
/// its sheared layers) the pair takes the harmonic mean, which keeps the shear stress continuous
/// across the jump as in layered media (Cleary 1998); the arithmetic mean lets the stiffer side
/// hold back the softer, and a Bingham channel's flow fell 5% below the law's profile with it.
TUMBLER_HD_INLINE Vec3 morris_laminar_viscosity(real mu_i,
                                                real mu_j,
                                                real mass_j,
                                                real rho_i,
                                                real rho_j,
                                                Vec3 v_ij,
                                                real r2,
                                                real gradient_factor,
                                                real eta2) {
  const real mu_pair = mu_i == mu_j ? 2 * mu_i : 4 * mu_i * mu_j / (mu_i + mu_j);
  return (mass_j * mu_pair / (rho_i * rho_j) * gradient_factor * r2 / (r2 + eta2)) * v_ij;
}

/// A viscoplastic slurry's apparent viscosity at shear rate gamma_dot [1/s]: Herschel-Bulkley,
///   tau = tau_y + K gamma_dot^n, mu = tau / gamma_dot,
/// with Papanastasiou's regularisation tau_y (1 - exp(-m gamma_dot)) / gamma_dot, which is finite
/// (tau_y m) at rest, and capped at mu_max. n = 1, tau_y = 0 is Newtonian with mu = K; n = 1 a
/// Bingham plastic.
struct HerschelBulkleyViscosity {
  real consistency;     ///< K [Pa s^n]
  real flow_index;      ///< n [-]
  real yield_stress;    ///< tau_y [Pa]
  real regularisation;  ///< m [s]
  real max_viscosity;   ///< mu_max [Pa s]

  TUMBLER_HD_INLINE real at(real shear_rate) const {
    const real g = shear_rate > real(1e-12) ? shear_rate : real(1e-12);
    real mu = consistency * std::pow(g, flow_index - 1);
    if (yield_stress > 0) {
      const real mg = regularisation * g;
      // (1 - exp(-m g)) / g, with its limit m at small m g.
      const real yielded = mg > real(1e-6) ? (1 - std::exp(-mg)) / g : regularisation;
      mu += yield_stress * yielded;
    }
    return mu < max_viscosity ? mu : max_viscosity;
  }
  TUMBLER_HD_INLINE bool newtonian() const { return yield_stress == 0 && flow_index == 1; }
};

}  // namespace tumbler::charge
