#include "tumbler/coupling/app/run_schedule.h"

#include <algorithm>
#include <cmath>

#include "tumbler/meshes/angle_convention.h"

namespace tumbler::coupling::app {

RunSchedule::RunSchedule(
    const cases::Case& c, double dt, double omega, long long quantum, bool sensors)
    : dt_(dt),
      omega_(omega),
      ramp_start_(c.mill.settling_time),
      ramp_end_(c.mill.settling_time + c.mill.spin_up_time),
      spin_up_(c.mill.spin_up_time),
      quantum_(quantum) {
  using meshes::kPi;
  // The angle turned during the ramp is omega * spin_up / 2; the run ends at ramp_end plus the
  // revolutions at full speed.
  const double end_angle_after_ramp = c.mill.revolutions * 2 * kPi;
  const double t_end = ramp_end_ + (omega > 0 ? end_angle_after_ramp / omega : 0.0);
  auto whole_exchanges = [quantum](double steps) {
    return std::max(quantum, quantum * (long long)std::llround(steps / double(quantum)));
  };
  total_steps_ = quantum * (long long)std::ceil(std::round(t_end / dt) / double(quantum));
  power_steps_ = whole_exchanges(c.run.sample_interval / dt);
  sensor_steps_ =
      sensors
          ? whole_exchanges(c.structure.sample_angle_deg * kPi / 180 / std::max(omega, 1e-12) / dt)
          : 0;
  shell_steps_ = sensors && c.structure.options.shell.model == structure::ShellModel::ring
                     ? whole_exchanges(1.0 / (c.structure.shell_sample_rate * dt))
                     : 0;
  field_every_ = std::max(1, int(std::lround(c.run.field_interval / c.run.sample_interval)));
  frame_every_ = c.run.frame_interval > 0
                     ? std::max(1, int(std::lround(c.run.frame_interval / c.run.sample_interval)))
                     : 0;
}

RunSchedule::ShellSpeed RunSchedule::shell_speed(double t) const {
  ShellSpeed s;
  if (t >= ramp_end_ - 0.5 * dt_) {
    s.omega = omega_;
  } else if (t > ramp_start_) {
    s.omega = omega_ * (t - ramp_start_) / std::max(spin_up_, 1e-12);
    s.omega_dot = omega_ / std::max(spin_up_, 1e-12);
  }
  return s;
}

}  // namespace tumbler::coupling::app
