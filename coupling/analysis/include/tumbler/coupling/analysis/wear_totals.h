#pragma once
/// @file wear_totals.h
/// The wear of the liner's contact surface summed over a run at full speed: every measure of
/// charge::wall_wear_fields per triangle, with the triangles' place on the profile
/// (liner_wear_map.h) and the case's wear coefficients.

#include <cstddef>
#include <vector>

#include "tumbler/charge/charge_solver.h"
#include "tumbler/coupling/analysis/liner_wear_map.h"
#include "tumbler/coupling/case/coupling_case.h"

namespace tumbler::coupling::analysis {

class WearTotals {
 public:
  WearTotals(SurfaceTriangleMap triangles, const cases::WearOptions& options);

  /// Adds the charge's wear since its last report (entries beyond the liner's triangles, on end
  /// walls or STL walls, are not the liner's and are left out).
  void add(const charge::WallWear& wear);
  /// The run reached full speed: the totals start afresh.
  void restart();

  const charge::WallWear& totals() const { return totals_; }
  const SurfaceTriangleMap& triangles() const { return triangles_; }
  const cases::WearOptions& options() const { return options_; }
  std::size_t triangle_count() const { return triangles_.area.size(); }

  /// Archard's worn volume of triangle t so far: k/H x sliding load [m^3].
  double archard_volume(std::size_t t) const;
  /// The contact-steps with a ball's centre behind a liner face, summed over the surface.
  double behind_face_contact_steps() const;

  /// Shows a checkpoint's archive every member of the state (state_archive.h), for writing and
  /// reading alike.
  template <class Archive>
  void archive(Archive& a) {
    for (const charge::WallWearField& f : charge::wall_wear_fields)
      a.numbers(f.name, totals_.*f.member);
  }

 private:
  SurfaceTriangleMap triangles_;
  cases::WearOptions options_;
  charge::WallWear totals_;
};

}  // namespace tumbler::coupling::analysis
