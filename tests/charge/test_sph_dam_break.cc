// The SPH dam break against Martin and Moyce's measured surge front.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sph_test_support.h"

namespace tumbler::charge {
namespace {

// Martin and Moyce (1952), Phil. Trans. R. Soc. Lond. A 244, 312-324: a water column of width a
// and height 2a (n^2 = 2) released against the tank's end wall; the surge front Z = x / a from
// that wall against T = t sqrt(2 g / a). The pairs are the paper's tables as tabulated in the
// open validation data of CFD and SPH codes (the Ocellaris and PySPH dam-break scripts, whose
// digitisations of the paper's figure agree with them within |dZ| = 0.1); those with T <= 2.5.
const double measured_T[] = {0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32};
const double measured_Z[] = {1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78};

TEST(SphDamBreak, SurgeFrontFollowsMartinAndMoyce) {
  const double a = 0.05715, dp = a / 12, g = 9.81;
  SphFluidSetup s;
  s.particle_spacing = dp;
  s.artificial_viscosity = 0.02;
  s.max_flow_speed = 2 * std::sqrt(2 * g * a);  // Ritter's front speed for the column's height
  const double length = 5 * a, depth = 9 * dp;  // a slab periodic across, three supports thick
  s.domain_min = Vec3{real(-4 * dp), real(-4 * dp), 0};
  s.domain_max = Vec3{real(length + 4 * dp), real(2.5 * a), real(depth)};
  s.periodic[2] = true;
  const real l = real(length), d = real(depth), top = real(2.5 * a);
  test::add_sph_quad(s, Vec3{0, 0, 0}, Vec3{0, 0, d}, Vec3{l, 0, d}, Vec3{l, 0, 0});      // floor
  test::add_sph_quad(s, Vec3{0, 0, 0}, Vec3{0, top, 0}, Vec3{0, top, d}, Vec3{0, 0, d});  // x = 0
  test::add_sph_quad(s, Vec3{l, 0, 0}, Vec3{l, 0, d}, Vec3{l, top, d}, Vec3{l, top, 0});  // x = 5a
  s.position = sph_fill_box(Vec3{0, 0, 0}, Vec3{real(a), real(2 * a), d}, dp);
  sph_hydrostatic_column(s, Vec3{0, real(2 * a), 0});
  const auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  const double time_scale = std::sqrt(a / (2 * g)), dt = fluid->time_step().chosen;
  std::vector<double> z(std::size(measured_T));
  for (std::size_t k = 0; k < std::size(measured_T); ++k) {
    fluid->advance(int(std::lround((measured_T[k] * time_scale - fluid->time()) / dt)));
    const SphSnapshot snap = fluid->snapshot();
    double front = 0;
    for (const Vec3& x : snap.position)
      front = std::max(front, double(x.x) + dp / 2);
    z[k] = front / a;
    // The front within 0.2 a of the measured one: it is resolved to dp / a = 0.08, and the
    // experiment's release (a gate pulled up) lags a release at once; models of the case lead it.
    EXPECT_NEAR(z[k], measured_Z[k], 0.2) << "T = " << fluid->time() / time_scale;
  }
  // The front's speed once released (T = 1.19 to 2.32), which the release's lag leaves alone,
  // within 10% of the measured one.
  const std::size_t first = 2, last = std::size(measured_T) - 1;
  const double measured_speed =
      (measured_Z[last] - measured_Z[first]) / (measured_T[last] - measured_T[first]);
  const double speed = (z[last] - z[first]) / (measured_T[last] - measured_T[first]);
  EXPECT_NEAR(speed, measured_speed, 0.1 * measured_speed);
}

}  // namespace
}  // namespace tumbler::charge
