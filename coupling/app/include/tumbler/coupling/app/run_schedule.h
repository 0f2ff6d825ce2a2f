#pragma once
/// @file run_schedule.h
/// When things happen in a mill run, counted in charge steps: the shell's ramp (at rest for the
/// settling time, a linear spin-up, then full speed for the revolutions asked for), the exchange
/// quantum (the charge steps of one structure step; 1 for a rigid liner), the power and sensor
/// samples, and the cadences of the charge field and of the ParaView frames (every so many
/// power samples). Every event falls on a whole exchange.

#include "tumbler/coupling/case/case_parameters.h"

namespace tumbler::coupling::app {

class RunSchedule {
 public:
  /// `time_step`: the charge's step [s]; `omega`: full speed [rad/s]; `quantum`: charge steps
  /// per exchange; `sensors`: whether the run samples lifter sensors.
  RunSchedule(
      const cases::Case& c, double time_step, double omega, long long quantum, bool sensors);

  struct ShellSpeed {
    double omega = 0, omega_dot = 0;  ///< [rad/s], [rad/s^2]
  };
  /// The shell's angular velocity and acceleration for the step that starts at time t.
  ShellSpeed shell_speed(double t) const;

  double ramp_end() const { return ramp_end_; }  ///< full speed from here on [s]
  long long total_steps() const { return total_steps_; }
  long long quantum() const { return quantum_; }
  long long power_sample_steps() const { return power_steps_; }
  long long sensor_sample_steps() const { return sensor_steps_; }  ///< 0 without sensors
  /// The shell sensors' cadence (Shell/Sample rate), 0 without them.
  long long shell_sample_steps() const { return shell_steps_; }
  /// Whether power sample number `sample` (1, 2, ...) also samples the charge field, or writes a frame.
  bool field_sample(long long sample) const { return sample % field_every_ == 0; }
  bool frame_sample(long long sample) const {
    return frame_every_ > 0 && sample % frame_every_ == 0;
  }

 private:
  double dt_, omega_, ramp_start_, ramp_end_, spin_up_;
  long long quantum_, total_steps_, power_steps_, sensor_steps_, shell_steps_;
  int field_every_, frame_every_;
};

}  // namespace tumbler::coupling::app
