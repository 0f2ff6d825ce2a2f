#pragma once
/// @file charge_solver.h
/// The one class users of the charge library see: a DEM system of spheres and triangle
/// walls on the CPU or a GPU. It takes and returns flat host arrays; it knows nothing of
/// meshes, deal.II, HDF5 or VTK.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tumbler/charge/contact_model.h"
#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

enum class Backend { cpu, cuda };

/// True when the library was built with CUDA and a device is present.
bool cuda_device_available();
/// Name of the CUDA device, or an empty string.
std::string cuda_device_name();

/// Everything that defines a DEM system at its start.
struct ChargeSetup {
  // Laws and constants.
  ContactModel model;
  std::vector<ContactPairParameters> pair;  ///< [material_count^2], see make_pair_table
  int material_count = 0;
  Vec3 gravity{0, real(-9.81), 0};
  double time_step = 0;        ///< [s]
  double skin = 0;             ///< Verlet skin [m]; lists are rebuilt when a particle moved skin/2
  double contact_tolerance = 1e-9;  ///< coincidence of contact points in the smooth-wall rule [m]

  // Domain of the particle cell grid (inertial frame). Particles outside are still found,
  // in the boundary cells, only more slowly.
  Vec3 domain_min{0, 0, 0}, domain_max{1, 1, 1};
  bool periodic_z = false;     ///< z wraps on [0, domain_max.z); domain_min.z must be 0

  // Particles.
  std::vector<Vec3> position, velocity, spin;
  std::vector<real> radius;
  std::vector<real> density;   ///< per particle [kg/m^3]
  std::vector<int> material;

  // Triangle walls in the shell frame.
  std::vector<Vec3> wall_vertex;
  std::vector<int> wall_triangle;           ///< 3 vertex indices per triangle
  std::vector<int> wall_triangle_material;
  bool record_vertex_impulse = false;       ///< accumulate the impulse on every wall vertex

  // Collision spectra.
  double spectrum_min_energy = 1e-10;       ///< lower edge of the first bin [J]
  double spectrum_bins_per_decade = 10;
  int spectrum_bins = 130;                  ///< up to 1e3 J with the defaults
  double useful_impact_energy = 2.5e-5;     ///< [J]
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

/// Counters a run reports.
struct ChargeStatistics {
  std::int64_t steps = 0;
  std::int64_t list_builds = 0;
  std::int64_t particle_list_entries = 0;
  std::int64_t wall_list_entries = 0;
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

  /// Moves the wall vertices (shell frame) and gives them velocities relative to the frame.
  virtual void set_wall_vertices(const std::vector<Vec3>& position,
                                 const std::vector<Vec3>& velocity) = 0;

  virtual CollisionSpectrum spectrum() const = 0;
  virtual ChargeStatistics statistics() const = 0;
  virtual Backend backend() const = 0;
};

/// Builds a solver on the chosen backend; throws std::invalid_argument on a bad setup and
/// std::runtime_error when the backend is not available.
std::unique_ptr<ChargeSolver> make_charge_solver(const ChargeSetup& setup, Backend backend);

}  // namespace tumbler::charge
