#pragma once
/// @file charge_solver.h
/// The one class users of the charge library see: a DEM system of spheres and triangle
/// walls on the CPU or a GPU. It takes and returns flat host arrays; it knows nothing of
/// meshes, deal.II, HDF5 or VTK.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tumbler/charge/charge_state.h"
#include "tumbler/charge/contact_model.h"
#include "tumbler/charge/step_view.h"
#include "tumbler/charge/vec3.h"
#include "tumbler/execution/backend.h"

namespace tumbler::charge {

using execution::Backend;

/// True when the library was built with CUDA and a device is present.
bool cuda_device_available();
/// Name of the CUDA device, or an empty string.
std::string cuda_device_name();
/// Starts (true) or stops (false) the CUDA profiler's capture, so that a profiler started with
/// capture off (`ncu --profile-from-start off`) sees only the steps in between; does nothing
/// in a build without CUDA or on a machine without a device.
void set_cuda_profiler_capture(bool on);

/// Everything that defines a DEM system at its start.
struct ChargeSetup {
  // Laws and constants.
  ContactModel model;
  std::vector<ContactPairParameters> pair;  ///< [material_count^2], see make_pair_table
  int material_count = 0;
  Vec3 gravity{0, real(-9.81), 0};
  double time_step = 0;  ///< [s]
  double skin = 0;       ///< Verlet skin [m]; lists are rebuilt when a particle moved skin/2
  double contact_tolerance = 1e-9;  ///< coincidence of contact points in the smooth-wall rule [m]

  // Domain of the particle cell grid (inertial frame). Particles outside are still found,
  // in the boundary cells, only more slowly.
  Vec3 domain_min{0, 0, 0}, domain_max{1, 1, 1};
  bool periodic_z = false;  ///< z wraps on [0, domain_max.z); domain_min.z must be 0

  // Particles.
  std::vector<Vec3> position, velocity, spin;
  std::vector<real> radius;
  std::vector<real> density;  ///< per particle [kg/m^3]
  std::vector<int> material;

  // Triangle walls in the shell frame.
  std::vector<Vec3> wall_vertex;
  std::vector<int> wall_triangle;  ///< 3 vertex indices per triangle
  std::vector<int> wall_triangle_material;
  /// Per triangle, 1: the face of a solid (liner, end wall) whose normal (e1 x e2 in vertex
  /// order) points out of it, so a particle pushed behind its plane comes back out; 0: a
  /// two-sided sheet. Empty: every triangle two-sided.
  std::vector<int> wall_triangle_one_sided;
  bool record_vertex_impulse = false;  ///< accumulate the impulse on every wall vertex

  // Wear of the walls (see WallWear).
  bool record_wall_wear = false;           ///< accumulate the wear measures of every wall triangle
  double wear_impact_speed = 0.1;          ///< v0 of WallWear::impact_excess_energy [m/s]
  double wear_peak_impact_angle_deg = 22;  ///< alpha0 of WallWear::impact_angle_energy [deg]

