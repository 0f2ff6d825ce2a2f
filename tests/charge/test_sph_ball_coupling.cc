// The slurry's coupling with the balls: the drag laws against their closed forms, momentum across
// the coupling, and a fixed bed of balls against Ergun's pressure drop.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "charge_test_support.h"
#include "sph_test_support.h"
#include "tumbler/charge/fluid_particle_drag.h"

namespace tumbler::charge {
namespace {

TEST(FluidParticleDrag, DiFeliceIsTheSingleSphereLawForALoneBall) {
  // eps = 1: F = 1/2 C_d rho (pi d^2 / 4) U^2 with Dallavalle's C_d = (0.63 + 4.8 / sqrt(Re))^2.
  const double rho = 1200, mu = 0.01, d = 0.02, u = 0.3;
  const Vec3 f =
      di_felice_drag(FluidParticleSlip{Vec3{0, real(u), 0}, 1, real(rho), real(mu), real(d)});
  const double re = rho * d * u / mu, cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
  EXPECT_NEAR(f.y, 0.5 * cd * rho * 3.14159265358979 * d * d / 4 * u * u, 1e-9 * std::abs(f.y));
  EXPECT_EQ(f.x, 0);
  // In a bed the same slip drags harder: eps^(2 - chi) with chi about 3.7.
  const Vec3 bed = di_felice_drag(
      FluidParticleSlip{Vec3{0, real(u), 0}, real(0.5), real(rho), real(mu), real(d)});
  EXPECT_GT(bed.y, f.y);
}

TEST(FluidParticleDrag, ErgunGivesErgunsPressureDropThroughABed) {
  // A bed of voidage eps: the drag of its n = (1 - eps) / V_p balls per unit volume over eps is
  // Ergun's pressure gradient at the superficial speed U = eps (u - v).
  const double rho = 1000, mu = 0.002, d = 0.01, eps = 0.42, slip = 0.05;
  const Vec3 f = ergun_wen_yu_drag(
      FluidParticleSlip{Vec3{real(slip), 0, 0}, real(eps), real(rho), real(mu), real(d)});
  const double vp = 3.14159265358979 * d * d * d / 6, n = (1 - eps) / vp, u = eps * slip;
  const double ergun = 150 * std::pow(1 - eps, 2) * mu * u / (std::pow(eps, 3) * d * d) +
                       1.75 * (1 - eps) * rho * u * u / (std::pow(eps, 3) * d);
  EXPECT_NEAR(n * f.x / eps, ergun, 1e-9 * ergun);
  // Above a voidage of 0.8, Wen and Yu's law at small Re is Stokes' drag times eps^-2.65.
  const double dilute = 0.95, small = 1e-7;
  const Vec3 g = ergun_wen_yu_drag(
      FluidParticleSlip{Vec3{real(small), 0, 0}, real(dilute), real(rho), real(mu), real(d)});
  const double stokes = 3 * 3.14159265358979 * mu * d * small * std::pow(dilute, -2.65);
  EXPECT_NEAR(g.x, stokes, 0.01 * stokes);
}

/// A periodic box of fluid (no walls, no gravity) with balls in it.
SphFluidSetup periodic_box(double dp, int n) {
  SphFluidSetup s;
  s.particle_spacing = dp;
  s.gravity = Vec3{0, 0, 0};
  const real l = real(n * dp);
  s.domain_min = Vec3{0, 0, 0};
  s.domain_max = Vec3{l, l, l};
  s.periodic[0] = s.periodic[1] = s.periodic[2] = true;
  s.position = sph_fill_box(Vec3{0, 0, 0}, Vec3{l, l, l}, dp);
  s.viscosity = 0.01;
  return s;
}

TEST(SphBallCoupling, TheFluidTakesExactlyTheOppositeOfTheBallsForces) {
  SphFluidSetup s = periodic_box(0.01, 16);
  s.max_flow_speed = 0.5;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> at(0, 0.16), speed(-0.3, 0.3);
  s.velocity.resize(s.position.size());
  for (Vec3& v : s.velocity)
    v = Vec3{real(speed(rng)), real(speed(rng)), real(speed(rng))};
  const auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  fluid->advance(5);  // pressures and accelerations of a moving fluid
  std::vector<Vec3> x(60), v(60);
  std::vector<real> r(60, real(0.004));
  for (int k = 0; k < 60; ++k) {
    x[k] = Vec3{real(at(rng)), real(at(rng)), real(at(rng))};
    v[k] = Vec3{real(speed(rng)), real(speed(rng)), real(speed(rng))};
  }
  fluid->set_solid_phase(x, v, r);
  const std::vector<Vec3> f = fluid->solid_phase_forces();
  Vec3 on_balls{0, 0, 0};
  double scale = 0;
  for (const Vec3& fk : f) {
    on_balls += fk;
    scale += norm(fk);
  }
  ASSERT_GT(scale, 0);
  // Over one step, with no walls and no gravity, the fluid's momentum changes by minus the balls'
  // forces times the step, to round-off.
  const Vec3 before = fluid->momentum();
  fluid->advance(1);
  const Vec3 change = fluid->momentum() - before;
  const double dt = fluid->time_step().chosen;
  EXPECT_NEAR(change.x, -dt * on_balls.x, 1e-10 * dt * scale);
  EXPECT_NEAR(change.y, -dt * on_balls.y, 1e-10 * dt * scale);
  EXPECT_NEAR(change.z, -dt * on_balls.z, 1e-10 * dt * scale);
}

TEST(SphBallCoupling, FlowThroughAFixedBedFollowsErgun) {
  // Balls of 10 mm on a cubic lattice of 12.5 mm (voidage 0.732 smoothed over h_c = 1.5 d), fixed;
  // the fluid driven through them by a body acceleration g_b, whose steady superficial speed
  // U = eps <u> makes Ergun's pressure gradient rho g_b.
  const double d = 0.01, pitch = 0.0125, rho = 1000, mu = 0.05, drive = 0.5;
  const double eps = 1 - 3.14159265358979 * d * d * d / 6 / (pitch * pitch * pitch);
  // The fluid fills the voids: 36 lattice spacings of 2.78 mm across the 0.1 m box, each particle
  // of the mass rho eps (2.78 mm)^3, so that its superficial density is eps rho.
  const int n = 36;
  const double spacing = 0.1 / n, dp = std::cbrt(eps) * spacing;
  SphFluidSetup s = periodic_box(spacing, n);  // 0.1 m: eight balls along each axis
  s.particle_spacing = dp;
  s.viscosity = mu;
  s.drag_law = FluidDragLaw::ergun_wen_yu;
  s.porosity_length = 1.5 * d;
  s.body_acceleration = Vec3{real(drive), 0, 0};
  s.max_flow_speed = 0.02;
  s.density_diffusion = 0.1;
  std::vector<Vec3> x, v;
  std::vector<real> r;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) {
        x.push_back(
            Vec3{real((i + 0.5) * pitch), real((j + 0.5) * pitch), real((k + 0.5) * pitch)});
        v.push_back(Vec3{0, 0, 0});
        r.push_back(real(d / 2));
      }
  const auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  // Ergun's superficial speed for the gradient rho g_b (the positive root).
  const double a = 1.75 * (1 - eps) * rho / (std::pow(eps, 3) * d),
               b = 150 * std::pow(1 - eps, 2) * mu / (std::pow(eps, 3) * d * d), c = -rho * drive;
  const double expected = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
  // eps rho dU/dt = rho g_b eps - drag: it relaxes at rate b / (rho eps); 0.25 s is several times.
  const int steps = int(std::ceil(0.25 / fluid->time_step().chosen));
  for (int k = 0; k < steps; ++k) {
    fluid->set_solid_phase(x, v, r);
    fluid->advance(1);
  }
  const Vec3 momentum = fluid->momentum();
  const double mass = double(s.position.size()) * rho * dp * dp * dp;  // eps rho (0.1 m)^3
  const double u = momentum.x / mass, superficial = eps * u;
  EXPECT_NEAR(superficial, expected, 0.05 * expected) << "interstitial " << u;
}

TEST(SphBallCoupling, ABallSettlesAtTheDragLawsTerminalSpeed) {
  // A 4 mm steel ball in a periodic box of fluid (rho 1000, mu 0.2 Pa s, 5 mm particles) driven by
  // its weight less its buoyancy, (rho_b - rho) V g; the fluid is pushed the other way by the same
  // force spread over its mass, as a floor would hold it, so its mean velocity stays still.
  // The ball reaches the speed where Di Felice's drag of a lone sphere carries that force.
  const double d = 0.004, rho_b = 7800, rho = 1000, mu = 0.2, g = 9.81;
  SphFluidSetup s = periodic_box(0.005, 20);
  s.viscosity = mu;
  s.max_flow_speed = 0.25;    // above the terminal 0.19 m/s
  s.porosity_length = 4 * d;  // the ball's own volume smoothed to a voidage of 0.997 at it
  const double volume = 3.14159265358979 * d * d * d / 6, weight = (rho_b - rho) * volume * g;
  const double fluid_mass = double(s.position.size()) * rho * std::pow(s.particle_spacing, 3);
  s.body_acceleration = Vec3{0, real(weight / fluid_mass), 0};
  const auto fluid = make_sph_fluid(s, execution::Backend::cpu);

  ChargeSetup c = test::two_material_setup(NormalContactModel::hertz_mindlin, 0.5, 0.3);
  c.gravity = Vec3{0, 0, 0};
  c.time_step = fluid->time_step().chosen;
  c.skin = 0.001;
  c.domain_min = Vec3{-1, -1, -1};
  c.domain_max = Vec3{1, 1, 1};
  test::add_particle(c, Vec3{real(0.05), real(0.05), real(0.05)}, Vec3{0, 0, 0}, real(d / 2),
                     real(rho_b));
  const auto ball = make_charge_solver(c, Backend::cpu);

  // The terminal speed of the law: its drag at U equals the weight less the buoyancy.
  double lo = 0, hi = 2;
  for (int k = 0; k < 60; ++k) {
    const double u = 0.5 * (lo + hi);
    const double f =
        di_felice_drag(FluidParticleSlip{Vec3{0, real(u), 0}, 1, real(rho), real(mu), real(d)}).y;
    (f > weight ? hi : lo) = u;
  }
  const double terminal = 0.5 * (lo + hi);

  // 0.2 s: several of the ball's relaxation times (0.035 s in Stokes flow), the last 0.04 s averaged.
  const int steps = int(std::ceil(0.2 / c.time_step)), average_from = steps - steps / 5;
  double speed = 0;
  int samples = 0;
  for (int k = 0; k < steps; ++k) {
    const ParticleSnapshot b = ball->snapshot();
    fluid->set_solid_phase(b.position, b.velocity_now, b.radius);
    const Vec3 f = fluid->solid_phase_forces()[0] + Vec3{0, real(-weight), 0};
    ball->set_external_forces({f});
    ball->advance(1);
    fluid->advance(1);
    if (k >= average_from) {
      const double fluid_v = fluid->momentum().y / fluid_mass;
      speed += -(double(ball->snapshot().velocity_now[0].y) - fluid_v);
      ++samples;
    }
  }
  speed /= samples;
  EXPECT_NEAR(speed, terminal, 0.03 * terminal);
  std::printf("settling speed %.4f m/s, Di Felice's terminal speed %.4f m/s\n", speed, terminal);
}

TEST(SphBallCoupling, ASuspensionSettlesAsRichardsonAndZakiSay) {
  // 746 steel balls of 4 mm placed at random in a periodic box of fluid (0.05 m, rho 1000,
  // mu 0.2 Pa s), solid fraction 0.2. In a closed vessel the suspension's weight sets the
  // pressure gradient, the mixture's rho_m g, so each ball is driven by its weight less -V grad p,
  // (rho_b - rho_m) V g = eps (rho_b - rho) V g, and the fluid by its weight less eps grad p, the
  // opposite of the balls' total: the periodic box carries that gradient as these two forces (as
  // the single ball's test carries the buoyancy), so the momentum of the whole stays still. The
  // balls then settle through the fluid at Richardson and Zaki's hindered speed, the lone ball's
  // terminal speed u_t times eps^(n - 1) (the slip; eps^n in the vessel's frame), n by Rowe's fit
  // (4.65 in Stokes flow, 2.4 above Re 500): here Re_t = 3.9, n = 3.93.
  const double d = 0.004, rho_b = 7800, rho = 1000, mu = 0.2, g = 9.81, solid = 0.2;
  const double eps = 1 - solid, L = 0.05, volume = 3.14159265358979 * d * d * d / 6;
  const int balls = int(std::lround(solid * L * L * L / volume));
  // The fluid fills the voids: particles on a 5 mm lattice, each of the mass rho eps (5 mm)^3.
  const int n = 10;
  const double spacing = L / n;
  SphFluidSetup s = periodic_box(spacing, n);
  s.particle_spacing = std::cbrt(eps) * spacing;
  s.viscosity = mu;
  s.max_flow_speed = 0.25;
  s.porosity_length = 2 * d;
  s.density_diffusion = 0.1;
  const double weight = eps * (rho_b - rho) * volume * g;  // on each ball, as the vessel has it
  const double fluid_mass = double(s.position.size()) * rho * std::pow(s.particle_spacing, 3);
  s.body_acceleration = Vec3{0, 0, real(balls * weight / fluid_mass)};
  const auto fluid = make_sph_fluid(s, execution::Backend::cpu);

  // The balls, at random without overlap (periodic along z, the charge's periodic axis, and
  // across x and y as the fluid is).
  // The balls seldom touch: a soft contact (1e7 Pa) keeps the contacts' step at 2e-5 s.
  ChargeSetup c = test::two_material_setup(NormalContactModel::hertz_mindlin, 0.5, 0.3, 1e7);
  c.gravity = Vec3{0, 0, 0};
  const int substeps = int(std::ceil(fluid->time_step().chosen / 2e-5));
  c.time_step = fluid->time_step().chosen / substeps;
  c.skin = 0.0005;
  c.domain_min = Vec3{0, 0, 0};
  c.domain_max = Vec3{real(L), real(L), real(L)};
  c.periodic_z = true;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> at(0, L);
  std::vector<Vec3> placed;
  auto gap = [L](double a, double b) { return a - b - L * std::round((a - b) / L); };
  while (int(placed.size()) < balls) {
    const Vec3 x{real(at(rng)), real(at(rng)), real(at(rng))};
    bool free = true;
    for (const Vec3& y : placed) {
      const double dx = gap(x.x, y.x), dy = gap(x.y, y.y), dz = gap(x.z, y.z);
      if (dx * dx + dy * dy + dz * dz < 1.05 * 1.05 * d * d) {
        free = false;
        break;
      }
    }
    if (free)
      placed.push_back(x);
  }
  for (const Vec3& x : placed)
    test::add_particle(c, x, Vec3{0, 0, 0}, real(d / 2), real(rho_b));
  const auto charge = make_charge_solver(c, Backend::cpu);

  // Richardson and Zaki: the lone ball's terminal speed in Di Felice's law (the law of a lone
  // sphere, tested above), Rowe's exponent at its Reynolds number.
  const double lone_weight = (rho_b - rho) * volume * g;
  double lo = 0, hi = 2;
  for (int k = 0; k < 60; ++k) {
    const double u = 0.5 * (lo + hi);
    const double f =
        di_felice_drag(FluidParticleSlip{Vec3{0, 0, real(u)}, 1, real(rho), real(mu), real(d)}).z;
    (f > lone_weight ? hi : lo) = u;
  }
  const double terminal = 0.5 * (lo + hi), re = rho * d * terminal / mu;
  const double exponent = (4.7 + 0.41 * std::pow(re, 0.75)) / (1 + 0.175 * std::pow(re, 0.75));
  const double expected = terminal * std::pow(eps, exponent - 1);
  // The same law's mean field: the slip at which Di Felice's drag at the mean voidage carries the
  // driving force (1.04 times Richardson and Zaki's here).
  lo = 0, hi = 2;
  for (int k = 0; k < 60; ++k) {
    const double u = 0.5 * (lo + hi);
    const double f = di_felice_drag(FluidParticleSlip{Vec3{0, 0, real(u)}, real(eps), real(rho),
                                                      real(mu), real(d)})
                         .z;
    (f > weight ? hi : lo) = u;
  }
  const double mean_field = 0.5 * (lo + hi);

  // 0.15 s: four of a ball's relaxation times (0.035 s in Stokes flow), the last 0.03 s averaged.
  const int steps = int(std::ceil(0.15 / fluid->time_step().chosen));
  const int average_from = steps - steps / 5;
  const std::vector<Vec3> driven(std::size_t(balls), Vec3{0, 0, real(-weight)});
  double slip = 0;
  int samples = 0;
  for (int k = 0; k < steps; ++k) {
    const ParticleSnapshot b = charge->snapshot();
    fluid->set_solid_phase(b.position, b.velocity_now, b.radius);
    std::vector<Vec3> f = fluid->solid_phase_forces();
    for (int i = 0; i < balls; ++i)
      f[i] = f[i] + driven[i];
    charge->set_external_forces(f);
    charge->advance(substeps);
    fluid->advance(1);
    if (k >= average_from) {
      const ParticleSnapshot now = charge->snapshot();
      double mean = 0;
      for (const Vec3& v : now.velocity_now)
        mean += double(v.z);
      slip += -(mean / balls - fluid->momentum().z / fluid_mass);
      ++samples;
    }
  }
  slip /= samples;
  std::printf(
      "hindered settling: slip %.4f m/s, Richardson-Zaki %.4f m/s (u_t %.4f m/s, Re_t %.2f, "
      "n %.2f, eps %.2f), Di Felice's mean field %.4f m/s\n",
      slip, expected, terminal, re, exponent, eps, mean_field);
  // The coupling's balls and voidage field against its law's mean field, and the law against
  // Richardson and Zaki's correlation, whose data scatter by some 10% about it.
  EXPECT_NEAR(slip, mean_field, 0.04 * mean_field);
  EXPECT_NEAR(slip, expected, 0.08 * expected);
}

}  // namespace
}  // namespace tumbler::charge
