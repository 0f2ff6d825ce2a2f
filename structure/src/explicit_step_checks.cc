// The explicit step's shared checks and messages (explicit_step_checks.h).

#include "tumbler/structure/explicit_step_checks.h"

#include <algorithm>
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