  // Collision spectra.
  double spectrum_min_energy = 1e-10;  ///< lower edge of the first bin [J]
  double spectrum_bins_per_decade = 10;
  int spectrum_bins = 130;               ///< up to 1e3 J with the defaults
  double useful_impact_energy = 2.5e-5;  ///< [J]
};

/// Particle state copied back to the host, in persistent-id order.
struct ParticleSnapshot {
  std::vector<Vec3> position, velocity, spin, force;
  std::vector<real> radius, mass;
  std::vector<int> material;
  /// Velocities are stored at half steps (leapfrog); these are the averages of the last
  /// two, i.e. the velocities at the snapshot's time, for energies.
  std::vector<Vec3> velocity_now, spin_now;
};

/// Collision spectra: [pair_type][kind][bin], kind 0 normal, 1 shear.
struct CollisionSpectrum {
  std::vector<double> energy;
  std::vector<unsigned long long> count;
  std::vector<double> useful_energy;
  std::vector<unsigned long long> useful_count;
  int bins = 0, pair_types = 0;
  double log10_min_energy = 0, bins_per_decade = 0, useful_threshold = 0;
};

/// Wear and contact-stress measures of every wall triangle, accumulated since the last take.
///
/// Each step, every accepted particle-wall contact (after the smooth-wall rule) credits the
/// triangle it was found on. With, for that contact,
///   v_rel = particle surface velocity minus wall velocity at the contact point (spin included),
///   n     = unit contact normal, from the particle's centre toward the wall,
///   F_n   = normal part of the force on the particle, F_t its tangential part,
///   v_n   = v_rel . n (approach speed), v_t = |v_rel - v_n n| (slip speed),
/// the per-step quantities are sums over steps of the expressions below. Dissipations are the
/// step's increments of the contact history's sums (the same ones the collision spectra bin),
/// so a contact that glides onto a neighbouring triangle, and takes its history along, credits
/// each triangle with what was dissipated on it. The per-impact quantities are credited once,
/// when a collision begins: an accepted contact whose history was not active after the
/// hand-over, so a glide across an edge is not a new impact. With m the particle's mass,
/// v = |v_rel| and v_n clamped at 0, alpha is the impact
/// angle to the surface plane, sin alpha = v_n / v, and w(alpha) = (alpha/alpha0)
/// exp(1 - alpha/alpha0) a ductile-erosion weight: 1 at alpha0 (wear_peak_impact_angle_deg),
/// 0 at grazing incidence, 0.186 at normal incidence for alpha0 = 22 deg.
/// Each vector has one entry per triangle; all are empty when record_wall_wear is off.
struct WallWear {
  std::vector<double>
      normal_impulse;  ///< sum |F_n| dt [N s] (time-averaged pressure = this / (area * T))
  std::vector<double> shear_impulse;       ///< sum |F_t| dt [N s]
  std::vector<double> normal_work;         ///< sum |F_n . v_rel| dt, absolute normal power [J]
  std::vector<double> shear_work;          ///< sum |F_t . v_rel| dt, absolute tangential power [J]
  std::vector<double> normal_dissipation;  ///< normal damping dissipation [J] (impact damage)
  std::vector<double>
      shear_dissipation;  ///< friction + tangential damping (+rolling) dissipation [J] (abrasion)
  std::vector<double>
      impact_excess_energy;  ///< per new contact: (1/2) m max(0, v_n^2 - v0^2), v0 = wear_impact_speed [J]
  std::vector<double> impact_angle_energy;  ///< per new contact: (1/2) m |v|^2 w(alpha) [J]
  std::vector<double> impact_count;         ///< new contacts (collisions begun) on the triangle
  std::vector<double> sliding_load;         ///< sum |F_n| |v_t| dt, Archard's integral [N m]
  /// Steps of contacts whose particle's centre was behind the (one-sided) face's plane, pushed
  /// back out of the solid with an overlap above its radius: how often a ball was rammed that
  /// deep into the rubber.
  std::vector<double> behind_face_steps;
};

/// One wear measure: its WallWearQuantity (its slot in the charge's accumulators), its name in
/// result files, its unit and its member of WallWear. wall_wear_fields is the one list of the
/// measures: the charge's accumulators, a run's totals, the result file and the tests use it.
struct WallWearField {
  WallWearQuantity quantity;
  const char* name;
  const char* unit;
  std::vector<double> WallWear::*member;
};

inline constexpr WallWearField wall_wear_fields[wall_wear_quantity_count] = {
    {WallWearQuantity::normal_impulse, "normal_impulse", "N s", &WallWear::normal_impulse},
    {WallWearQuantity::shear_impulse, "shear_impulse", "N s", &WallWear::shear_impulse},
    {WallWearQuantity::normal_work, "normal_work", "J", &WallWear::normal_work},
    {WallWearQuantity::shear_work, "shear_work", "J", &WallWear::shear_work},
    {WallWearQuantity::normal_dissipation, "normal_dissipation", "J",
     &WallWear::normal_dissipation},
    {WallWearQuantity::shear_dissipation, "shear_dissipation", "J", &WallWear::shear_dissipation},
    {WallWearQuantity::impact_excess_energy, "impact_excess_energy", "J",
     &WallWear::impact_excess_energy},
    {WallWearQuantity::impact_angle_energy, "impact_angle_energy", "J",
     &WallWear::impact_angle_energy},
    {WallWearQuantity::impact_count, "impact_count", "1", &WallWear::impact_count},
    {WallWearQuantity::sliding_load, "sliding_load", "N m", &WallWear::sliding_load},
    {WallWearQuantity::behind_face_steps, "behind_face_steps", "1", &WallWear::behind_face_steps},
};

/// The field of quantity q (wall_wear_fields is in WallWearQuantity order).
constexpr const WallWearField& wall_wear_field(WallWearQuantity q) {
  return wall_wear_fields[int(q)];
}

/// Counters a run reports.
struct ChargeStatistics {
  std::int64_t steps = 0;
  std::int64_t list_builds = 0;
  std::int64_t particle_list_entries = 0;  ///< pairs within reach (each pair one entry)
  std::int64_t wall_list_entries = 0;
  /// The walls' triangle bins rebuilt (on the host) since the start of this process's run, and
  /// the wall time they took [s]: a deforming wall's cost beyond its lists.
  std::int64_t wall_bin_builds = 0;
  double wall_bin_build_seconds = 0;
};

/// Contacts now (after the last force computation): particle pairs that touch (2 x
/// particle_pairs / N is the mean coordination number) and the triangle contacts the
/// smooth-wall rule accepted.
struct ContactCounts {
  std::int64_t particle_pairs = 0;
  std::int64_t wall_contacts = 0;
};

class ChargeSolver {
 public:
  virtual ~ChargeSolver() = default;

