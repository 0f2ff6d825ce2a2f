#pragma once
/// @file charge_state.h
/// A charge solver's whole state between two steps: what a checkpoint holds. Restored into a
/// solver built from the same ChargeSetup, it continues the run as if it had never stopped (on
/// the CPU the same bit for bit). Slot order throughout: the particles as the solver holds them
/// (sorted by cell at the last list build), `id` giving each slot's persistent identity.

#include <cstdint>
#include <vector>

#include "tumbler/charge/contact_model.h"
#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

/// One Verlet list as it stands: compressed rows over the slots, each entry's partner, whether
/// it is in contact, and its contact's history (meaningful where in contact).
struct NeighbourListState {
  std::vector<int> offset, partner, active;
  std::vector<ContactHistory> history;
};

struct ChargeState {
  double time = 0, shell_angle = 0, shell_omega = 0;
  std::int64_t steps = 0, list_builds = 0, particle_list_entries = 0, wall_list_entries = 0;
  std::int64_t steps_since_torque = 0;  ///< steps the wall torque sums cover
  int moved_half_skin = 0;             ///< a slot moved half the skin since the lists (rebuild due)
  bool walls_moved_half_skin = false;  ///< the walls did (rebuild due)
  bool wall_bins_stale = false;

  // Particles, by slot.
  std::vector<Vec3> position, velocity, spin, force, torque, position_at_build,
      shell_position_at_build;
  std::vector<real> radius, mass, inertia, wall_torque;
  std::vector<int> material, id;

  NeighbourListState particle_list, wall_list;

  // Walls (shell frame): now, at the last list build, at the last bin build.
  std::vector<Vec3> wall_vertex, wall_vertex_velocity, wall_vertex_at_build, wall_vertex_at_bins;

  /// The forces set from outside (set_external_forces, by persistent id), held over the steps
  /// until set again; empty when none are set.
  std::vector<Vec3> external_force;

  // Accumulators since their last take.
  std::vector<Vec3> corner_impulse, vertex_impulse;  ///< empty unless vertex impulses are recorded
  std::vector<double> wear;                          ///< empty unless wear is recorded
  std::vector<double> spectrum_energy, useful_energy;
  std::vector<unsigned long long> spectrum_count, useful_count;
};

}  // namespace tumbler::charge
