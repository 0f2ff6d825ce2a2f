#include "tumbler/coupling/analysis/power_record.h"

#include "tumbler/meshes/angle_convention.h"

namespace tumbler::coupling::analysis {

double PowerRecord::add(double time, double revolutions, double torque, double omega) {
  const double P = -torque * omega;
  time_.push_back(time);
  revolutions_.push_back(revolutions);
  torque_.push_back(torque);
  power_.push_back(P);
  power_full_.push_back(P * scale_);
  return P;
}

void PowerRecord::add_to_revolution(double power, long long steps, double dt) {
  revolution_energy_ += power * scale_ * steps * dt;
  revolution_time_ += steps * dt;
}

void PowerRecord::close_revolution() {
  revolution_mean_.push_back(revolution_energy_ / revolution_time_);
  revolution_energy_ = revolution_time_ = 0;
}

double PowerRecord::mean_full_length_power(double ramp_end, double angle_at_ramp_end) const {
  double sum = 0, weight = 0;
  for (std::size_t k = 0; k < time_.size(); ++k) {
    if (time_[k] <= ramp_end)
      continue;
    const double rev = (revolutions_[k] * 2 * meshes::kPi - angle_at_ramp_end) / (2 * meshes::kPi);
    if (revolution_mean_.size() >= 2 && rev < 1.0)
      continue;
    sum += power_full_[k];
    weight += 1;
  }
  return weight > 0 ? sum / weight : 0;
}

}  // namespace tumbler::coupling::analysis
