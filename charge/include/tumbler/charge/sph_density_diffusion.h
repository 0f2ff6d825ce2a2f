#pragma once
/// @file sph_density_diffusion.h
/// Density diffusion of delta-SPH in Fourtakas' form: the diffusion acts on the density's
/// departure from the hydrostatic profile, so a column at rest keeps its hydrostatic density
/// instead of being diffused flat (Fourtakas et al. 2019, Computers & Fluids 190).

#include <cmath>

#include "tumbler/charge/sph_equation_of_state.h"

namespace tumbler::charge {

/// Pair (i, j)'s share of delta h c0 * lap(rho - rho_hydrostatic) at i, by Brookshaw's Laplacian:
///   2 delta h c0 (m_j / rho_j) [(rho_i - rho_j) - (rho_i^H - rho_j^H)] F_ij r_ij^2 / (r_ij^2 + eta^2)
/// with F_ij from WendlandKernel::gradient_factor (grad_i W = F_ij r_ij) and eta = 0.1 h.
/// The hydrostatic density difference is Tait's law's over the hydrostatic pressure difference
/// dp = rho0 g . r_ij at the pair's mean state: drho/dp = rho / (gamma (B + p)) at the mean
/// density and pressure, times dp. On any hydrostatic column of Tait's law this is the exact
/// difference to third order in dp / B (about 1e-5 of it for a 3 mm pair at c0 = 20 m/s), so the
/// term vanishes there, and it is antisymmetric in i and j. (Fourtakas' own form takes the
/// difference from zero pressure, which leaves a drift of order g H / c0^2 deep in a column; the
/// printed form in the DEM-SPH ball-mill study also omits the volume m_j / rho_j.)
TUMBLER_HD_INLINE real fourtakas_density_diffusion(real delta_h_c0,
                                                   const TaitEquationOfState& eos,
                                                   real mass_j,
                                                   real rho_i,
                                                   real rho_j,
                                                   real p_i,
                                                   real p_j,
                                                   Vec3 r_ij,
                                                   real r2,
                                                   real gradient_factor,
                                                   real eta2,
                                                   Vec3 gravity) {
  const real hydrostatic_pressure = eos.rest_density * dot(gravity, r_ij);  // p_i^H - p_j^H
  const real hydrostatic_density = real(0.5) * (rho_i + rho_j) * hydrostatic_pressure /
                                   (eos.gamma * (eos.stiffness + real(0.5) * (p_i + p_j)));
  return 2 * delta_h_c0 * (mass_j / rho_j) * ((rho_i - rho_j) - hydrostatic_density) *
         gradient_factor * r2 / (r2 + eta2);
}

}  // namespace tumbler::charge
