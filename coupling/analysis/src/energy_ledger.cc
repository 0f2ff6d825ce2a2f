#include "tumbler/coupling/analysis/energy_ledger.h"

#include <cmath>

namespace tumbler::coupling::analysis {

EnergyLedger::State EnergyLedger::charge_state(const charge::ChargeSolver& solver) const {
  State s;
  const charge::ParticleSnapshot p = solver.snapshot();
  for (std::size_t i = 0; i < p.mass.size(); ++i) {
    const double m = p.mass[i], r = p.radius[i];
    const auto& v = p.velocity_now[i];
    const auto& w = p.spin_now[i];
    s.charge_kinetic +=
        0.5 * m * (double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z) +
        0.5 * 0.4 * m * r * r * (double(w.x) * w.x + double(w.y) * w.y + double(w.z) * w.z);
    const auto& x = p.position[i];
    s.charge_potential -=
        m * (double(gravity_.x) * x.x + double(gravity_.y) * x.y + double(gravity_.z) * x.z);
  }
  const charge::CollisionSpectrum sp = solver.spectrum();
  for (double e : sp.energy)
    s.contact_dissipation += e;
  return s;
}

void EnergyLedger::start(const State& s) {
  last_ = s;
  started_ = true;
}

void EnergyLedger::close_revolution(const State& s) {
  if (!started_) {
    start(s);
    return;
  }
  Revolution r;
  r.drive_work = s.drive_work - last_.drive_work;
  r.contact_dissipation = s.contact_dissipation - last_.contact_dissipation;
  r.rubber_dissipation = s.rubber_dissipation - last_.rubber_dissipation;
  r.charge_energy_change =
      (s.charge_kinetic + s.charge_potential) - (last_.charge_kinetic + last_.charge_potential);
  r.liner_energy_change = s.liner_stored - last_.liner_stored;
  r.liner_work = s.liner_work - last_.liner_work;
  r.body_work = s.liner_body_work - last_.liner_body_work;
  r.residual = r.drive_work - (r.charge_energy_change + r.contact_dissipation +
                               r.liner_energy_change + r.rubber_dissipation - r.body_work);
  r.relative_residual = std::abs(r.drive_work) > 0 ? r.residual / r.drive_work : 0.0;
  revolutions_.push_back(r);
  last_ = s;
}

}  // namespace tumbler::coupling::analysis
