#pragma once
/// @file explicit_step_rules.h
/// What both liner models (the deal.II model and the explicit liner) say and decide alike about
/// the explicit step: a node's oscillator under the options' damping and a contact spring, the
/// stable time step's check, the contact surface's mass scaling, the energies at a step, and the
/// message of a cell that inverts.

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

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

/// One node as the mass scaling sees it.
struct ScaledNode {
  double mass;
  bool on_contact_surface;
  NodeOscillator oscillator;
};

/// The contact surface's selective mass scaling at dt (with the options' time step safety already
/// taken out: dt_bare = dt / safety): the mass the surface nodes lack, each the least that makes it
/// stable (a hair above the closed form, so that round-off in the critical step's own closed form
/// cannot put dt above it once set), and the nodes to raise to it. interior_unstable: a node inside
/// (which gets no mass) or one that no mass makes stable forbids dt. Nodes without mass are left out.
struct SurfaceMassDeficit {
  double deficit = 0.0;  ///< [kg]
  bool interior_unstable = false;
  std::vector<std::pair<std::size_t, double>> raise;  ///< (node, its stable mass [kg])
};
SurfaceMassDeficit surface_mass_deficit(std::size_t node_count,
                                        double dt_bare,
                                        const std::function<ScaledNode(std::size_t)>& node);

/// The energies at the last completed integer step t_n from the work counters, which run half a
/// step past it (`back`: dt / 2 once stepping, else 0), the powers of the last step (external,
/// damping, body, internal), the strain energy at t_n and at the counters' reset, and the kinetic
/// energy at t_n. The internal work less the change of strain energy is what stiffness-proportional
/// damping dissipated.
EnergyReport energies_at_step(const EnergyReport& work,
                              const double last_power[4],
                              double back,
                              double strain,
                              double strain_at_reset,
                              double kinetic);

/// The InvertedElementError of a cell (reference centre `where`) that inverts at Gauss point q
/// (q < 0: somewhere in the cell) at time t, step `step`.
InvertedElementError inverted_cell_error(const Vector3& where,
                                         int q,
                                         double t,
                                         unsigned long long step);

}  // namespace tumbler::structure
