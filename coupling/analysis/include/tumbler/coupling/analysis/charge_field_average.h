#pragma once
/// @file charge_field_average.h
/// Time- and axially-averaged volume fraction and velocity of a phase on a polar grid (inertial
/// frame): of the charge (the balls' solid fraction), or of the pulp (its SPH particles' volumes);
/// the toe and shoulder angles read off it.
///
/// Angles are in the sensor convention (meshes/angle_convention.h): 0 at the
/// 9 o'clock position, growing with the mill's (counterclockwise) rotation, so 6 o'clock
/// is 90 and 3 o'clock is 180.

#include <vector>

#include "tumbler/charge/charge_solver.h"

namespace tumbler::coupling::analysis {

class ChargeFieldAverage {
 public:
  /// Grid of `radial_bins` rings on [0, outer_radius] and `angular_bins` sectors; `length` is
  /// the simulated length over which the field is averaged axially.
  ChargeFieldAverage(double outer_radius, double length, int radial_bins, int angular_bins);

  /// Adds one sample: each particle's volume goes to the cell of its centre.
  void add(const charge::ParticleSnapshot& p);
  /// Adds one sample of points of one volume each [m^3] (the pulp's particles).
  void add(const std::vector<charge::Vec3>& position,
           const std::vector<charge::Vec3>& velocity,
           double volume_each);

  int samples() const { return samples_; }
  const std::vector<double>& radius_edges() const { return r_edges_; }
  const std::vector<double>& angle_edges_deg() const { return a_edges_; }
  /// [radial][angular], row major: the phase's volume over the cell's.
  std::vector<double> solid_fraction() const;
  /// The area of ring i's cells [m^2] (one sector).
  double cell_area(int ring) const;
  std::vector<double> radial_velocity() const;
  std::vector<double> tangential_velocity() const;

  struct ToeShoulder {
    double toe_deg, shoulder_deg;
    bool found;
  };
  /// Reads the toe and shoulder off the angular profile of the solid fraction in the ring
  /// [r_inner, r_outer] (a band just inside the lifter tips): the charge is the arc around
  /// the profile's maximum where the solid fraction exceeds half of it; the toe is the
  /// arc's start and the shoulder its end, both interpolated between sectors.
  ToeShoulder toe_and_shoulder(double r_inner, double r_outer) const;

  /// Shows a checkpoint's archive every member of the state (state_archive.h), for writing and
  /// reading alike.
  template <class Archive>
  void archive(Archive& a) {
    a.integer("samples", samples_);
    a.numbers("volume", volume_);
    a.numbers("vr", vr_);
    a.numbers("vt", vt_);
  }

 private:
  void add_point(double x, double y, charge::Vec3 u, double volume);

  double outer_, length_;
  int nr_, na_, samples_ = 0;
  std::vector<double> r_edges_, a_edges_, volume_, vr_, vt_;
};

}  // namespace tumbler::coupling::analysis
