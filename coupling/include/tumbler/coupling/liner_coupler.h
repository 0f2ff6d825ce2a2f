#pragma once
/// @file liner_coupler.h
/// The two-way exchange between the DEM charge and the finite-element rubber liner, and what it
/// measures: lifter sensors (deflection signature, contact force, section force, strain gauge),
/// liner stress and the wear of the contact surface.
///
/// The exchange (DESIGN.md, "Frames and the exchange"). The charge lives in the inertial frame,
/// the liner in the frame turning with the shell. Each exchange:
///  1. the liner's contact surface goes to the charge: vertex positions X + u^n and velocities
///     v^{n-1/2} relative to the shell frame (the charge adds the frame's rotation itself);
///  2. the charge runs n steps against it and returns the impulse J_i it put on every surface
///     vertex (each contact force split to its triangle's vertices by barycentric weights);
///  3. the liner takes F_i = J_i / (n dt_c) as nodal forces and advances one central-difference
///     step of dt_s = n dt_c.
/// So the liner receives exactly the impulse the charge gave (momentum is conserved across the
/// interface every exchange), lagged by at most one exchange. n is the largest whole number
/// with n dt_c within the structure's stable step, Irons' bound with the contact stiffness added
/// at every surface vertex; when even one charge step is above it, the charge steps at the
/// structure's stable step (m = 1 always: holding a contact force over several structure steps
/// let the surface nodes' contact mode grow until cells inverted).
///
/// Axial treatment: a periodic charge slice meets a plane-strain liner slice (u_z = 0 on both
/// axial faces, a slice of a long liner loaded alike along the axis); a charge between end walls
/// meets a liner of the same length whose axial faces are as Structure/Axial says.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/coupling/case_parameters.h"
#include "tumbler/coupling/mill_case.h"
#include "tumbler/meshes/surface_mesh.h"

namespace tumbler::structure {
class LinerModel;
}

namespace tumbler::coupling {

class ResultFile;

/// Wall time spent in each part of the coupled step [s].
struct CouplingTimers {
  double charge = 0, structure = 0, exchange = 0;
};

/// The liner's side of the energy balance, cumulative since the run began [J].
struct LinerEnergy {
  double stored = 0;               ///< kinetic + strain energy now
  double charge_work = 0;          ///< work of the charge's forces on the liner's deformation
  double rubber_dissipation = 0;   ///< Rayleigh damping
  double body_force_work = 0;      ///< gravity and the turning frame's forces
};

/// The rigid-liner wall of a case: the contact surface of the liner's hex mesh, undeformed (the
/// same surface a deformable run starts from). triangle_tag is the face index in the mesh.
meshes::SurfaceMesh rigid_liner_wall(const Case& c);

class LinerCoupler {
 public:
  /// Builds the liner's mesh and model, the sensors and probes. Throws CaseError naming the
  /// parameter: a sensor point outside the rubber, a mesh whose contact surface is not the
  /// charge's wall (off the Liner profile, or not spanning the Mill's length), an axial
  /// treatment that does not match the charge's.
  explicit LinerCoupler(const Case& c);
  ~LinerCoupler();
  LinerCoupler(const LinerCoupler&) = delete;
  LinerCoupler& operator=(const LinerCoupler&) = delete;

  /// The contact surface as the charge's wall (vertex i = surface vertex i), shell frame.
  const meshes::SurfaceMesh& charge_wall() const;

  /// Chooses n for the charge step of `model` from the structure's stable step with the
  /// stiffest ball-liner contact's spring and dashpot on a surface vertex. When one charge step
  /// is already above it, n = 1: mass is added to the contact-surface vertices that need it, up to
  /// Coupling/Added mass limit of the liner's mass, and beyond that the model's charge step is
  /// lowered to the largest step the limit makes stable. Throws
  /// CaseError("Coupling/Charge steps per exchange") with the stable step, the mass it would need
  /// and the largest n allowed when a user's n is too large.
  void choose_exchange(MillModel& model);
  bool charge_step_reduced() const;  ///< the charge step was lowered to the structure's
  int charge_steps_per_exchange() const;
  double structure_time_step() const;
  double stable_structure_time_step() const;  ///< with the contact spring, dashpot and added mass
  double contact_stiffness() const;           ///< per surface vertex [N/m]
  double contact_damping() const;             ///< per surface vertex [N s/m]
  double added_mass() const;                  ///< on the contact surface [kg]
  double liner_mass() const;                  ///< before mass scaling [kg]
  std::uint64_t dof_count() const;
  std::uint64_t cell_count() const;

  /// One exchange (steps 1-3 above) at shell angular velocity omega and acceleration omega_dot.
  void exchange(charge::ChargeSolver& solver, double omega, double omega_dot);

  /// From now on the run is at full speed: wear, stress maxima and signature bins start afresh.
  /// `shell_angle` is the angle at which full speed began [rad].
  void start_steady_state(charge::ChargeSolver& solver, double shell_angle);
  /// Records the sensors and stress probes at the current state.
  void sample(double time, double shell_angle);
  /// Adds the charge's wear since the last call to the run's totals.
  void collect_wear(charge::ChargeSolver& solver);
  /// The contact-steps at full speed with a ball's centre behind a liner face (pushed back out
  /// of the rubber with more than its radius of overlap), summed over the surface.
  double behind_face_contact_steps() const;

  LinerEnergy energy() const;
  CouplingTimers timers() const;

  /// The momentum of the last exchange, shell frame [N s]: what the charge put on the surface
  /// (sum of the vertex impulses) and what the liner took (sum of nodal forces times the
  /// structure steps' time). They agree to round-off.
  struct ExchangeImpulse {
    std::array<double, 3> given_by_charge{}, received_by_liner{};
  };
  ExchangeImpulse last_exchange() const;

  /// The liner model itself, for measures beyond the coupler's (tests, static checks).
  structure::LinerModel& model();

  /// A liner frame: the volume (displacement, von Mises, maxima) and the deformed contact surface
  /// with the wear so far. Returns the two file names (volume .pvtu, surface .vtp).
  std::array<std::string, 2> write_frame(const std::string& directory, unsigned index);

  /// Writes /sensors, /liner_stress and /wear (steady_duration: time at full speed [s]) and
  /// prints the signature's features.
  void write_results(ResultFile& result, double steady_duration, double scale_to_full_length, bool print) const;

  /// Features of the first sensor lifter's signature (for summaries and tests).
  struct SignatureSummary {
    bool found = false;
    double toe_deg = 0, shoulder_deg = 0, largest_peak_deg = 0, peak_spacing_deg = 0;
    double peak_contact_force = 0;  ///< largest per-angle mean of the lifter's contact force (slice) [N]
    double peak_deflection = 0;     ///< largest per-angle mean of -deflection [m]
  };
  SignatureSummary signature_summary() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tumbler::coupling
