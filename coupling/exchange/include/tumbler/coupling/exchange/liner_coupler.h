#pragma once
/// @file liner_coupler.h
/// The two-way exchange between the DEM charge and the finite-element rubber liner.
///
/// The exchange (docs/physics_coupling.md). The charge lives in the inertial frame,
/// the liner in the frame turning with the shell. Each exchange:
///  1. the liner's contact surface goes to the charge: vertex positions X + u^n and velocities
///     v^{n-1/2} relative to the shell frame (the charge adds the frame's rotation itself);
///  2. the charge runs n steps against it and returns the impulse J_i it put on every surface
///     vertex (each contact force split to its triangle's vertices by barycentric weights);
///  3. the liner takes F_i = J_i / (n dt_c) as nodal forces and advances one central-difference
///     step of dt_s = n dt_c.
/// So the liner receives exactly the impulse the charge gave (momentum is conserved across the
/// interface every exchange), lagged by at most one exchange. n comes from plan_exchange
/// (exchange_plan.h); m = 1 always: holding a contact force over several structure steps let
/// the surface nodes' contact mode grow until cells inverted.
///
/// The liner is the explicit one (structure/explicit, no deal.II): it takes the steps, and its
/// measures (ExplicitLinerMeasures) serve the sensors and stresses. The deal.II model of the same
/// liner, for its frames and static solves, mirrors it where deal.II is built
/// (liner_output_model.h).
///
/// Axial treatment: a periodic charge slice meets a plane-strain liner slice (u_z = 0 on both
/// axial faces, a slice of a long liner loaded alike along the axis); a charge between end walls
/// meets a liner of the same length whose axial faces are as Structure/Axial says.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/coupling/exchange/exchange_plan.h"
#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/meshes/surface_mesh.h"
#include "tumbler/structure/explicit/explicit_liner.h"

namespace tumbler::structure {
class ExplicitLinerMeasures;
}  // namespace tumbler::structure

namespace tumbler::coupling::exchange {

class SurfaceLink;

/// The coupler's state between two exchanges: the liner's, the pulp's share still to come, and
/// the sensors' running sum; what a checkpoint holds beside the charge's (charge_state.h).
struct LinerCouplerState {
  structure::ExplicitLinerState liner;
  std::vector<charge::Vec3> pulp_share;  ///< per surface vertex, each exchange's [N s]
  int pulp_exchanges_left = 0;
  bool last_with_pulp = false;
  long long exchanges_since_take = 0;
  std::vector<double> sensor_impulse;             ///< 3 per surface vertex [N s]
  std::vector<charge::Vec3> last_charge_impulse;  ///< per surface vertex [N s]
};

/// Wall time spent in each part of the coupled step [s].
struct CouplingTimers {
  double charge = 0, structure = 0, exchange = 0;
};

/// The liner's side of the energy balance, cumulative since the run began [J].
struct LinerEnergy {
  double stored = 0;              ///< kinetic + strain energy now
  double charge_work = 0;         ///< work of the charge's forces on the liner's deformation
  double rubber_dissipation = 0;  ///< Rayleigh damping
  double body_force_work = 0;     ///< gravity and the turning frame's forces
};

/// The momentum of one exchange, shell frame [N s]: what the charge and the pulp put on the
/// surface (sums of the vertex impulses) and what the liner took (sum of nodal forces times the
/// structure step). The liner takes their sum to round-off.
struct ExchangeImpulse {
  std::array<double, 3> given_by_charge{}, given_by_pulp{}, received_by_liner{};
};

class LinerCoupler {
 public:
  /// Builds the liner's mesh and model. Throws CaseError naming the parameter: a mesh whose
  /// contact surface is not the charge's wall (off the Liner profile, or not spanning the Mill's
  /// length), an axial treatment that does not match the charge's.
  explicit LinerCoupler(const cases::Case& c);
  ~LinerCoupler();
  LinerCoupler(const LinerCoupler&) = delete;
  LinerCoupler& operator=(const LinerCoupler&) = delete;

  /// The contact surface as the charge's wall (vertex i = surface vertex i), shell frame.
  const meshes::SurfaceMesh& charge_wall() const { return wall_; }
  const meshes::HexMesh& mesh() const { return mesh_; }

