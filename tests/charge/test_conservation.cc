// Conservation laws of the DEM step:
//  - elastic (e = 1), frictionless spheres in a closed box of triangle walls: kinetic plus
//    stored contact energy drifts by less than 0.1% over 1e5 steps (the leapfrog is
//    symplectic, so the error oscillates and does not grow);
//  - free collisions (no walls, no gravity, friction and rolling resistance on): linear and
//    angular momentum are conserved to round-off, because each pair's forces and torques are
//    computed as exact mirror images.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "charge_test_support.h"
#include "tumbler/charge/contact_force.h"

namespace tumbler::charge::test {
namespace {

/// A closed box [0, L]^3 of 12 triangles (two per face).
void add_box(ChargeSetup& s, double L) {
  const int base = int(s.wall_vertex.size());
  for (int k = 0; k < 8; ++k)
    s.wall_vertex.push_back(
        Vec3{real((k & 1) * L), real(((k >> 1) & 1) * L), real(((k >> 2) & 1) * L)});
  const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads) {
    for (int v : {q[0], q[1], q[2], q[0], q[2], q[3]})
      s.wall_triangle.push_back(base + v);
    s.wall_triangle_material.push_back(1);
    s.wall_triangle_material.push_back(1);
  }
}

double total_energy(const ChargeSetup& s, const ParticleSnapshot& p, double L) {
  double e = 0;
  const std::size_t n = p.position.size();
  for (std::size_t i = 0; i < n; ++i) {
    e += 0.5 * p.mass[i] * norm2(p.velocity_now[i]);
    const double inertia = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
    e += 0.5 * inertia * norm2(p.spin_now[i]);
    for (std::size_t j = i + 1; j < n; ++j) {
      const double overlap = p.radius[i] + p.radius[j] - norm(p.position[j] - p.position[i]);
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      if (overlap > 0)
        e += normal_elastic_energy(s.model.normal, s.pair[0], real(r_eff), real(overlap));
    }
    const double coords[3] = {p.position[i].x, p.position[i].y, p.position[i].z};
    for (double c : coords)
      for (double d : {c, L - c}) {
        const double overlap = p.radius[i] - d;
        if (overlap > 0)
          e += normal_elastic_energy(s.model.normal, s.pair[1], p.radius[i], real(overlap));
      }
  }
  return e;
}

TEST(Conservation, ElasticBoxEnergyDriftBelowOneThousandth) {
  const double L = 0.1, radius = 0.005, v = 1.0;
  ChargeSetup s = two_material_setup(NormalContactModel::hertz_mindlin, 1.0, 0.0);
  s.gravity = Vec3{0, 0, 0};
  s.skin = 0.001;
  s.domain_min = Vec3{0, 0, 0};
  s.domain_max = Vec3{real(L), real(L), real(L)};
  add_box(s, L);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        add_particle(
            s, Vec3{real(0.015 + 0.023 * i), real(0.015 + 0.023 * j), real(0.015 + 0.023 * k)},
            Vec3{real(v * u(rng)), real(v * u(rng)), real(v * u(rng))}, real(radius));
  const double m = sphere_mass(radius);
  const double t_c = contact_time(s.model, s.pair[0], radius / 2, m / 2, 2 * std::sqrt(3.0) * v);
  s.time_step = t_c / 40;
  auto solver = make_charge_solver(s, Backend::cpu);
  const double e0 = total_energy(s, solver->snapshot(), L);
  double worst = 0;
  for (int chunk = 0; chunk < 100; ++chunk) {
    solver->advance(1000);
    worst = std::max(worst, std::abs(total_energy(s, solver->snapshot(), L) / e0 - 1.0));
  }
  EXPECT_LT(worst, 1e-3);
  // Elastic, frictionless collisions dissipate nothing: the spectra must hold no energy.
  const CollisionSpectrum spectrum = solver->spectrum();
  double dissipated = 0;
  for (double e : spectrum.energy)
    dissipated += e;
  EXPECT_EQ(dissipated, 0.0);
}

TEST(Conservation, FreeCollisionsConserveMomentumToRoundOff) {
  ChargeSetup s = two_material_setup(NormalContactModel::hertz_mindlin, 0.5, 0.5, 1e8, 1e5, 0.1,
                                     RollingResistanceModel::elastic_plastic);
  s.gravity = Vec3{0, 0, 0};
  s.skin = 0.001;
  s.domain_min = Vec3{real(-0.2), real(-0.2), real(-0.2)};
  s.domain_max = Vec3{real(0.2), real(0.2), real(0.2)};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  // A cloud of mixed sizes falling in on itself.
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        const Vec3 x{real(0.021 * (i - 2)), real(0.021 * (j - 2)), real(0.021 * (k - 2))};
        add_particle(s, x,
                     -30.0 * x + Vec3{real(0.1 * u(rng)), real(0.1 * u(rng)), real(0.1 * u(rng))},
                     real(0.006 + 0.003 * u(rng)), 7800,
                     Vec3{real(20 * u(rng)), real(20 * u(rng)), real(20 * u(rng))});
      }
  s.time_step = 2e-6;
  auto solver = make_charge_solver(s, Backend::cpu);
  auto momenta = [&](Vec3& p, Vec3& l, double& scale_p, double& scale_l) {
    const ParticleSnapshot q = solver->snapshot();
    p = Vec3{0, 0, 0};
    l = Vec3{0, 0, 0};
    scale_p = scale_l = 0;
    for (std::size_t i = 0; i < q.position.size(); ++i) {
      const Vec3 mv = q.mass[i] * q.velocity[i];
      const Vec3 spin_l = real(0.4 * q.mass[i] * q.radius[i] * q.radius[i]) * q.spin[i];
      p += mv;
      // The leapfrog conserves L = sum x(t) x m v(t - dt/2) + I omega(t - dt/2) exactly
      // when the forces and torques of every pair cancel: its increment is dt sum x(t) x F(t) + tau(t).
      l += cross(q.position[i], mv) + spin_l;
      scale_p += norm(mv);
      scale_l += norm(cross(q.position[i], mv)) + norm(spin_l);
    }
  };
  Vec3 p0, l0, p1, l1;
  double sp, sl, sp1, sl1;
  momenta(p0, l0, sp, sl);
  solver->advance(20000);
  momenta(p1, l1, sp1, sl1);
  EXPECT_LT(norm(p1 - p0), 1e-12 * sp);
  EXPECT_LT(norm(l1 - l0), 1e-10 * sl);
  const CollisionSpectrum spectrum = solver->spectrum();
  unsigned long long collisions = 0;
  for (auto c : spectrum.count)
    collisions += c;
  EXPECT_GT(collisions, 50u);  // the cloud did collide
}

}  // namespace
}  // namespace tumbler::charge::test
