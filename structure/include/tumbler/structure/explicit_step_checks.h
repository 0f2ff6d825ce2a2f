#pragma once
/// @file explicit_step_checks.h
/// What both liner models (the deal.II model and the explicit liner) say and decide alike about
/// the explicit step: a node's oscillator under the options' damping and a contact spring, the
/// stable time step's check, and the message of a cell that inverts.

#include <string>

#include "tumbler/structure/explicit_stability.h"
#include "tumbler/structure/liner_types.h"

namespace tumbler::structure {

/// A node's oscillator (explicit_stability.h): its cell stiffness, the options' Rayleigh damping,
/// and on the contact surface the contact spring and dashpot (negative values count as zero).
NodeOscillator node_oscillator(double cell_stiffness,
                               const StructureOptions& options,
                               bool on_contact_surface,
                               double contact_stiffness,
                               double contact_damping);

/// Throws TimeStepError unless 0 < dt <= stable, naming the stable step and what sets it.
void check_time_step(double dt,
                     double stable,
                     const StructureOptions& options,
                     double contact_stiffness,
                     double contact_damping);

/// The TimeStepError of a step above what the cells inside the liner allow with any added mass.
TimeStepError interior_time_step_error(double dt, double stable);

/// The InvertedElementError of a cell (reference centre `where`) that inverts at Gauss point q
/// (q < 0: somewhere in the cell) at time t, step `step`.
InvertedElementError inverted_cell_error(const Vector3& where,
                                         int q,
                                         double t,
                                         unsigned long long step);

}  // namespace tumbler::structure
