#pragma once
/// @file sph_fluid_state.h
/// An SPH fluid's whole state between two steps: what a checkpoint holds. Restored into a fluid
/// of the same setup's parameters and walls (restore_sph_fluid), it continues as if it had never
/// stopped (on the CPU the same bit for bit). Slot order throughout: the fluid particles as the
/// fluid holds them (sorted by cell every few steps, `id` giving each slot's particle), then the
/// wall particles.

#include <cstdint>
#include <vector>

#include "tumbler/charge/sph_step.h"
#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

/// The stable step's limits and the step taken [s] (sph_fluid.h).
struct SphTimeStep {
  double acoustic;  ///< cfl h / (c0 (1 + 0.6 alpha)): sound crossing a smoothing length
  double force;     ///< cfl sqrt(h / |g + body|)
  double viscous;   ///< 0.125 h^2 rho0 / mu_max: the viscous term's diffusion
  double chosen;    ///< the least of the three, or the setup's time_step
  double sound_speed;
  double depth;  ///< the fluid's extent along gravity at the start [m]
};

/// The charge as a porous medium the pulp flows through, one-way (SphFluid::set_porous_field):
/// its solid fraction and velocity on a polar grid about the z axis, averaged along it, in the
/// fluid's frame. Cell (i, j) spans radii [i, i + 1) R / radial and angles atan2(y, x) in
/// [j, j + 1) 2 pi / angular (sph_porous_cell); values are taken bilinearly between cell centres.
struct SphPorousField {
  int radial = 0, angular = 0;       ///< cells; 0: no field
  double outer_radius = 0;           ///< R [m]
  double diameter = 0;               ///< the balls' diameter the drag law takes (Sauter's mean) [m]
  std::vector<real> solid_fraction;  ///< radial * angular, by radius then angle
  std::vector<Vec3> solid_velocity;  ///< [m/s]
};

struct SphFluidState {
  double time = 0;
  std::int64_t steps = 0;
  /// The step chosen at the start (its sound speed set by the depth then, not by the state's).
  SphTimeStep step{};
  int fluid = 0;                             ///< fluid particles; the wall particles follow them
  std::vector<SphWallBinding> wall_binding;  ///< each wall particle's triangle and weights

  // Particles, by slot: fluid, then walls.
  std::vector<Vec3> position, velocity, viscous_velocity, acceleration, coupling_acceleration;
  std::vector<real> density, pressure, viscosity, voidage;
  std::vector<int> id;  ///< fluid slots only

  // The walls: their vertices now, and the fluid's force and booked impulse per wall particle.
  std::vector<Vec3> wall_vertex, wall_vertex_velocity, wall_force, wall_impulse;

  // The charge's balls at the last set_solid_phase (empty before it) and the fluid's force on
  // each.
  std::vector<Vec3> ball_position, ball_velocity, ball_force;
  std::vector<real> ball_radius, ball_weight;

  SphPorousField porous;  ///< the porous field last set (radial 0: none)
};

}  // namespace tumbler::charge