  /// Advances `steps` time steps. The shell turns at its current omega; its angle grows
  /// by omega * dt each step.
  virtual void advance(int steps) = 0;

  /// Sets the angular velocity of the shell frame (rad/s about +z) for the next steps.
  virtual void set_shell_omega(double omega) = 0;
  virtual double shell_angle() const = 0;
  virtual double shell_omega() const = 0;
  virtual double time() const = 0;
  virtual double time_step() const = 0;

  /// Copies the particle state to the host.
  virtual ParticleSnapshot snapshot() const = 0;

  /// Mean z torque about the mill axis of all particle forces on the walls since the last
  /// call (the torque the charge puts on the shell, N m), and the steps it covers.
  virtual double take_mean_wall_torque(std::int64_t* steps_covered = nullptr) = 0;

  /// Impulse received by every wall vertex (shell frame) since the last call; zeroes it.
  virtual std::vector<Vec3> take_vertex_impulse() = 0;

  /// Wear measures of every wall triangle since the last call (empty vectors when
  /// ChargeSetup::record_wall_wear is off); zeroes them.
  virtual WallWear take_wall_wear() = 0;

  /// Moves the wall vertices (shell frame) and gives them velocities relative to the frame.
  virtual void set_wall_vertices(const std::vector<Vec3>& position,
                                 const std::vector<Vec3>& velocity) = 0;

  /// The wall vertices' arrays in the backend's own memory (device memory on CUDA), for an
  /// exchange that moves the walls and takes their impulses without a host copy (the deformable
  /// liner's, coupling/exchange/surface_link.h). impulse is null unless
  /// ChargeSetup::record_vertex_impulse.
  struct WallVertexArrays {
    Vec3* position = nullptr;
    Vec3* velocity = nullptr;
    Vec3* impulse = nullptr;
    int count = 0;
  };
  virtual WallVertexArrays wall_vertex_arrays() = 0;
  /// After positions were written in wall_vertex_arrays(): the lists and the triangle bins learn
  /// how far the walls moved, as set_wall_vertices tells them itself.
  virtual void wall_vertices_written() = 0;
  /// Brings every impulse since the last take onto wall_vertex_arrays().impulse; whoever takes
  /// them from there zeroes them (take_vertex_impulse does both, through the host).
  virtual void flush_vertex_impulse() = 0;

  /// A force on every particle, by persistent id (the setup's order), held until set again:
  /// the slurry's drag and pressure-gradient forces, constant over a fluid step. Empty: none.
  virtual void set_external_forces(const std::vector<Vec3>& by_id) = 0;

  virtual CollisionSpectrum spectrum() const = 0;
  virtual ChargeStatistics statistics() const = 0;
  /// Counts the contacts (one pass over both lists): a measure of the charge's state, so that
  /// two rates are compared only at the same packing.
  virtual ContactCounts contact_counts() const = 0;
  virtual Backend backend() const = 0;

  /// The whole state between two steps (charge_state.h), copied to the host.
  virtual ChargeState save_state() const = 0;
  /// Continues from a saved state. The solver must have been built from the same setup (the
  /// same particles, walls and recordings); a state that does not fit it throws
  /// std::invalid_argument naming what differs.
  virtual void restore_state(const ChargeState& state) = 0;
};

/// Builds a solver on the chosen backend; throws std::invalid_argument on a bad setup and
/// std::runtime_error when the backend is not available.
std::unique_ptr<ChargeSolver> make_charge_solver(const ChargeSetup& setup, Backend backend);

}  // namespace tumbler::charge
