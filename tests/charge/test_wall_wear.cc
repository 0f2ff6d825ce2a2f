// Wear and contact-stress accumulators of the wall triangles (ChargeSetup::record_wall_wear):
//  - a head-on impact on a flat wall of two triangles, gravity off: one impact; its excess
//    and angle-weighted energies in closed form; the normal impulse is the momentum change
//    (to round-off: the leapfrog changes momentum by exactly F dt) and the normal dissipation
//    the kinetic energy lost; nothing tangential;
//  - an impact at the peak angle alpha0 has weight 1;
//  - a frictional oblique bounce: once the contact has ended, the triangles' dissipations are
//    the collision spectrum's; the normal one is the normal kinetic energy lost, the shear one
//    the tangential and rotational kinetic energy lost, to a few parts in a million (the forces
//    booked with the steps' mid-point velocities), less with more steps;
//  - a ball sliding into rolling over a wall of many triangles: one impact however many edges
//    it glides over; the normal impulse is its weight times the time; the kinetic energy lost
//    is the dissipation recorded, to round-off;
//    Archard's integral is m v0^2 / (7 mu) (the slip decays linearly under the Coulomb force
//    mu m g);
//  - off, the take is empty; a take zeroes the accumulators;
//  - the CPU and CUDA backends agree on every total.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>
#include <random>

#include "charge_test_support.h"
#include "tumbler/charge/step_view.h"

