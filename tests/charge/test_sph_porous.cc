// The pulp through the charge as a porous medium (one-way, SphFluid::set_porous_field): the
// field's sampling between cell centres, a bed's resistance against Ergun's law driven and
// relaxing, and fields that do not fit.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph_test_support.h"

namespace tumbler::charge::test {
namespace {

/// A field of one cell: the same solid fraction and velocity everywhere.
SphPorousField uniform_field(double phi, Vec3 v, double diameter) {
  SphPorousField f;
  f.radial = f.angular = 1;
  f.outer_radius = 10;
  f.diameter = diameter;
  f.solid_fraction = {real(phi)};
  f.solid_velocity = {v};
  return f;
}

/// Pulp filling a periodic box of n^3 particles of 1 cm, without gravity.
SphFluidSetup periodic_pulp(int n) {
  SphFluidSetup s;
  s.particle_spacing = 0.01;
  s.gravity = Vec3{0, 0, 0};
  const real l = real(n * 0.01);
  s.domain_max = Vec3{l, l, l};
  s.periodic[0] = s.periodic[1] = s.periodic[2] = true;
  s.position = sph_fill_box(Vec3{0, 0, 0}, Vec3{l, l, l}, 0.01);
  s.viscosity = 0.01;
  s.max_flow_speed = 0.5;
  s.drag_law = FluidDragLaw::ergun_wen_yu;
  return s;
}

Vec3 mean_velocity(const SphFluid& fluid) {
  const SphSnapshot snap = fluid.snapshot();
  Vec3 sum{0, 0, 0};
  for (const Vec3& v : snap.velocity)
    sum += v;
  return (real(1) / real(snap.velocity.size())) * sum;
}

// Ergun's momentum exchange coefficient of a bed [kg/(m^3 s)] at a slip speed w.
double ergun_beta(double eps, double mu, double rho, double d, double w) {
  return 150 * (1 - eps) * (1 - eps) * mu / (eps * d * d) + 1.75 * (1 - eps) * rho * w / d;
}

TEST(SphPorous, SamplingIsBilinearBetweenCellCentresAndPeriodicInAngle) {
  SphPorousView f{};
  const int nr = 4, na = 8;
  std::vector<real> phi(nr * na);
  std::vector<Vec3> v(nr * na);
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < na; ++j) {
      phi[std::size_t(i * na + j)] = real(0.1 * i + 0.01 * j);
      v[std::size_t(i * na + j)] = Vec3{real(i), real(j), 0};
    }
  f.solid_fraction = phi.data();
  f.solid_velocity = v.data();
  f.radial = nr;
  f.angular = na;
  f.outer_radius = 1;
  const double step = 2 * M_PI / na;
  auto at = [](double r, double a) {
    return Vec3{real(r * std::cos(a)), real(r * std::sin(a)), real(0.3)};
  };
  real p;
  Vec3 u;
  // A cell's centre: its own value.
  sph_porous_sample(f, at(0.375, 2.5 * step), p, u);
  EXPECT_NEAR(p, 0.1 * 1 + 0.01 * 2, 1e-12);
  // Halfway between two rings' centres and two sectors' centres: the mean of the four.
  sph_porous_sample(f, at(0.5, 3 * step), p, u);
  EXPECT_NEAR(p, 0.5 * (0.1 + 0.2) + 0.5 * (0.02 + 0.03), 1e-12);
  EXPECT_NEAR(u.x, 1.5, 1e-12);
  EXPECT_NEAR(u.y, 2.5, 1e-12);
  // Across the angle's zero: between the last sector and the first.
  sph_porous_sample(f, at(0.625, 0.0), p, u);
  EXPECT_NEAR(p, 0.2 + 0.5 * (0.07 + 0.0), 1e-12);
  EXPECT_NEAR(u.y, 3.5, 1e-12);
  // Inside the first ring's centre and beyond the last one's: the ring's own value.
  sph_porous_sample(f, at(0.05, 0.5 * step), p, u);
  EXPECT_NEAR(p, 0.0, 1e-12);
  sph_porous_sample(f, at(1.7, 0.5 * step), p, u);
  EXPECT_NEAR(p, 0.3, 1e-12);
}

// A fixed bed of eps = 0.4 driven by a uniform body force: the superficial balance
// eps rho g = beta(u) u of Ergun's law, a quadratic in the steady slip u.
TEST(SphPorous, AFixedBedPassesErgunsFlowForItsDrivingForce) {
  SphFluidSetup s = periodic_pulp(10);
  const double g = 0.5, eps = 0.4, d = 0.01, mu = s.viscosity, rho = s.rest_density;
  s.body_acceleration = Vec3{real(g), 0, 0};
  auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  fluid->set_porous_field(uniform_field(1 - eps, Vec3{0, 0, 0}, d));
  const double a = 150 * (1 - eps) * (1 - eps) * mu / (eps * d * d), b = 1.75 * (1 - eps) * rho / d;
  const double u = (-a + std::sqrt(a * a + 4 * b * eps * rho * g)) / (2 * b);
  const double tau = eps * rho / ergun_beta(eps, mu, rho, d, u);
  fluid->advance(int(std::ceil(12 * tau / fluid->time_step().chosen)));
  const Vec3 mean = mean_velocity(*fluid);
  EXPECT_NEAR(mean.x, u, 5e-3 * u) << "steady slip " << u << " m/s";
  EXPECT_NEAR(mean.y, 0, 1e-9);
  EXPECT_NEAR(mean.z, 0, 1e-9);
}

// Pulp at rest in a bed moving at 0.2 m/s takes up the bed's velocity as Ergun's law has it:
// dw/dt = -(A w + B |w| w) for the slip w, whose solution is
//   w(t) = A w0 e^(-A t) / (A + B |w0| (1 - e^(-A t))).
TEST(SphPorous, PulpAtRestTakesUpAMovingBedsVelocityAsErgunsLawSays) {
  SphFluidSetup s = periodic_pulp(10);
  s.time_step = 2e-4;
  const double eps = 0.5, d = 0.01, mu = s.viscosity, rho = s.rest_density, w0 = -0.2;
  auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  fluid->set_porous_field(uniform_field(1 - eps, Vec3{real(-w0), 0, 0}, d));
  const double A = 150 * (1 - eps) * (1 - eps) * mu / (eps * d * d) / (eps * rho),
               B = 1.75 * (1 - eps) * rho / d / (eps * rho);
  int steps = 0;
  for (double t : {0.01, 0.03, 0.1, 0.2}) {
    const int to = int(std::lround(t / s.time_step));
    fluid->advance(to - steps);
    steps = to;
    const double e = std::exp(-A * t);
    const double w = A * w0 * e / (A + B * std::abs(w0) * (1 - e));
    EXPECT_NEAR(mean_velocity(*fluid).x - (-w0), w, 0.01 * std::abs(w0)) << "t = " << t << " s";
  }
  EXPECT_NEAR(mean_velocity(*fluid).x, -w0, 0.02 * std::abs(w0));  // nearly taken up
}

TEST(SphPorous, FieldsThatDoNotFitAndBallsWithAFieldAreRefused) {
  const SphFluidSetup s = periodic_pulp(10);
  auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  SphPorousField f = uniform_field(0.5, Vec3{0, 0, 0}, 0.01);
  f.angular = 2;
  EXPECT_THROW(fluid->set_porous_field(f), std::invalid_argument);  // 2 cells, 1 value
  f = uniform_field(1.0, Vec3{0, 0, 0}, 0.01);
  EXPECT_THROW(fluid->set_porous_field(f), std::invalid_argument);  // no room for the pulp
  f = uniform_field(0.5, Vec3{0, 0, 0}, 0.0);
  EXPECT_THROW(fluid->set_porous_field(f), std::invalid_argument);  // no diameter
  fluid->set_porous_field(uniform_field(0.5, Vec3{0, 0, 0}, 0.01));
  const std::vector<Vec3> ball{Vec3{real(0.05), real(0.05), real(0.05)}};
  try {
    fluid->set_solid_phase(ball, {Vec3{0, 0, 0}}, {real(0.004)});
    FAIL() << "balls taken by a fluid with a porous field";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("porous field"), std::string::npos) << e.what();
  }
  auto with_balls = make_sph_fluid(s, execution::Backend::cpu);
  with_balls->set_solid_phase(ball, {Vec3{0, 0, 0}}, {real(0.004)});
  EXPECT_THROW(with_balls->set_porous_field(uniform_field(0.5, Vec3{0, 0, 0}, 0.01)),
               std::invalid_argument);
}

}  // namespace
}  // namespace tumbler::charge::test