  /// The plan for the charge of `model` (exchange_plan.h); changes nothing.
  ExchangePlan plan_exchange(const cases::MillModel& model) const;
  /// Applies a plan: the charge of `model` steps at the plan's dt_c, the contact surface gets
  /// the mass the plan's dt_s needs, the liner steps at dt_s; the walls after the liner's in
  /// `model` (end walls, STL walls) stay where they are.
  void apply(const ExchangePlan& plan, cases::MillModel& model);
  const ExchangePlan& plan() const { return plan_; }
  double stable_structure_time_step() const { return stable_time_step_; }  ///< with added mass
  double added_mass() const { return added_mass_; }  ///< on the contact surface [kg]
  /// How the liner's axial faces are held (Structure/Axial constraint, automatic resolved).
  structure::AxialConstraint axial_constraint() const { return case_.structure.options.axial; }
  /// The case the liner was built from, its axial constraint resolved.
  const cases::Case& liner_case() const { return case_; }
  std::uint64_t dof_count() const;
  std::uint64_t cell_count() const;

  /// One exchange (steps 1-3 above) at shell angular velocity omega and acceleration omega_dot.
  /// With the charge and the liner on one backend the surface and its loads stay in that backend's
  /// memory (surface_link.h); otherwise they cross the host.
  void exchange(charge::ChargeSolver& solver, double omega, double omega_dot);
  /// The load on each contact-surface vertex since the last take, 3 per vertex [N s]: the charge's
  /// impulses and the pulp's shares (set_pulp_impulse), summed over the exchanges, and in
  /// *duration the time they cover [s]; zeroes the sum.
  std::vector<double> take_sensor_impulse(double* duration);
  /// The charge's walls as the liner's surface is now, shell frame: the contact surface's vertices
  /// (X + u, velocity relative to the shell) followed by the walls that stay where they are.
  void charge_wall_state(std::vector<charge::Vec3>& position,
                         std::vector<charge::Vec3>& velocity) const;
  /// The pulp's impulse on each contact-surface vertex over the next `exchanges` exchanges (shell
  /// frame) [N s], one fluid step of the slurry: each of those exchanges gives the liner an equal
  /// share of it beside the charge's, so the liner takes all of it. Throws std::logic_error while
  /// an earlier one is not used up (its rest would be lost).
  void set_pulp_impulse(const std::vector<charge::Vec3>& impulse, int exchanges);
  /// The last exchange's momentum (copied from the backend's memory: for checks, not every step).
  ExchangeImpulse last_exchange() const;

  LinerEnergy energy() const;

  /// The whole state, copied to the host; restore_state continues from one (throws
  /// std::invalid_argument naming what does not fit a coupler of this case and plan).
  LinerCouplerState save_state() const;
  void restore_state(const LinerCouplerState& state);
  CouplingTimers timers() const { return timers_; }

  /// The explicit liner that takes the steps: the state, surface forces, energies.
  structure::ExplicitLiner& liner() { return *liner_; }
  const structure::ExplicitLiner& liner() const { return *liner_; }
  /// The explicit liner's measures: lifter sensors, probes, stresses, the step margin.
  structure::ExplicitLinerMeasures& measures() { return *measures_; }
  const structure::ExplicitLinerMeasures& measures() const { return *measures_; }

 private:
  meshes::HexMesh mesh_;
  std::unique_ptr<structure::ExplicitLiner> liner_;
  std::unique_ptr<structure::ExplicitLinerMeasures> measures_;
  meshes::SurfaceMesh wall_;
  cases::Case case_;
  ExchangePlan plan_;
  double stable_time_step_ = 0, added_mass_ = 0;
  std::array<double, 3> gravity_{0.0, -9.81, 0.0};  ///< the charge's, inertial frame
  std::unique_ptr<SurfaceLink> link_;
  std::vector<charge::Vec3> positions_, velocities_;  ///< the walls through the host
  std::vector<charge::Vec3> pulp_impulse_;            ///< the share of each exchange still to come
  int pulp_exchanges_left_ = 0;
  bool last_with_pulp_ = false;         ///< the last exchange took a share of the pulp's impulse
  long long exchanges_since_take_ = 0;  ///< exchanges in the sensors' sum
  std::vector<charge::Vec3>
      fixed_vertices_;  ///< end walls and STL walls after the liner's vertices
  CouplingTimers timers_;
};

}  // namespace tumbler::coupling::exchange
