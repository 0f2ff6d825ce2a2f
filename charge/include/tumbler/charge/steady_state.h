#pragma once
/// @file steady_state.h
/// When a turning charge is in steady state: the test a benchmark passes before it may report a
/// rate, since a charge still falling or still lifting has fewer contacts per particle and costs
/// less per step than the mill a user runs.

#include <algorithm>
#include <cmath>
#include <deque>

namespace tumbler::charge {

/// Steady means: over the last `windows` sampling windows (each one lifter pitch of rotation, so
/// that the lifters' passing does not read as a change), the windows' mean torques lie within
/// `torque_spread` of their mean and the windows' mean contacts per particle within
/// `contact_spread` of theirs, both as (largest - smallest) / |mean|.
struct SteadyCriterion {
  int windows = 4;
  double torque_spread = 0.06;
  /// The coordination of a turning charge breathes by about +-7% over half a revolution in
  /// steady state (the pilot slice), while a falling or still-lifting charge changes by 50% or
  /// more between windows.
  double contact_spread = 0.15;
};

class SteadyStateMonitor {
 public:
  explicit SteadyStateMonitor(SteadyCriterion c = {}) : criterion_(c) {}

  /// One window's mean torque [N m] and mean contacts per particle.
  void add(double torque, double contacts_per_particle) {
    torque_.push_back(torque);
    contacts_.push_back(contacts_per_particle);
    if (int(torque_.size()) > criterion_.windows) {
      torque_.pop_front();
      contacts_.pop_front();
    }
  }
  bool full() const { return int(torque_.size()) == criterion_.windows; }
  bool steady() const {
    return full() && torque_spread() <= criterion_.torque_spread &&
           contact_spread() <= criterion_.contact_spread;
  }
  /// (largest - smallest) / |mean| of the windows held (infinite while fewer than `windows`, or
  /// for a mean of zero).
  double torque_spread() const { return spread(torque_); }
  double contact_spread() const { return spread(contacts_); }
  double mean_torque() const { return mean(torque_); }
  double mean_contacts_per_particle() const { return mean(contacts_); }
  const SteadyCriterion& criterion() const { return criterion_; }

 private:
  static double mean(const std::deque<double>& v) {
    double s = 0;
    for (double x : v)
      s += x;
    return v.empty() ? 0.0 : s / double(v.size());
  }
  double spread(const std::deque<double>& v) const {
    const double m = std::abs(mean(v));
    if (!full() || !(m > 0))
      return INFINITY;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return (*hi - *lo) / m;
  }

  SteadyCriterion criterion_;
  std::deque<double> torque_, contacts_;
};

}  // namespace tumbler::charge
