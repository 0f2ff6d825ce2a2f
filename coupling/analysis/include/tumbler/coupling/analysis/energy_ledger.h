#pragma once
/// @file energy_ledger.h
/// The energy balance of a mill run, revolution by revolution: the work of the mill drive goes
/// into the charge's kinetic and potential energy, the contacts' dissipation, and (deformable
/// liner) the rubber's stored energy and damping:
///   W_drive = dE_charge + D_contacts + dE_liner + D_rubber - W_body,
/// W_drive the integral of the drive power (torque of the charge on the shell times omega) and
/// W_body the work of gravity and the turning frame's forces on the liner. What is left over
/// (residual) is energy held in contacts that have not ended yet (a collision's dissipation is
/// counted when it ends) and the one-exchange lag of the coupling.

#include <vector>

#include "tumbler/charge/charge_solver.h"

namespace tumbler::coupling::analysis {

class EnergyLedger {
 public:
  /// Cumulative quantities at one instant [J].
  struct State {
    double drive_work = 0;  ///< since the start
    double charge_kinetic = 0, charge_potential = 0;
    double contact_dissipation =
        0;                    ///< of every collision that has ended, all pairs, normal + shear
    double liner_stored = 0;  ///< kinetic + strain energy of the liner
    double liner_work = 0;    ///< work of the charge on the liner's deformation, since the start
    double rubber_dissipation = 0;  ///< Rayleigh damping, since the start
    double liner_body_work = 0;     ///< gravity and frame forces on the liner, since the start
  };
  /// One revolution's terms [J].
  struct Revolution {
    double drive_work = 0, contact_dissipation = 0, rubber_dissipation = 0;
    double charge_energy_change = 0, liner_energy_change = 0, liner_work = 0, body_work = 0;
    double residual = 0, relative_residual = 0;  ///< residual / drive work
  };

  explicit EnergyLedger(charge::Vec3 gravity) : gravity_(gravity) {}

  /// The charge's energies and the contact dissipation from the solver (liner terms zero).
  State charge_state(const charge::ChargeSolver& solver) const;
  void start(const State& s);
  void close_revolution(const State& s);
  const std::vector<Revolution>& revolutions() const { return revolutions_; }

  /// Shows a checkpoint's archive every member of the state (state_archive.h), for writing and
  /// reading alike.
  template <class Archive>
  void archive(Archive& a) {
    std::vector<State> last{last_};
    a.plain("last", last);
    if (last.size() == 1)
      last_ = last[0];
    a.integer("started", started_);
    a.plain("revolutions", revolutions_);
  }

 private:
  charge::Vec3 gravity_;
  State last_{};
  bool started_ = false;
  std::vector<Revolution> revolutions_;
};

}  // namespace tumbler::coupling::analysis