namespace tumbler::charge::test {
namespace {

// The wear measures as the one list of them defines them (charge_solver.h).
static_assert(std::size(wall_wear_fields) == std::size_t(wall_wear_quantity_count));

double total(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0);
}

/// The ductile-erosion weight of WallWear, for an angle in degrees.
double angle_weight(double alpha_deg, double alpha0_deg) {
  const double x = alpha_deg / alpha0_deg;
  return x * std::exp(1 - x);
}

const double radius = 0.01;

/// One ball about to hit the wall y = 0 (two triangles) at `speed`, `angle_deg` to its plane,
/// gravity off; `steps` steps per contact.
ChargeSetup impact_case(double speed, double angle_deg, double friction, int steps = 2000) {
  ChargeSetup s = two_material_setup(NormalContactModel::hertz_mindlin, 0.5, friction);
  s.gravity = Vec3{0, 0, 0};
  s.skin = 0.002;
  s.record_wall_wear = true;
  s.domain_min = Vec3{real(-0.1), real(-0.1), real(-0.1)};
  s.domain_max = Vec3{real(0.1), real(0.1), real(0.1)};
  add_flat_wall(s, 0.0, -0.1, 0.1, -0.1, 0.1, 1);
  const double a = angle_deg * M_PI / 180;
  // Off the square's diagonal, so the whole impact is on one triangle's face.
  add_particle(s, Vec3{real(-0.03), real(radius + 0.0002), real(0.02)},
               Vec3{real(speed * std::cos(a)), real(-speed * std::sin(a)), 0}, real(radius));
  s.time_step =
      contact_time(s.model, s.pair[1], radius, sphere_mass(radius), speed * std::sin(a)) / steps;
  return s;
}

/// Runs an impact case until the ball has left the wall (two contact times after it reached it).
std::unique_ptr<ChargeSolver> run_impact(const ChargeSetup& s,
                                         double normal_speed,
                                         int steps = 2000) {
  auto solver = make_charge_solver(s, Backend::cpu);
  solver->advance(int((0.0002 / normal_speed) / s.time_step) + 2 * steps);
  return solver;
}

double kinetic_energy(const ParticleSnapshot& p, int i) {
  const double inertia = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
  return 0.5 * p.mass[i] * norm2(p.velocity_now[i]) + 0.5 * inertia * norm2(p.spin_now[i]);
}

TEST(WallWear, HeadOnImpactMatchesItsClosedForms) {
  const double v = 1.0;
  const ChargeSetup s = impact_case(v, 90, 0.5);
  auto solver = run_impact(s, v);
  const ParticleSnapshot p = solver->snapshot();
  const double m = p.mass[0], rebound = p.velocity_now[0].y;
  ASSERT_GT(rebound, 0) << "the ball did not rebound";
  ASSERT_GT(p.position[0].y, radius) << "the ball is still in contact";
  const WallWear w = solver->take_wall_wear();
  for (const WallWearField& f : wall_wear_fields)
    ASSERT_EQ((w.*f.member).size(), 2u);

  EXPECT_EQ(total(w.impact_count), 1.0);
  EXPECT_EQ(*std::max_element(w.impact_count.begin(), w.impact_count.end()), 1.0);
  EXPECT_NEAR(total(w.impact_excess_energy), 0.5 * m * (v * v - 0.1 * 0.1), 1e-12 * m);
  EXPECT_NEAR(total(w.impact_angle_energy), 0.5 * m * v * v * angle_weight(90, 22), 1e-12 * m);
  EXPECT_NEAR(total(w.normal_impulse) / (m * (v + rebound)), 1.0, 1e-12);
  // The dashpot's energy is booked with the steps' mid-point velocities: -5.0e-7 (with the
  // half-step ones it was 0.79 / N too much for N steps per contact, 4e-4 here).
  const double lost = 0.5 * m * (v * v - rebound * rebound);
  std::printf("  normal dissipation against the energy lost - 1: %.3e\n",
              total(w.normal_dissipation) / lost - 1);
  EXPECT_NEAR(total(w.normal_dissipation) / lost, 1.0, 2e-5);
  // |F_n . v| integrates to the kinetic energy given up while loading plus that regained.
  EXPECT_NEAR(total(w.normal_work) / (0.5 * m * (v * v + rebound * rebound)), 1.0, 1e-3);
  // A head-on impact without spin has no tangential motion (only round-off of the normal).
  EXPECT_LT(total(w.shear_impulse), 1e-9 * total(w.normal_impulse));
  EXPECT_LT(total(w.shear_work), 1e-9 * lost);
  EXPECT_LT(total(w.shear_dissipation), 1e-9 * lost);
  EXPECT_LT(total(w.sliding_load), 1e-9 * total(w.normal_impulse) * v);
}

TEST(WallWear, ImpactAtThePeakAngleHasUnitWeight) {
  const double v = 1.0, angle = 22;
  const ChargeSetup s = impact_case(v, angle, 0.0);
  auto solver = run_impact(s, v * std::sin(angle * M_PI / 180));
  const double m = solver->snapshot().mass[0];
  const WallWear w = solver->take_wall_wear();
  EXPECT_EQ(total(w.impact_count), 1.0);
  EXPECT_NEAR(total(w.impact_angle_energy), 0.5 * m * v * v, 1e-12 * m);
  const double vn = v * std::sin(angle * M_PI / 180);
  EXPECT_NEAR(total(w.impact_excess_energy), 0.5 * m * (vn * vn - 0.1 * 0.1), 1e-12 * m);
}

/// Relative mismatches of a frictional oblique bounce with `steps` steps per contact: the
/// triangles' shear dissipation against the tangential and rotational kinetic energy lost, and
/// all their dissipation against all the kinetic energy lost.
struct BounceBalance {
  double shear, total;
};

BounceBalance frictional_bounce(int steps, bool check_spectrum) {
  const double v = 1.0, angle = 40;
  const ChargeSetup s = impact_case(v, angle, 0.3, steps);
  const double vn = v * std::sin(angle * M_PI / 180);
  auto solver = run_impact(s, vn, steps);
  const ParticleSnapshot p = solver->snapshot();
  EXPECT_GT(p.position[0].y, radius) << "the ball is still in contact";
  const WallWear w = solver->take_wall_wear();
  const CollisionSpectrum sp = solver->spectrum();
  const int ball_wall = pair_type_index(0, 1, s.material_count);
  double normal = 0, shear = 0;
  for (int b = 0; b < sp.bins; ++b) {
    normal += sp.energy[(ball_wall * 2 + 0) * sp.bins + b];
    shear += sp.energy[(ball_wall * 2 + 1) * sp.bins + b];
  }
  EXPECT_GT(shear, 0) << "the ball did not slip";
  const double dn = total(w.normal_dissipation), ds = total(w.shear_dissipation);
  if (check_spectrum) {
    EXPECT_NEAR(dn, normal, 1e-12 * normal);
    EXPECT_NEAR(ds, shear, 1e-12 * shear);
  }
  // The ball starts and ends free, so its velocities are exact there.
  const double m = p.mass[0], rebound = p.velocity_now[0].y;
  const double lost = 0.5 * m * v * v - kinetic_energy(p, 0);
  const double normal_lost = 0.5 * m * (vn * vn - rebound * rebound);
  EXPECT_NEAR(dn / normal_lost, 1.0, 1e-3);
  return BounceBalance{ds / (lost - normal_lost) - 1, (dn + ds) / lost - 1};
}

TEST(WallWear, FrictionalBounceDissipationIsTheSpectrums) {
  // The forces are booked with the steps' mid-point velocities. Measured with 2000 steps: shear
  // +2.8e-6, all +6.6e-7 (4000 steps: +1.4e-6, +4.1e-7); booked with the half-step velocities
  // they were +1.26e-3 (2.5 / N) and +7.0e-4 (1.4 / N), and before the energy-consistent
  // bookkeeping of the spring the shear one was +0.44 and did not converge.
  const BounceBalance a = frictional_bounce(2000, true);
  const BounceBalance b = frictional_bounce(4000, false);
  std::printf(
      "  shear and all against the energy lost - 1: %.3e, %.3e (2000 steps), %.3e, %.3e "
      "(4000)\n",
      a.shear, a.total, b.shear, b.total);
  EXPECT_LT(std::abs(a.shear), 1e-5);
  EXPECT_LT(std::abs(a.total), 2e-6);
  EXPECT_LT(std::abs(b.shear), std::abs(a.shear));
  EXPECT_LT(std::abs(b.total), std::abs(a.total));
}

TEST(WallWear, SlidingIntoRollingCreditsEveryTriangleItCrosses) {
  const double v0 = 1.0, mu = 0.3, g = 9.81;
  ChargeSetup s = two_material_setup(NormalContactModel::hertz_mindlin, 0.5, mu);
  s.gravity = Vec3{0, real(-g), 0};
  s.time_step = 2e-6;
  s.skin = 0.002;
  s.record_wall_wear = true;
  s.domain_min = Vec3{real(-0.1), real(-0.1), real(-0.1)};
  s.domain_max = Vec3{real(0.4), real(0.1), real(0.1)};
  add_flat_wall(s, 0.0, -0.05, 0.35, -0.05, 0.05, 16);
  // Start at the static overlap so that the normal force is mg from the first step.
  const double m = sphere_mass(radius);
  const double k = 4.0 / 3.0 * s.pair[1].effective_youngs_modulus * std::sqrt(radius);
  const double overlap = std::pow(m * g / k, 2.0 / 3.0);
  add_particle(s, Vec3{0, real(radius - overlap), real(0.003)}, Vec3{real(v0), 0, 0}, real(radius));
  auto solver = make_charge_solver(s, Backend::cpu);
  // The leapfrog's energy at the start: its first half-step velocity is the initial one (the
  // snapshot's velocity_now is already half a step into the Coulomb force).
  const double e0 = 0.5 * m * v0 * v0;
  const double t_roll = 2 * v0 / (7 * mu * g);
  solver->advance(int(1.5 * t_roll / s.time_step));
  const ParticleSnapshot p = solver->snapshot();
  const WallWear w = solver->take_wall_wear();

  EXPECT_EQ(total(w.impact_count), 1.0);  // glides over edges are not impacts
  int credited = 0;
  for (double j : w.normal_impulse)
    credited += j > 0;
  EXPECT_GE(credited, 8);  // it rolls over about five squares of two triangles
  EXPECT_NEAR(total(w.normal_impulse) / (m * g * solver->time()), 1.0, 1e-3);
  const double lost = e0 - kinetic_energy(p, 0);
  EXPECT_NEAR(lost / (m * v0 * v0 / 7), 1.0, 0.01);
  // The dissipation is booked with the mid-point slip (s(t - dt/2) + s(t + dt/2)) / 2: the kinetic
  // energy lost to round-off (1.2e-11). Booked with the half-step slip s(t - dt/2) alone, it was
  // (7/4) mu^2 m g^2 dt^2 a step too much, 3.5 mu g dt / v0 = 2.06e-5 of the loss in all.
  EXPECT_NEAR((total(w.normal_dissipation) + total(w.shear_dissipation)) / lost - 1, 0.0, 1e-9);
  EXPECT_NEAR(mu * total(w.sliding_load) / (m * v0 * v0 / 7), 1.0, 0.01);
}

TEST(WallWear, OffGivesEmptyVectors) {
  ChargeSetup s = impact_case(1.0, 90, 0.5);
  s.record_wall_wear = false;
  auto solver = run_impact(s, 1.0);
  const WallWear w = solver->take_wall_wear();
  for (const WallWearField& f : wall_wear_fields)
    EXPECT_TRUE((w.*f.member).empty());
}

TEST(WallWear, TakeZeroesTheAccumulators) {
  const ChargeSetup s = impact_case(1.0, 60, 0.5);
  auto solver = run_impact(s, std::sin(60 * M_PI / 180));
  const WallWear first = solver->take_wall_wear();
  EXPECT_GT(total(first.normal_impulse), 0.0);
  const WallWear second = solver->take_wall_wear();
  for (int q = 0; q < wall_wear_quantity_count; ++q) {
    const std::vector<double>& v = second.*wall_wear_fields[q].member;
    ASSERT_EQ(v.size(), 2u) << wall_wear_fields[q].name;
    for (double x : v)
      EXPECT_EQ(x, 0.0) << wall_wear_fields[q].name;
  }
}

/// About 200 balls thrown about a turning 48-sided drum, with friction and rolling resistance.
ChargeSetup wear_drum_case() {
  ChargeSetup s = two_material_setup(NormalContactModel::hertz_mindlin, 0.5, 0.5, 1e8, 1e5, 0.05,
                                     RollingResistanceModel::constant_torque);
  const double R = 0.15, L = 0.06;
  s.time_step = 2e-5;
  s.skin = 0.001;
  s.record_wall_wear = true;
  add_drum_walls(s, R, L);
  // In a ring near the shell, with speeds of about 1 m/s, so most reach it in 2000 steps.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int placed = 0;
  for (int k = 0; placed < 200 && k < 100000; ++k) {
    const double r = 0.11 + 0.03 * u(rng), a = 2 * M_PI * u(rng), z = L * u(rng);
    const Vec3 x{real(r * std::cos(a)), real(r * std::sin(a)), real(z)};
    if (clashes_in_drum(s, x, L))
      continue;
    add_particle(s, x, Vec3{real(2 * u(rng) - 1), real(2 * u(rng) - 1), real(2 * u(rng) - 1)},
                 real(0.0025 + 0.0015 * u(rng)));
    ++placed;
  }
  return s;
}

TEST(WallWearGpu, CpuAndCudaTotalsAgree) {
  if (!cuda_device_available())
    GTEST_SKIP() << "no CUDA device: the parity test runs on a CUDA host";
  const ChargeSetup s = wear_drum_case();
  auto cpu = make_charge_solver(s, Backend::cpu);
  auto gpu = make_charge_solver(s, Backend::cuda);
  for (auto* solver : {cpu.get(), gpu.get()}) {
    solver->set_shell_omega(3.0);
    solver->advance(2000);
  }
  const WallWear a = cpu->take_wall_wear(), b = gpu->take_wall_wear();
  EXPECT_GT(total(a.impact_count), 20.0);  // the balls did reach the shell (53 do)
  for (int q = 0; q < wall_wear_quantity_count; ++q) {
    const double ta = total(a.*wall_wear_fields[q].member),
                 tb = total(b.*wall_wear_fields[q].member);
    // No ball is rammed through the shell here (that count has its own parity test, in
    // test_one_sided_wall.cc); every other total has grown.
    if (wall_wear_fields[q].quantity == WallWearQuantity::behind_face_steps)
      EXPECT_EQ(ta, 0.0) << wall_wear_fields[q].name;
    else
      EXPECT_GT(ta, 0.0) << wall_wear_fields[q].name;
    EXPECT_NEAR(ta, tb, 1e-6 * std::abs(ta)) << wall_wear_fields[q].name;
  }
}

}  // namespace
}  // namespace tumbler::charge::test
