// Normal impacts against the closed forms of docs/physics_charge.md:
//  - undamped Hertz: delta_max = (15 m* v0^2 / (16 E* sqrt(R*)))^(2/5),
//    F_max = (4/3) E* sqrt(R*) delta_max^(3/2), t_c = 2.943 delta_max / v0, within 1%;
//  - restitution of both laws for e = 0.3, 0.6, 0.9, within 1%;
//  - linear spring-dashpot contact time pi / (w0 sqrt(1 - zeta^2)).
// Each impact runs through the whole solver (lists, laws, leapfrog), sphere-sphere and
// sphere-wall, with about 2000 steps per contact.

#include <gtest/gtest.h>

#include <cmath>

#include "charge_test_support.h"

namespace tumbler::charge::test {
namespace {

struct ImpactRecord {
  double max_overlap = 0, max_force = 0, contact_time = 0, speed_after = 0;
};

/// Two equal spheres approach head-on at relative speed v0 (or one sphere hits a wall).
ImpactRecord run_impact(ChargeSetup s, bool against_wall, double radius, double v0, double dt) {
  s.gravity = Vec3{0, 0, 0};
  s.time_step = dt;
  s.skin = 0.2 * radius;
  s.domain_min = Vec3{real(-0.2), real(-0.2), real(-0.2)};
  s.domain_max = Vec3{real(0.2), real(0.2), real(0.2)};
  const double gap = 0.05 * radius;
  if (against_wall) {
    add_flat_wall(s, 0.0, -0.1, 0.1, -0.1, 0.1, 2);
    add_particle(s, Vec3{real(0.013), real(radius + gap), real(0.021)}, Vec3{0, real(-v0), 0},
                 real(radius));
  } else {
    add_particle(s, Vec3{real(-radius - gap / 2), 0, 0}, Vec3{real(v0 / 2), 0, 0}, real(radius));
    add_particle(s, Vec3{real(radius + gap / 2), 0, 0}, Vec3{real(-v0 / 2), 0, 0}, real(radius));
  }
  auto solver = make_charge_solver(s, Backend::cpu);
  ImpactRecord rec;
  int steps_in_contact = 0;
  bool started = false;
  for (int step = 0; step < 400000; ++step) {
    solver->advance(1);
    const ParticleSnapshot p = solver->snapshot();
    const double overlap =
        against_wall ? radius - p.position[0].y : 2 * radius - (p.position[1].x - p.position[0].x);
    if (overlap > 0) {
      started = true;
      ++steps_in_contact;
      rec.max_overlap = std::max(rec.max_overlap, overlap);
      rec.max_force = std::max(rec.max_force, double(norm(p.force[0])));
    } else if (started) {
      rec.speed_after =
          against_wall ? p.velocity_now[0].y : p.velocity_now[1].x - p.velocity_now[0].x;
      break;
    }
  }
  rec.contact_time = steps_in_contact * dt;
  return rec;
}

TEST(HertzImpact, DimensionlessSolutionMatchesEnergyBalance) {
  // Undamped: (1/2) v0^2 = (2/5) x_max^(5/2) in the units of solve_dimensionless_hertz_impact,
  // so x_max = 1.25^(2/5); t_c = 2.943 x_max; the rebound is elastic.
  const DimensionlessHertzImpact r = solve_dimensionless_hertz_impact(0.0);
  EXPECT_NEAR(r.max_overlap, std::pow(1.25, 0.4), 1e-6);
  EXPECT_NEAR(r.contact_time / r.max_overlap, 2.943, 2e-3);
  EXPECT_NEAR(r.restitution, 1.0, 1e-6);
}

TEST(HertzImpact, CalibratedDampingGivesTheRestitution) {
  for (double e : {0.1, 0.3, 0.6, 0.9, 0.99}) {
    const double gamma = hertz_damping_for_restitution(e);
    EXPECT_NEAR(solve_dimensionless_hertz_impact(gamma).restitution, e, 1e-6) << "e = " << e;
  }
}

class HertzUndampedImpact : public ::testing::TestWithParam<bool> {};

TEST_P(HertzUndampedImpact, OverlapForceAndDurationMatchClosedForm) {
  const bool wall = GetParam();
  const double radius = 0.01, v0 = 2.0, youngs = 1e8, nu = 0.3;
  ChargeSetup s = two_material_setup(NormalContactModel::hertz_mindlin, 1.0, 0.0, youngs);
  const double m = sphere_mass(radius);
  const double m_eff = wall ? m : m / 2;
  const double r_eff = wall ? radius : radius / 2;
  const double e_eff = 1.0 / (2 * (1 - nu * nu) / youngs);  // both bodies of the same material
  const double delta_max = std::pow(15 * m_eff * v0 * v0 / (16 * e_eff * std::sqrt(r_eff)), 0.4);
  const double f_max = 4.0 / 3.0 * e_eff * std::sqrt(r_eff) * std::pow(delta_max, 1.5);
  const double t_c = 2.868 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * v0), 0.2);
  const ImpactRecord r = run_impact(s, wall, radius, v0, t_c / 2000);
  EXPECT_NEAR(impact_overlap(s.model, s.pair[0], r_eff, m_eff, v0) / delta_max, 1.0, 1e-12);
  EXPECT_EQ(impact_overlap(ContactModel{NormalContactModel::linear_spring_dashpot}, s.pair[0],
                           r_eff, m_eff, v0),
            0.0);
  EXPECT_NEAR(r.max_overlap / delta_max, 1.0, 0.01);
  EXPECT_NEAR(r.max_force / f_max, 1.0, 0.01);
  EXPECT_NEAR(r.contact_time / t_c, 1.0, 0.01);
  EXPECT_NEAR(std::abs(r.speed_after) / v0, 1.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(SphereSphereAndSphereWall,
                         HertzUndampedImpact,
                         ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "wall" : "sphere"; });

struct RestitutionCase {
  NormalContactModel law;
  double e;
  bool wall;
};

class Restitution : public ::testing::TestWithParam<RestitutionCase> {};

TEST_P(Restitution, ReboundSpeedRatioIsE) {
  const RestitutionCase c = GetParam();
  const double radius = 0.01, v0 = 1.5;
  ChargeSetup s = two_material_setup(c.law, c.e, 0.0, 1e8, 2e5);
  const double m_eff = c.wall ? sphere_mass(radius) : sphere_mass(radius) / 2;
  ContactPairParameters p = s.pair[0];
  const double t_c = contact_time(s.model, p, c.wall ? radius : radius / 2, m_eff, v0);
  if (c.law == NormalContactModel::linear_spring_dashpot) {
    // Closed form: t_c = pi / (w0 sqrt(1 - zeta^2)).
    const double w0 = std::sqrt(2e5 / m_eff), zeta = damping_ratio_for_restitution(c.e);
    EXPECT_NEAR(t_c, M_PI / (w0 * std::sqrt(1 - zeta * zeta)), 1e-12 * t_c);
  }
  const ImpactRecord r = run_impact(s, c.wall, radius, v0, t_c / 2000);
  EXPECT_NEAR(std::abs(r.speed_after) / v0 / c.e, 1.0, 0.01);
  EXPECT_NEAR(r.contact_time / t_c, 1.0, 0.01);
}

INSTANTIATE_TEST_SUITE_P(
    BothLaws,
    Restitution,
    ::testing::Values(RestitutionCase{NormalContactModel::hertz_mindlin, 0.3, false},
                      RestitutionCase{NormalContactModel::hertz_mindlin, 0.6, false},
                      RestitutionCase{NormalContactModel::hertz_mindlin, 0.9, false},
                      RestitutionCase{NormalContactModel::hertz_mindlin, 0.3, true},
                      RestitutionCase{NormalContactModel::hertz_mindlin, 0.6, true},
                      RestitutionCase{NormalContactModel::hertz_mindlin, 0.9, true},
                      RestitutionCase{NormalContactModel::linear_spring_dashpot, 0.3, false},
                      RestitutionCase{NormalContactModel::linear_spring_dashpot, 0.6, false},
                      RestitutionCase{NormalContactModel::linear_spring_dashpot, 0.9, false},
                      RestitutionCase{NormalContactModel::linear_spring_dashpot, 0.3, true},
                      RestitutionCase{NormalContactModel::linear_spring_dashpot, 0.6, true},
                      RestitutionCase{NormalContactModel::linear_spring_dashpot, 0.9, true}),
    [](const auto& info) {
      const RestitutionCase& c = info.param;
      return std::string(c.law == NormalContactModel::hertz_mindlin ? "hertz" : "linear") + "_e" +
             std::to_string(int(std::lround(c.e * 10))) + (c.wall ? "_wall" : "_sphere");
    });

}  // namespace
}  // namespace tumbler::charge::test
