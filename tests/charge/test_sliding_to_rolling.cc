// A solid sphere launched sliding without spin on a flat wall (made of many triangles)
// with Coulomb friction mu: the contact point's slip v + omega_z R decays at (7/2) mu g,
// so rolling starts at t = 2 v0 / (7 mu g) with v = (5/7) v0 (closed_forms.md). Checked
// within 1% for both contact laws.

#include <gtest/gtest.h>

#include <cmath>

#include "charge_test_support.h"

namespace tumbler::charge::test {
namespace {

class SlidingToRolling : public ::testing::TestWithParam<NormalContactModel> {};

TEST_P(SlidingToRolling, RollsAtFiveSeventhsOfTheStartSpeed) {
  const double radius = 0.01, v0 = 1.0, mu = 0.3, g = 9.81;
  ChargeSetup s = two_material_setup(GetParam(), 0.5, mu, 1e8, 2e5);
  s.gravity = Vec3{0, real(-g), 0};
  s.time_step = 2e-6;
  s.skin = 0.002;
  s.domain_min = Vec3{real(-0.1), real(-0.1), real(-0.1)};
  s.domain_max = Vec3{real(0.4), real(0.1), real(0.1)};
  add_flat_wall(s, 0.0, -0.05, 0.35, -0.05, 0.05, 16);
  // Start at the static overlap so that the normal force is mg from the first step.
  const double m = sphere_mass(radius);
  double overlap;
  if (GetParam() == NormalContactModel::hertz_mindlin) {
    const double k = 4.0 / 3.0 * s.pair[1].effective_youngs_modulus * std::sqrt(radius);
    overlap = std::pow(m * g / k, 2.0 / 3.0);
  } else {
    overlap = m * g / 2e5;
  }
  add_particle(s, Vec3{0, real(radius - overlap), real(0.003)}, Vec3{real(v0), 0, 0}, real(radius));
  auto solver = make_charge_solver(s, Backend::cpu);

  const double t_roll = 2 * v0 / (7 * mu * g);
  double t_found = -1;
  for (int step = 0; step < 100000 && t_found < 0; ++step) {
    solver->advance(1);
    const ParticleSnapshot p = solver->snapshot();
    const double slip = p.velocity_now[0].x + p.spin_now[0].z * radius;
    if (slip < 1e-4 * v0) t_found = solver->time();
  }
  ASSERT_GT(t_found, 0) << "the sphere never stopped sliding";
  EXPECT_NEAR(t_found / t_roll, 1.0, 0.01);
  solver->advance(int(0.05 / s.time_step));
  const ParticleSnapshot p = solver->snapshot();
  EXPECT_NEAR(p.velocity_now[0].x / (5.0 / 7.0 * v0), 1.0, 0.01);
  EXPECT_NEAR(-p.spin_now[0].z * radius / (5.0 / 7.0 * v0), 1.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(BothLaws, SlidingToRolling,
                         ::testing::Values(NormalContactModel::hertz_mindlin,
                                           NormalContactModel::linear_spring_dashpot),
                         [](const auto& info) {
                           return info.param == NormalContactModel::hertz_mindlin ? "hertz" : "linear";
                         });

}  // namespace
}  // namespace tumbler::charge::test
