// A solid sphere launched sliding without spin on a flat wall (made of many triangles)
// with Coulomb friction mu: the contact point's slip v + omega_z R decays at (7/2) mu g,
// so rolling starts at t = 2 v0 / (7 mu g) with v = (5/7) v0 (closed_forms.md). Checked
// within 1% for both contact laws.
// On a plane inclined at tan(theta) = mu (1 + m L^2 / I) (L the lever to the contact point,
// R - delta) gravity speeds the sphere up as fast as friction spins it up, so it slides with
// a constant slip s: the slip stays s, the shear dissipation grows at mu m g cos(theta) s,
// and it is the kinetic plus potential energy lost, all to round-off (the forces are steady,
// for which the leapfrog is exact). Both contact laws.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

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
    if (slip < 1e-4 * v0)
      t_found = solver->time();
  }
  ASSERT_GT(t_found, 0) << "the sphere never stopped sliding";
  EXPECT_NEAR(t_found / t_roll, 1.0, 0.01);
  solver->advance(int(0.05 / s.time_step));
  const ParticleSnapshot p = solver->snapshot();
  EXPECT_NEAR(p.velocity_now[0].x / (5.0 / 7.0 * v0), 1.0, 0.01);
  EXPECT_NEAR(-p.spin_now[0].z * radius / (5.0 / 7.0 * v0), 1.0, 0.01);
}

double total(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0);
}

TEST_P(SlidingToRolling, ConstantSlipOnAnInclineDissipatesMuMgCosThetaS) {
  const double radius = 0.01, mu = 0.1, g = 9.81, slip = 0.5;
  ChargeSetup s = two_material_setup(GetParam(), 0.5, mu, 1e8, 2e5);
  const double m = sphere_mass(radius), inertia = 0.4 * m * radius * radius;
  // The incline and the static overlap under m g cos(theta) depend on each other.
  double theta = std::atan(3.5 * mu), overlap = 0;
  for (int it = 0; it < 50; ++it) {
    const double fn = m * g * std::cos(theta);
    if (GetParam() == NormalContactModel::hertz_mindlin) {
      const double k = 4.0 / 3.0 * s.pair[1].effective_youngs_modulus * std::sqrt(radius);
      overlap = std::pow(fn / k, 2.0 / 3.0);
    } else {
      overlap = fn / 2e5;
    }
    const double lever = radius - overlap;
    theta = std::atan(mu * (1 + m * lever * lever / inertia));
  }
  const double lever = radius - overlap;
  // The wall stays y = 0; gravity is tilted instead.
  s.gravity = Vec3{real(g * std::sin(theta)), real(-g * std::cos(theta)), 0};
  s.time_step = 4e-6;
  s.skin = 0.002;
  s.record_wall_wear = true;
  s.domain_min = Vec3{real(-0.1), real(-0.1), real(-0.1)};
  s.domain_max = Vec3{real(0.4), real(0.1), real(0.1)};
  add_flat_wall(s, 0.0, -0.05, 0.35, -0.05, 0.05, 16);  // it slides over edges too
  add_particle(s, Vec3{0, real(radius - overlap), real(0.003)}, Vec3{real(slip), 0, 0},
               real(radius));
  auto solver = make_charge_solver(s, Backend::cpu);
  auto state = [&](double& slip_now, double& energy) {
    const ParticleSnapshot p = solver->snapshot();
    slip_now = p.velocity[0].x + p.spin[0].z * lever;
    energy = 0.5 * m * norm2(p.velocity_now[0]) + 0.5 * inertia * norm2(p.spin_now[0]) -
             m * dot(s.gravity, p.position[0]);
  };
  // The tangential spring loads through its dashpot (c_t / k_t ~ 0.5 ms): let it settle.
  solver->advance(int(0.01 / s.time_step));
  solver->take_wall_wear();
  double slip1, e1, slip2, e2;
  state(slip1, e1);
  const double t1 = solver->time();
  solver->advance(int(0.03 / s.time_step));
  state(slip2, e2);
  const double t2 = solver->time();
  const WallWear w = solver->take_wall_wear();
  const double dissipated = total(w.normal_dissipation) + total(w.shear_dissipation);
  EXPECT_NEAR(slip1 / slip, 1.0, 1e-9);
  EXPECT_NEAR(slip2 / slip, 1.0, 1e-9);
  EXPECT_NEAR(dissipated / (mu * m * g * std::cos(theta) * slip * (t2 - t1)), 1.0, 1e-9);
  EXPECT_NEAR((e1 - e2) / dissipated, 1.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(BothLaws,
                         SlidingToRolling,
                         ::testing::Values(NormalContactModel::hertz_mindlin,
                                           NormalContactModel::linear_spring_dashpot),
                         [](const auto& info) {
                           return info.param == NormalContactModel::hertz_mindlin ? "hertz"
                                                                                  : "linear";
                         });

}  // namespace
}  // namespace tumbler::charge::test

