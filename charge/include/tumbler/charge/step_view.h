#pragma once
/// @file step_view.h
/// Raw views of everything a time step touches. A backend fills one with its own
/// (host or device) pointers and launches the per-particle functions of
/// particle_step.h over it; the views carry no ownership.

#include "tumbler/charge/contact_model.h"
#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

/// Particle fields, one array each (structure of arrays; index = particle slot).
struct ParticleView {
  Vec3* position;                 ///< centre, inertial frame [m]
  Vec3* velocity;                 ///< at the half step (leapfrog) [m/s]
  Vec3* spin;                     ///< angular velocity at the half step [rad/s]
  Vec3* force;                    ///< total force of the current step [N]
  Vec3* torque;                   ///< total torque of the current step [N m]
  real* radius;                   ///< [m]
  real* mass;                     ///< [kg]
  real* inertia;                  ///< moment of inertia (2/5) m r^2 of a solid sphere [kg m^2]
  int* material;                  ///< index into the material table
  int* id;                        ///< persistent identity (slots are reordered by the cell sort)
  Vec3* position_at_build;        ///< inertial position when the lists were built
  Vec3* shell_position_at_build;  ///< shell-frame position when the lists were built
  real*
      wall_torque;  ///< z torque about the axis of this particle's wall forces on the walls, summed over steps [N m]
  int count;
};

/// Verlet lists in compressed rows: entries offset[i] .. offset[i+1]-1 belong to particle i.
/// Each entry carries the history of its contact, so a step updates it in place. The particle
/// list holds each pair once, in the row of its lower slot (partner > i).
///
/// The flag that says whether an entry is in contact is an array of its own, read for every
/// entry; the history is read and written for the entries in contact alone (about half of a
/// settled bed's entries are not). The history stays one record per entry, not an array per
/// field: each thread walks its own row, so a contact's fields are best one 96-byte read (three
/// 32-byte sectors in double) rather than seven arrays of a sector each.
struct NeighbourListView {
  int* offset;   ///< count + 1
  int* partner;  ///< particle slot (particle list) or triangle index (wall list)
  int* active;   ///< 1 while the entry's pair is in contact (after a step: touched in it)
  ContactHistory* history;  ///< one per entry, meaningful only where active
};

/// What each pair of the particle list gives its partner (the slot of the higher index), written
/// by the pair's owner and gathered by the partner in a fixed order, so that the forces sum the
/// same on any thread count without atomics. The partner j of entries incoming[k],
/// k in incoming_start[j] .. incoming_start[j + 1], in entry order. Written and read only for
/// the entries in contact (NeighbourListView::active).
struct PairReactionView {
  Vec3* force;          ///< force on the partner, per entry [N]
  Vec3* torque;         ///< torque on the partner, per entry [N m]
  int* incoming_start;  ///< count + 1
  int* incoming;        ///< entries, grouped by partner
};

/// The wear and contact-stress measures accumulated per wall triangle (ChargeSetup::
/// record_wall_wear); WallWear in charge_solver.h defines each. The value of a quantity is
/// its index in TriangleWallView::wear.
enum class WallWearQuantity : int {
  normal_impulse = 0,
  shear_impulse,
  normal_work,
  shear_work,
  normal_dissipation,
  shear_dissipation,
  impact_excess_energy,
  impact_angle_energy,
  impact_count,
  sliding_load,
  behind_face_steps,
};
inline constexpr int wall_wear_quantity_count = 11;

/// Triangle walls, stored in the frame turning with the shell (the mill's liners, lifters and
/// end walls are bolted to it; a wall that does not turn uses omega = 0).
struct TriangleWallView {
  Vec3* vertex;           ///< current vertex positions, shell frame [m]
  Vec3* vertex_velocity;  ///< vertex velocities relative to the shell frame (deforming liner) [m/s]
  int* triangle;          ///< three vertex indices per triangle
  int* triangle_material;  ///< material of each triangle
  /// Per triangle, 1 where a solid lies behind it (its normal (b - a) x (c - a) points out of the
  /// solid): a centre that got behind its plane over its face is pushed back out, not through.
  /// 0: a two-sided sheet (a baffle from STL). Null: all two-sided.
  int* triangle_one_sided;
  /// Impulse received by the three corners of each wall-list entry's triangle since the last
  /// flush, shell frame [N s]: 3 per entry (corner k of triangle partner[e] at 3 e + k). Null
  /// when vertex impulses are not recorded.
  Vec3* corner_impulse;
  /// Wear accumulators, [WallWearQuantity][triangle] (double whatever `real` is, since they
  /// sum many small increments); null when not recorded.
  double* wear;
  real wear_impact_speed;  ///< v0 of impact_excess_energy [m/s]
  real wear_peak_angle;    ///< alpha0 of the impact-angle weight [rad]
  int triangle_count;
  int vertex_count;
  // Uniform bins over the triangles (shell frame) for building the wall lists.
  int* bin_offset;    ///< bin_count + 1
  int* bin_triangle;  ///< triangles of each bin
  Vec3 bin_origin;
  real bin_size;
  int bins_x, bins_y, bins_z;
};

/// Uniform cell grid over the particles (inertial frame) for building the particle lists.
struct CellGridView {
  int* cell_start;  ///< first sorted slot of each cell, or -1 if empty
  int* cell_end;    ///< one past the last
  Vec3 origin;
  real cell_size;
  int cells_x, cells_y, cells_z;
  int periodic_z;  ///< 1: z wraps with period `period_z`, origin.z = 0
  real period_z;
};

/// Log-binned spectra of the energy dissipated per collision, by pair type.
/// Layout: [pair_type][kind][bin], kind 0 = normal, 1 = shear.
struct CollisionSpectrumView {
  double* energy;             ///< summed dissipated energy of the collisions in a bin [J]
  unsigned long long* count;  ///< number of collisions in a bin
  double* useful_energy;      ///< [pair_type]: normal energy of collisions above the threshold
  unsigned long long* useful_count;  ///< [pair_type]
  double log10_min_energy;           ///< lower edge of bin 0
  double bins_per_decade;
  int bins;
  int material_count;       ///< particle and wall materials together
  double useful_threshold;  ///< normal dissipated energy of a useful impact [J]
};

/// Everything of one step that is not an array.
struct StepParameters {
  ContactModel model;
  const ContactPairParameters* pair;  ///< [material_count * material_count]
  int material_count;
  Vec3 gravity;
  real dt;
  real skin;
  real shell_cos, shell_sin;  ///< rotation of the shell frame into the inertial frame
  real shell_omega;           ///< about +z [rad/s]
  real contact_tolerance;     ///< coincidence tolerance of the smooth-wall rule [m]
  const Vec3*
      external_force;  ///< per persistent id, held over the steps (the slurry's); null: none
};

/// Upper-triangle index of an unordered material pair (i, j) among n materials.
TUMBLER_HD_INLINE int pair_type_index(int a, int b, int n) {
  const int lo = a < b ? a : b, hi = a < b ? b : a;
  return lo * n - (lo * (lo - 1)) / 2 + (hi - lo);
}

}  // namespace tumbler::charge
