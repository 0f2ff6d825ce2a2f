#pragma once
/// @file fluid_particle_drag.h
/// The drag of the slurry on one ball of the charge in a locally averaged (unresolved) coupling:
/// Di Felice's law, and Ergun's with Wen and Yu's as an option (docs/physics_slurry.md).

#include <cmath>

#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

enum class FluidDragLaw : int {
  di_felice = 0,    ///< Di Felice 1994: a single sphere's drag times a voidage function
  ergun_wen_yu = 1  ///< Ergun 1952 below a voidage of 0.8, Wen and Yu 1966 above (Gidaspow)
};

/// The slip of a ball in the fluid and the fluid's properties there.
struct FluidParticleSlip {
  Vec3 slip;       ///< u - v: the interstitial fluid velocity less the ball's [m/s]
  real voidage;    ///< the fluid's volume fraction epsilon around the ball
  real density;    ///< rho_f [kg/m^3]
  real viscosity;  ///< mu [Pa s]
  real diameter;   ///< d [m]
};

/// Di Felice's drag on one sphere,
///   F = 1/2 C_d rho (pi d^2 / 4) |U| U eps^(-chi),  U = eps (u - v) the superficial slip,
///   C_d = (0.63 + 4.8 / sqrt(Re))^2 (Dallavalle), Re = rho d |U| / mu,
///   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2).
TUMBLER_HD_INLINE Vec3 di_felice_drag(const FluidParticleSlip& s) {
  const Vec3 u = s.voidage * s.slip;
  const real speed = norm(u);
  if (speed <= 0)
    return Vec3{0, 0, 0};
  const real re = s.density * s.diameter * speed / s.viscosity;
  const real c = real(0.63) + real(4.8) / std::sqrt(re);
  const real l = real(1.5) - std::log10(re);
  const real chi = real(3.7) - real(0.65) * std::exp(-l * l / 2);
  const real area = real(0.7853981633974483) * s.diameter * s.diameter;
  return (real(0.5) * c * c * s.density * area * speed * std::pow(s.voidage, -chi)) * u;
}

/// Ergun's (voidage under 0.8) or Wen and Yu's drag on one sphere, from the momentum exchange
/// coefficient beta of the two-fluid models as Gidaspow writes them: F = beta V_p (u - v) / (1 - eps),
///   Ergun: beta = 150 (1 - eps)^2 mu / (eps d^2) + 1.75 (1 - eps) rho |u - v| / d,
///   Wen-Yu: beta = 3/4 C_d eps (1 - eps) rho |u - v| eps^(-2.65) / d,
///           C_d = 24 / Re (1 + 0.15 Re^0.687) below Re = 1000, 0.44 above, Re = eps rho d |u - v| / mu.
TUMBLER_HD_INLINE Vec3 ergun_wen_yu_drag(const FluidParticleSlip& s) {
  const real eps = s.voidage, solid = 1 - eps, speed = norm(s.slip);
  if (speed <= 0)
    return Vec3{0, 0, 0};
  // beta / (1 - eps), which stays finite for a lone ball (eps = 1).
  real beta_over_solid;
  if (eps < real(0.8)) {
    beta_over_solid = 150 * solid * s.viscosity / (eps * s.diameter * s.diameter) +
                      real(1.75) * s.density * speed / s.diameter;
  } else {
    const real re = eps * s.density * s.diameter * speed / s.viscosity;
    const real cd = re < 1000 ? 24 / re * (1 + real(0.15) * std::pow(re, real(0.687))) : real(0.44);
    beta_over_solid =
        real(0.75) * cd * eps * s.density * speed * std::pow(eps, real(-2.65)) / s.diameter;
  }
  const real volume = real(0.5235987755982988) * s.diameter * s.diameter * s.diameter;
  return (beta_over_solid * volume) * s.slip;
}

TUMBLER_HD_INLINE Vec3 fluid_particle_drag(FluidDragLaw law, const FluidParticleSlip& s) {
  return law == FluidDragLaw::ergun_wen_yu ? ergun_wen_yu_drag(s) : di_felice_drag(s);
}

}  // namespace tumbler::charge
