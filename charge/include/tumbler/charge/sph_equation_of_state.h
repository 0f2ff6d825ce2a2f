#pragma once
/// @file sph_equation_of_state.h
/// The weakly compressible fluid's pressure from its density: Tait's equation of state.

#include <cmath>

#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

/// p = B ((rho / rho0)^gamma - 1), B = c0^2 rho0 / gamma, so that dp/drho = c0^2 at rest
/// (Monaghan 1994; DualSPHysics' form, with the 1/gamma that some papers drop).
struct TaitEquationOfState {
  real rest_density;  ///< rho0 [kg/m^3]
  real sound_speed;   ///< c0 [m/s]
  real gamma;         ///< the exponent, 7 for water-like liquids
  real stiffness;     ///< B [Pa]

  static TaitEquationOfState make(double rho0, double c0, double gamma) {
    return TaitEquationOfState{real(rho0), real(c0), real(gamma), real(c0 * c0 * rho0 / gamma)};
  }

  TUMBLER_HD_INLINE real pressure(real density) const {
    return stiffness * (std::pow(density / rest_density, gamma) - 1);
  }
  /// The inverse: the density at pressure p (p > -B).
  TUMBLER_HD_INLINE real density(real p) const {
    const real ratio = p / stiffness + 1;
    return rest_density * std::pow(ratio > real(1e-6) ? ratio : real(1e-6), 1 / gamma);
  }
};

/// The least sound speed that keeps a weakly compressible fluid within 1% of its rest density:
/// ten times the largest speed the flow reaches (density changes as the squared Mach number) and
/// ten times sqrt(g H) for a column of depth H (the hydrostatic change is g H / c0^2).
inline double minimum_sound_speed(double max_flow_speed, double depth, double gravity) {
  const double hydrostatic = std::sqrt(std::abs(gravity) * std::max(depth, 0.0));
  return 10.0 * std::max(max_flow_speed, hydrostatic);
}

}  // namespace tumbler::charge
