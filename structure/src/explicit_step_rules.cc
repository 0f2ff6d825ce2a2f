// The explicit step's shared checks and messages (explicit_step_rules.h).

#include "tumbler/structure/explicit_step_rules.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tumbler::structure {

NodeOscillator node_oscillator(double cell_stiffness,
                               const StructureOptions& options,
                               bool on_contact_surface,
                               double contact_stiffness,
                               double contact_damping) {
  NodeOscillator o;
  o.cell_stiffness = cell_stiffness;
  o.alpha = options.rayleigh_alpha;
  o.beta = options.rayleigh_beta;
  if (on_contact_surface) {
    o.contact_stiffness = std::max(0.0, contact_stiffness);
    o.contact_damping = std::max(0.0, contact_damping);
  }
  return o;
}

void check_time_step(double dt,
                     double stable,
                     const StructureOptions& options,
                     double contact_stiffness,
                     double contact_damping) {
  if (dt > 0.0 && dt <= stable)
    return;
  std::ostringstream msg;
  msg << "liner time step " << dt << " s is not in (0, " << stable << "] s: the stable step is "
      << stable << " s (Structure/Time step safety = " << options.time_step_safety
      << " x the critical step of central differences for this mesh, rubber"
      << (contact_stiffness > 0 || contact_damping > 0 ? ", damping and contact spring and dashpot"
                                                       : " and damping")
      << ")";
  throw TimeStepError(msg.str(), stable);
}

TimeStepError interior_time_step_error(double dt, double stable) {
  return TimeStepError("liner time step " + std::to_string(dt) +
                           " s is above what the cells inside the liner (or its Rayleigh alpha) "
                           "allow with any contact-surface mass",
                       stable);
}

SurfaceMassDeficit surface_mass_deficit(std::size_t node_count,
                                        double dt_bare,
                                        const std::function<ScaledNode(std::size_t)>& node) {
  SurfaceMassDeficit out;
  for (std::size_t n = 0; n < node_count; ++n) {
    const ScaledNode s = node(n);
    if (!(s.mass > 0.0))
      continue;
    if (!s.on_contact_surface) {
      // Only the contact surface gets mass: a node inside must be stable at dt as it is.
      out.interior_unstable =
          out.interior_unstable || central_difference_critical_step(s.oscillator, s.mass) < dt_bare;
      continue;
    }
    const double stable_mass = central_difference_stable_mass(s.oscillator, dt_bare) * (1 + 1e-12);
    if (!std::isfinite(stable_mass)) {
      out.interior_unstable = true;
    } else if (s.mass < stable_mass) {
      out.deficit += stable_mass - s.mass;
      out.raise.emplace_back(n, stable_mass);
    }
  }
  return out;
}

EnergyReport energies_at_step(const EnergyReport& work,
                              const double last_power[4],
                              double back,
                              double strain,
                              double strain_at_reset,
                              double kinetic) {
  EnergyReport e = work;
  e.external_work -= back * last_power[0];
  e.damping_dissipation -= back * last_power[1];
  e.body_force_work -= back * last_power[2];
  const double internal_work = work.strain - back * last_power[3];
  e.strain = strain;
  e.kinetic = kinetic;
  e.damping_dissipation += internal_work - (strain - strain_at_reset);
  return e;
}

InvertedElementError inverted_cell_error(const Vector3& where,
                                         int q,
                                         double t,
                                         unsigned long long step) {
  std::ostringstream msg;
  msg << "liner: the deformation inverts the rubber (det F <= 0) ";
  if (q >= 0)
    msg << "at Gauss point " << q << " of";
  else
    msg << "in";
  msg << " the cell centred at (" << where[0] << ", " << where[1] << ", " << where[2]
      << ") m (reference position), time " << t << " s, step " << step
      << "; the load or the time step (Structure/Time step safety) is too large for this mesh";
  return InvertedElementError(msg.str(), where);
}

}  // namespace tumbler::structure
