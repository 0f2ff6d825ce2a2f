#pragma once
/// @file slurry_coupler.h
/// The pulp in the mill (Slurry/Model = sph): an SPH fluid filled into the settled charge's voids,
/// walled by the liner's surface turning with the shell, two-way with the balls or one-way
/// through the charge as a porous medium (Slurry/Coupling).
///
/// Each fluid step of n charge steps (n dt_c at most the fluid's stable step; with a deformable
/// liner n is a whole number of the liner's exchanges):
///  1. the walls go to the fluid at the shell's angle at the middle of the step, with the shell's
///     velocity (a deformable liner's surface as it is now, with its own velocity besides);
///  2. two-way, the balls go to the fluid (their positions and velocities now), which returns its
///     force on each (drag and the pressure gradient's); the charge holds those forces over its n
///     steps; one-way, the charge's averaged field goes to the fluid when it is refreshed (every
///     tenth of Slurry/Porous averaging time), and nothing back;
///  3. the fluid advances one step, and its torque on the walls is booked; a deformable liner
///     takes the fluid's impulse on its surface over the step, shared among the step's exchanges;
///  4. the charge advances its n steps (with a deformable liner, through its exchanges).
/// The fluid takes exactly the opposite of the balls' forces over the step, and the liner exactly
/// the fluid's impulse on it (docs/physics_slurry.md).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/charge/sph_fluid.h"
#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/coupling/case/mill_case.h"

namespace tumbler::coupling::exchange {

class LinerCoupler;

/// The slurry's record over a run: at each power sample, the mean torque of the pulp on the
/// walls since the last one [N m], the slice's power it takes [W] and the pulp's largest speed
/// [m/s] (over the sound speed, the Mach number that weak compressibility keeps near 0.1).
struct SlurryRecord {
  std::vector<double> time, torque, power, max_speed;
};

/// The slurry's whole state between two charge steps: what a checkpoint holds.
struct SlurryCouplerState {
  bool filled = false;
  charge::SphFluidState fluid;  ///< once filled
  int steps_per_fluid_step = 1, exchanges_per_fluid_step = 0;
  int pending = 0;  ///< charge steps of the fluid step under way already taken
  double torque_time = 0, torque_sum = 0;
  SlurryRecord record;
  /// With Coupling = one-way porous: the charge's running-averaged solid fraction and momentum
  /// per cell (x, y, z interleaved) and when they were last refreshed [s].
  std::vector<double> porous_fraction, porous_momentum;
  double porous_refreshed_at = 0;
};

class SlurryCoupler {
 public:
  /// Checks the slurry's parameters against the mill (CaseError naming Slurry/...: the porosity
  /// length, the pulp's volume, the sound speed, the fluid's step against the charge's or the
  /// liner's exchange); builds nothing until fill(). With `liner` (a deformable liner, which must outlive this), the pulp's walls are
  /// the liner's surface as it deforms and the liner takes the pulp's load.
  SlurryCoupler(const cases::Case& c,
                const cases::MillModel& m,
                charge::Backend backend,
                LinerCoupler* liner = nullptr);
  ~SlurryCoupler();

  bool filled() const { return bool(fluid_); }
  /// Fills the pulp into the charge's voids from the lowest point up (each lattice point of the
  /// mill taken with the probability of the balls' voidage there) until its volume is Slurry/Void
  /// filling times the voids of the charge's bed at rest, then starts the fluid.
  void fill(const charge::ChargeSolver& charge);
  /// `steps` charge steps with the pulp: whole fluid steps of n charge steps, the last one carried
  /// over to the next call when `steps` ends inside it. `step_charge(k)` takes the charge k steps
  /// (k a whole number of the liner's exchanges with a deformable liner).
  void advance(charge::ChargeSolver& charge,
               long long steps,
               double omega,
               const std::function<void(long long)>& step_charge);
  /// The state between two charge steps, and a run continued from it (std::invalid_argument
  /// naming what does not fit this case's slurry).
  SlurryCouplerState save_state() const;
  void restore_state(const SlurryCouplerState& state);
  /// The mean torque of the pulp on the walls since the last take [N m] (0 before the fill), and
  /// its record at `time` with the shell at `omega`.
  double take_mean_torque(double time, double omega);

  int charge_steps_per_fluid_step() const { return steps_per_fluid_step_; }
  const charge::SphFluid* fluid() const { return fluid_.get(); }
  const SlurryRecord& record() const { return record_; }
  double porosity_length() const { return porosity_length_; }
  /// Slurry/Coupling: "two-way" or "one-way porous".
  const std::string& coupling() const { return case_.slurry.coupling; }
  /// The one-way field's balls' diameter, Sauter's mean of the size classes [m].
  double sauter_diameter() const { return sauter_diameter_; }
  double volume() const;  ///< the pulp's volume in the slice [m^3]
  /// The volume of pulp each SPH particle carries at rest density, dp^3 [m^3].
  double particle_volume() const;
  double wall_seconds() const { return wall_seconds_; }
  /// One line of what was built, for the run's header (empty before the fill).
  std::string description() const;

 private:
  void exchange(charge::ChargeSolver& charge, double omega);
  /// The fluid's setup without its particles and walls: the pulp's parameters, the sound speed,
  /// the domain.
  charge::SphFluidSetup fluid_parameters() const;
  /// Its walls' triangles (the vertices are set at each exchange).
  std::vector<int> wall_triangles() const;
  /// One-way: the charge binned on the polar grid now, blended into the running average with
  /// weight min(1, elapsed / averaging time) (the first time: taken whole), and given the fluid.
  void refresh_porous_field(const charge::ChargeSolver& charge, bool first);
  /// The fluid's step in whole charge steps (or exchanges): its stable step over one of them,
  /// rounded down; less than one is a CaseError naming Slurry/Particle spacing.
  int fluid_step_quanta(const charge::SphTimeStep& limits) const;
  /// The walls at shell angle theta, inertial frame, with the shell turning at omega.
  void walls_at(double theta,
                double omega,
                std::vector<charge::Vec3>& x,
                std::vector<charge::Vec3>& v) const;

  const cases::Case& case_;
  const cases::MillModel& model_;
  charge::Backend backend_;
  LinerCoupler* liner_;
  double porosity_length_ = 0, target_volume_ = 0;
  std::unique_ptr<charge::SphFluid> fluid_;
  int steps_per_fluid_step_ = 1, pending_ = 0;
  int exchanges_per_fluid_step_ = 0;  ///< with a deformable liner
  std::vector<charge::Vec3> wall_x_, wall_v_;
  double torque_time_ = 0, torque_sum_ = 0, wall_seconds_ = 0;
  SlurryRecord record_;
  // One-way porous coupling: the field's running average (SlurryCouplerState).
  bool one_way_ = false;
  double sauter_diameter_ = 0;
  std::vector<double> porous_fraction_, porous_momentum_;
  double porous_refreshed_at_ = 0;
};

}  // namespace tumbler::coupling::exchange
