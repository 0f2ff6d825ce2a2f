#include "tumbler/coupling/analysis/charge_containment.h"

#include <fmt/core.h>

#include <cmath>

namespace tumbler::coupling::analysis {

ChargeContainment charge_containment(double liner_radius,
                                     double largest_radius,
                                     bool periodic_z,
                                     double length) {
  ChargeContainment r;
  r.radius = liner_radius + largest_radius;
  r.periodic_z = periodic_z;
  r.z_min = -largest_radius;
  r.z_max = length + largest_radius;
  return r;
}

namespace {
double axis_distance(const charge::Vec3& x) {
  return std::hypot(double(x.x), double(x.y));
}
bool outside(const charge::Vec3& x, const ChargeContainment& r) {
  // Written so that a NaN position counts as outside.
  if (!(axis_distance(x) <= r.radius))
    return true;
  return !r.periodic_z && !(double(x.z) >= r.z_min && double(x.z) <= r.z_max);
}
}  // namespace

long long first_particle_outside(const charge::ParticleSnapshot& p,
                                 const ChargeContainment& region) {
  for (std::size_t i = 0; i < p.position.size(); ++i)
    if (outside(p.position[i], region))
      return (long long)i;
  return -1;
}

std::string lost_particle_message(const charge::ParticleSnapshot& p,
                                  long long index,
                                  const ChargeContainment& region,
                                  double t) {
  const auto i = std::size_t(index);
  const charge::Vec3 x = p.position[i];
  const charge::Vec3 v = i < p.velocity_now.size() ? p.velocity_now[i] : charge::Vec3{0, 0, 0};
  long long count = 0;
  for (std::size_t k = 0; k < p.position.size(); ++k)
    if (outside(p.position[k], region))
      ++count;
  return fmt::format(
      "particle {} (diameter {:.4g} mm) has left the mill at t = {:.4f} s: its centre is at "
      "({:.4g}, {:.4g}, "
      "{:.4g}) m, {:.4g} m from the axis, beyond the liner's contact surface by more than the "
      "largest radius "
      "(limit {:.4g} m{}), moving at {:.3g} m/s; {} particle(s) are outside. It went through the "
      "liner "
      "(the walls are two-sided), so the run stops: its results would not be the case's. Overlaps "
      "near a "
      "particle's radius let that happen: a larger Young's modulus of the charge or the liner "
      "(Charge/.../"
      "Young's modulus, Liner/Young's modulus), or a shorter Charge/Time step, keeps them smaller",
      index, 2e3 * double(p.radius[i]), t, double(x.x), double(x.y), double(x.z), axis_distance(x),
      region.radius,
      region.periodic_z ? "" : fmt::format(", z in [{:.4g}, {:.4g}] m", region.z_min, region.z_max),
      std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z), count);
}

}  // namespace tumbler::coupling::analysis
