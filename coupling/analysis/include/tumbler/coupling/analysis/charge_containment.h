#pragma once
/// @file charge_containment.h
/// Whether every particle is still inside the mill. A particle whose centre is beyond the
/// liner's contact surface by more than the largest radius has gone through the liner (the
/// walls are two-sided: a centre pushed past a triangle's plane is pushed on outwards), and
/// nothing brings it back. A run that has lost particles is no longer the case it was set
/// up as, and an escaped particle far from the shell moves more than half the skin every
/// step in the turning frame, which rebuilds the neighbour lists every step: so the run
/// stops at once with where and when.

#include <cstddef>
#include <string>

#include "tumbler/charge/charge_solver.h"

namespace tumbler::coupling::analysis {

/// The region a healthy charge stays in: within `radius` of the mill axis (the z axis) and,
/// unless the slice is periodic, within [z_min, z_max].
struct ChargeContainment {
  double radius = 0;
  bool periodic_z = true;
  double z_min = 0, z_max = 0;
};

/// The region for a liner whose contact-surface vertices lie at most `liner_radius` from the
/// axis, a charge whose largest particle radius is `largest_radius`, and a slice [0, length]
/// (end walls when not periodic). The margin of one largest radius (plus the wall's own
/// deflection, which is far smaller) keeps every particle that touches the liner inside.
ChargeContainment charge_containment(double liner_radius,
                                     double largest_radius,
                                     bool periodic_z,
                                     double length);

/// Index of the first particle outside the region, or -1 when all are inside.
long long first_particle_outside(const charge::ParticleSnapshot& p,
                                 const ChargeContainment& region);

/// The error text for particle `index` of `p` found outside at time `t`: which particle, where,
/// how far beyond the region, and what to do.
std::string lost_particle_message(const charge::ParticleSnapshot& p,
                                  long long index,
                                  const ChargeContainment& region,
                                  double t);

}  // namespace tumbler::coupling::analysis
