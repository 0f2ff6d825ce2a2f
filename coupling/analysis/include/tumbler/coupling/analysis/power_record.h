#pragma once
/// @file power_record.h
/// The mill's torque and power as the run samples them, and the mean power per revolution at
/// full speed. Power P = -T omega, with T the torque of every wall contact force about the axis
/// (the charge's reaction on the shell); full-length figures scale the slice by Full length /
/// Length.

#include <vector>

namespace tumbler::coupling::analysis {

class PowerRecord {
 public:
  /// `scale_to_full_length`: Mill/Full length over Mill/Length.
  explicit PowerRecord(double scale_to_full_length) : scale_(scale_to_full_length) {}

  /// One sample: the mean wall torque T [N m] since the last sample, at shell angular velocity
  /// omega and shell angle `revolutions` [1] at `time` [s]. Returns the slice's P [W].
  double add(double time, double revolutions, double torque, double omega);
  /// Adds a sample's energy, power P [W] (slice) over `steps` charge steps of dt [s], to the
  /// revolution at full speed now under way.
  void add_to_revolution(double power, long long steps, double dt);
  /// Closes the revolution under way (its mean full-length power is recorded).
  void close_revolution();
  /// Time at full speed in the revolution under way [s].
  double revolution_time() const { return revolution_time_; }

  /// The mean full-length power from the 2nd revolution at full speed on (or of every sample at
  /// full speed if fewer than two revolutions were completed); full speed began at `ramp_end`
  /// [s], at shell angle `angle_at_ramp_end` [rad].
  double mean_full_length_power(double ramp_end, double angle_at_ramp_end) const;

  const std::vector<double>& time() const { return time_; }
  const std::vector<double>& revolutions() const { return revolutions_; }
  const std::vector<double>& torque() const { return torque_; }
  const std::vector<double>& power() const { return power_; }
  const std::vector<double>& power_full_length() const { return power_full_; }
  const std::vector<double>& revolution_mean() const { return revolution_mean_; }

  /// Shows a checkpoint's archive every member of the state (state_archive.h), for writing and
  /// reading alike.
  template <class Archive>
  void archive(Archive& a) {
    a.numbers("time", time_);
    a.numbers("revolutions", revolutions_);
    a.numbers("torque", torque_);
    a.numbers("power", power_);
    a.numbers("power_full", power_full_);
    a.numbers("revolution_mean", revolution_mean_);
    a.number("revolution_energy", revolution_energy_);
    a.number("revolution_time", revolution_time_);
  }

 private:
  double scale_;
  std::vector<double> time_, revolutions_, torque_, power_, power_full_, revolution_mean_;
  double revolution_energy_ = 0, revolution_time_ = 0;
};

}  // namespace tumbler::coupling::analysis