// Rolling resistance against a turning wall acts on the spin relative to the wall, and the
// shell takes the rolling couple's reaction.
namespace tumbler::charge::test {
namespace {

/// A ball pressed onto a flat wall 0.2 m below the mill axis, no gravity, moving with the shell
/// at omega: the wall's push is its centripetal force. With `spinning` it also spins at omega
/// (rigid co-rotation); without, it slips on the wall.
ChargeSetup ball_on_turning_wall(double omega, bool spinning) {
  const double radius = 0.01, depth = 0.2;
  ChargeSetup s = two_material_setup(NormalContactModel::hertz_mindlin, 0.5, 0.5, 1e8, 1e5, 0.1,
                                     RollingResistanceModel::elastic_plastic);
  s.gravity = Vec3{0, 0, 0};
  s.time_step = 2e-6;
  s.skin = 0.002;
  s.domain_min = Vec3{real(-0.3), real(-0.3), real(-0.1)};
  s.domain_max = Vec3{real(0.3), real(0.3), real(0.1)};
  add_flat_wall(s, -depth, -0.15, 0.15, -0.05, 0.05, 12);
  const double m = sphere_mass(radius);
  const double K = 4.0 / 3.0 * s.pair[1].effective_youngs_modulus * std::sqrt(radius);
  // Solve K delta^1.5 = m omega^2 (depth - radius + delta) by fixed point.
  double delta = 0;
  for (int i = 0; i < 50; ++i)
    delta = std::pow(m * omega * omega * (depth - radius + delta) / K, 2.0 / 3.0);
  const double rc = depth - radius + delta;
  const Vec3 v{real(omega * rc), 0, 0};
  const Vec3 spin = spinning ? Vec3{0, 0, real(omega)} : Vec3{0, 0, 0};
  add_particle(s, Vec3{0, real(-rc), 0}, v, real(radius), 7800, spin);
  return s;
}

TEST(RollingOnATurningWall, ABallTurningWithTheShellFeelsNoRollingTorque) {
  const double omega = 10.0;
  auto solver = make_charge_solver(ball_on_turning_wall(omega, true), Backend::cpu);
  solver->set_shell_omega(omega);
  solver->advance(20000);  // 0.04 s, 0.4 rad
  const ParticleSnapshot p = solver->snapshot();
  // Had the law taken the ball's own spin as the relative one, the rolling couple
  // (mu_r R F_n) would have slowed the spin by about 20 rad/s over the run.
  // (The leapfrog's orbit is not exactly the wall's circle: a slip of 4e-5 omega remains.)
  EXPECT_NEAR(p.spin[0].z, omega, 1e-4 * omega);
  EXPECT_NEAR(std::hypot(double(p.position[0].x), double(p.position[0].y)), 0.2 - 0.01, 1e-4);
}

TEST(RollingOnATurningWall, TheShellTakesTheReactionOfEveryTorqueOnTheBall) {
  // A ball moving with the shell but not spinning: friction and the rolling couple spin it up.
  // What the ball gains in angular momentum about the axis the shell's drive supplies: the
  // wall torque integrated over the run is minus the ball's change of L_z.
  const double omega = 10.0;
  const ChargeSetup s = ball_on_turning_wall(omega, false);
  auto solver = make_charge_solver(s, Backend::cpu);
  solver->set_shell_omega(omega);
  const double m = sphere_mass(0.01), inertia = 0.4 * m * 0.01 * 0.01;
  auto angular_momentum = [&](const ParticleSnapshot& p) {
    return m * (double(p.position[0].x) * p.velocity[0].y -
                double(p.position[0].y) * p.velocity[0].x) +
           inertia * p.spin[0].z;
  };
  const double L0 = angular_momentum(solver->snapshot());
  double wall_impulse = 0;
  const int chunks = 100, steps = 100;
  for (int c = 0; c < chunks; ++c) {
    solver->advance(steps);
    wall_impulse += solver->take_mean_wall_torque() * steps * s.time_step;
  }
  const ParticleSnapshot p = solver->snapshot();
  const double gained = angular_momentum(p) - L0;
  ASSERT_GT(std::abs(p.spin[0].z), 1.0);  // the wall did spin it up
  // Leapfrog: the last step's torque is in the wall's sum but not yet in the ball's velocity.
  const double tol = 1e-3 * std::abs(gained);
  EXPECT_NEAR(wall_impulse, -gained, tol);
}

}  // namespace
}  // namespace tumbler::charge::test
