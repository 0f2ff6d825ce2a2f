// The SPH fluid against closed forms of whole flows: a hydrostatic column on a wall of triangles,
// Couette, Poiseuille and Bingham Poiseuille flow between walls, momentum across the walls, and
// CPU-GPU parity.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>

#include "sph_test_support.h"
#include "tumbler/charge/charge_solver.h"

namespace tumbler::charge {
namespace {

using test::layer_means;
using test::periodic_layer;

/// A 0.2 m column (20 particle layers) at rest on a floor of two triangles, periodic sideways.
SphFluidSetup hydrostatic_column() {
  SphFluidSetup s = periodic_layer(0.01, 10, 0.2, false);
  s.artificial_viscosity = 0.02;
  sph_hydrostatic_column(s, Vec3{0, real(0.2), 0});
  return s;
}

/// The column with random velocities of 0.05 m/s rms in each direction.
SphFluidSetup stirred_column(unsigned seed) {
  SphFluidSetup s = hydrostatic_column();
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  s.velocity.resize(s.position.size());
  for (Vec3& v : s.velocity)
    v = Vec3{real(noise(rng)), real(noise(rng)), real(noise(rng))};
  s.max_flow_speed = 0.2;
  return s;
}

TEST(SphHydrostatics, ColumnHoldsRhoGHOnItsFloorWithoutLeaking) {
  const SphFluidSetup s = hydrostatic_column();
  const auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  const double dp = s.particle_spacing, g = 9.81, rho0 = s.rest_density;
  const double dt = fluid->time_step().chosen;
  // 0.4 s (28 acoustic crossings of the column), then 0.1 s averaged: the column's slowest
  // acoustic mode (period 4 H / c0 = 0.057 s) is barely damped by alpha = 0.02.
  const int settle = int(std::ceil(0.4 / dt)), average = int(std::ceil(0.1 / dt)), every = 20;
  auto no_leak = [&] {
    for (const Vec3& x : fluid->snapshot().position)
      ASSERT_GT(x.y, 0) << "a particle crossed the floor by step " << fluid->steps();
  };
  for (int k = 0; k < 8; ++k) {
    fluid->advance(settle / 8);
    no_leak();
  }
  std::vector<double> p(20, 0.0);
  double floor_force = 0;
  int samples = 0;
  for (int k = 0; k < average; k += every, ++samples) {
    fluid->advance(every);
    const SphSnapshot snap = fluid->snapshot();
    const auto pk =
        layer_means(snap, dp, 20, [&](std::size_t i) { return double(snap.pressure[i]); });
    for (int l = 0; l < 20; ++l)
      p[std::size_t(l)] += pk[std::size_t(l)];
    floor_force += -fluid->wall_load().total_force.y;
  }
  no_leak();
  // Layer-mean pressure against the weight of the fluid above per unit area, rho0 g h with h the
  // depth of the lattice layers above (the compressed column is 1 mm shorter than 0.2 m),
  // below the first three layers.
  for (int l = 0; l < 17; ++l) {
    const double expected = rho0 * g * dp * (19.5 - l);
    EXPECT_NEAR(p[std::size_t(l)] / samples, expected, 0.01 * expected) << "layer " << l;
  }
  // The floor carries the column's weight, and its vertices the same in sum.
  const double weight = double(s.position.size()) * rho0 * dp * dp * dp * g;
  EXPECT_NEAR(floor_force / samples, weight, 0.01 * weight);
  const SphWallLoad load = fluid->wall_load();
  EXPECT_NEAR(load.total_force.x, 0, 1e-3 * weight);
  double vertex_sum = 0;
  for (const Vec3& f : load.vertex_force)
    vertex_sum += f.y;
  EXPECT_NEAR(vertex_sum, load.total_force.y, 1e-9 * weight);
  EXPECT_LT(fluid->max_speed(), 0.01 * fluid->time_step().sound_speed);
}

/// A layer of viscous fluid between two walls 20 dp apart, periodic in x and z, no gravity.
SphFluidSetup channel(double max_speed) {
  SphFluidSetup s = periodic_layer(0.001, 10, 0.02, true);
  s.gravity = Vec3{0, 0, 0};
  s.viscosity = 1.0;  // nu = 1e-3 m^2/s: the slowest mode decays in H^2 / (pi^2 nu) = 0.04 s
  s.max_flow_speed = max_speed;
  s.density_diffusion = 0.1;
  return s;
}

TEST(SphLaminarFlow, CouetteProfileBetweenAFixedAndAMovingWall) {
  const double u = 0.01, height = 0.02;
  SphFluidSetup s = channel(u);
  const auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  // The lid (vertices 4..7) slides at u along x.
  std::vector<Vec3> v(s.wall_vertex.size(), Vec3{0, 0, 0});
  for (std::size_t k = 4; k < 8; ++k)
    v[k] = Vec3{real(u), 0, 0};
  fluid->set_wall_vertices(s.wall_vertex, v);  // (a periodic sliding lid keeps its place)
  fluid->advance(int(std::ceil(0.4 / fluid->time_step().chosen)));
  const SphSnapshot snap = fluid->snapshot();
  const auto ux =
      layer_means(snap, 0.001, 20, [&](std::size_t i) { return double(snap.velocity[i].x); });
  const auto y =
      layer_means(snap, 0.001, 20, [&](std::size_t i) { return double(snap.position[i].y); });
  for (int k = 0; k < 20; ++k)
    EXPECT_NEAR(ux[std::size_t(k)], u * y[std::size_t(k)] / height, 0.02 * u) << "layer " << k;
}

TEST(SphLaminarFlow, PoiseuilleProfileUnderABodyForce) {
  const double height = 0.02, nu = 1e-3, u_max = 0.01;
  const double drive = 8 * nu * u_max / (height * height);
  SphFluidSetup s = channel(u_max);
  s.body_acceleration = Vec3{real(drive), 0, 0};
  const auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  fluid->advance(int(std::ceil(0.4 / fluid->time_step().chosen)));
  const SphSnapshot snap = fluid->snapshot();
  const auto ux =
      layer_means(snap, 0.001, 20, [&](std::size_t i) { return double(snap.velocity[i].x); });
  const auto y =
      layer_means(snap, 0.001, 20, [&](std::size_t i) { return double(snap.position[i].y); });
  for (int k = 0; k < 20; ++k) {
    const double yk = y[std::size_t(k)];
    EXPECT_NEAR(ux[std::size_t(k)], drive / (2 * nu) * yk * (height - yk), 0.02 * u_max)
        << "layer " << k;
  }
}

/// The steady velocity of plane Poiseuille flow of a fluid of apparent viscosity mu(gamma_dot)
/// between walls at y = 0 and y = H under a pressure gradient G: at distance eta from the
/// nearer wall the shear stress is G (H/2 - eta) = mu(gamma_dot) gamma_dot, and u is the
/// integral of gamma_dot from the wall (trapezoids of H/4000).
template <class Viscosity>
double channel_velocity(double y, double H, double G, Viscosity mu) {
  const double eta = std::min(y, H - y);
  auto rate = [&](double tau) {  // gamma_dot mu(gamma_dot) = tau by bisection
    double lo = 0, hi = 1e6;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (mid * mu(mid) < tau ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const int n = 2000;
  const double d = eta / n;
  double u = 0, before = rate(G * H / 2);
  for (int k = 1; k <= n; ++k) {
    const double now = rate(G * (H / 2 - k * d));
    u += 0.5 * (before + now) * d;
    before = now;
  }
  return u;
}

TEST(SphLaminarFlow, BinghamPoiseuilleHoldsItsPlugAndShearedLayers) {
  // A Bingham pulp (K = 1 Pa s, tau_y = 4 Pa, Papanastasiou's m = 2.5 s) driven by G = 800 Pa/m
  // between walls H = 20 mm apart: the ideal Bingham plug |y - H/2| < tau_y / G = H/4 moves as
  // a block at G H^2 / (32 K) = 0.01 m/s, the layers beside it are sheared. Started on the
  // regularised law's exact profile (what the model solves; its plug is a very viscous fluid,
  // mu = K + tau_y m, and moves 20% faster than the ideal one at this m), the SPH flow keeps its
  // plug within 0.2% and its sheared layers within 3% of the plug's speed (measured: 2.9% slow
  // beside the walls, where the walls' ghost velocities carry the viscous stress) for 0.04 s,
  // three of the sheared layers' viscous times. From rest it approaches the profile over about
  // 0.2 s, too long for the suite (10% short at 0.08 s).
  const double height = 0.02, K = 1.0, tau_y = 4.0, m = 2.5, rho = 1000, G = 800;
  const HerschelBulkleyViscosity law{real(K), 1, real(tau_y), real(m), real(K + tau_y * m)};
  auto regularised = [&](double y) {
    return channel_velocity(y, height, G, [&](double g) { return double(law.at(real(g))); });
  };
  SphFluidSetup s = channel(0.02);
  s.viscosity = K;
  s.yield_stress = tau_y;
  s.regularisation = m;
  s.max_viscosity = K + tau_y * m;  // the regularised law's own limit at rest
  s.body_acceleration = Vec3{real(G / rho), 0, 0};
  s.velocity.resize(s.position.size());
  for (std::size_t i = 0; i < s.position.size(); ++i)
    s.velocity[i] = Vec3{real(regularised(s.position[i].y)), 0, 0};
  const auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  const double plug = G * height * height / (32 * K);
  auto profile = [&] {
    const SphSnapshot snap = fluid->snapshot();
    return std::pair{
        layer_means(snap, 0.001, 20, [&](std::size_t i) { return double(snap.velocity[i].x); }),
        layer_means(snap, 0.001, 20, [&](std::size_t i) { return double(snap.position[i].y); })};
  };
  const int half = int(std::ceil(0.02 / fluid->time_step().chosen));
  fluid->advance(half);
  const auto [u_half, y_half] = profile();
  fluid->advance(half);
  const auto [ux, y] = profile();
  double worst = 0, drift = 0;
  for (int k = 0; k < 20; ++k) {
    const double expected = regularised(y[std::size_t(k)]);
    worst = std::max(worst, std::abs(ux[std::size_t(k)] - expected));
    drift = std::max(drift, std::abs(ux[std::size_t(k)] - u_half[std::size_t(k)]));
    EXPECT_NEAR(ux[std::size_t(k)], expected, 0.03 * plug) << "layer " << k;
  }
  std::printf(
      "  plug %.5f m/s against the regularised law's %.5f (ideal Bingham %.5f); largest "
      "departure %.2f%% of the ideal plug's speed, drift over the last 0.02 s %.2f%%\n",
      ux[10], regularised(y[10]), plug, 100 * worst / plug, 100 * drift / plug);
  EXPECT_LT(drift, 0.01 * plug);
  EXPECT_NEAR(ux[10], regularised(y[10]), 0.005 * plug);
  // The plug moves as a block: its middle layers within 2% of one another.
  EXPECT_NEAR(ux[8], ux[11], 0.02 * plug);
}

TEST(SphMomentum, FluidMomentumChangesByGravityAndTheWallForcesAlone) {
  // Column with random velocities: over each step, the momentum changes by the trapezoidal
  // sum of (weight - the fluid's force on the walls), the same pair laws on both sides.
  const SphFluidSetup s = stirred_column(7);
  const auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  const double dt = fluid->time_step().chosen;
  const double mass = s.rest_density * std::pow(s.particle_spacing, 3) * double(s.position.size());
  Vec3 before = fluid->momentum();
  for (int k = 0; k < 50; ++k) {
    fluid->advance(1);
    const Vec3 after = fluid->momentum();
    const Vec3 impulse = fluid->take_wall_impulse().total_force;
    const Vec3 expected = before + real(dt * mass) * s.gravity - impulse;
    const double scale = mass * 9.81 * dt;
    EXPECT_NEAR(after.x, expected.x, 1e-9 * scale) << k;
    EXPECT_NEAR(after.y, expected.y, 1e-9 * scale) << k;
    EXPECT_NEAR(after.z, expected.z, 1e-9 * scale) << k;
    before = after;
  }
}

/// The CPU's and the device's fluid: positions within 1e-8 dp, densities within 1e-8 rho0.
void expect_backends_agree(const SphFluid& cpu, const SphFluid& gpu, const SphFluidSetup& s) {
  const SphSnapshot a = cpu.snapshot(), b = gpu.snapshot();
  ASSERT_EQ(a.position.size(), b.position.size());
  double dx = 0, drho = 0;
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    dx = std::max(dx, double(norm(a.position[i] - b.position[i])));
    drho = std::max(drho, std::abs(double(a.density[i] - b.density[i])));
  }
  EXPECT_LT(dx, 1e-8 * s.particle_spacing);
  EXPECT_LT(drho, 1e-8 * s.rest_density);
}

TEST(SphGpu, TheCudaBackendFollowsTheCpuBackend) {
  if (!cuda_device_available())
    GTEST_SKIP() << "no CUDA device";
  const SphFluidSetup s = stirred_column(3);
  std::mt19937 rng(5);
  const auto cpu = make_sph_fluid(s, execution::Backend::cpu);
  const auto gpu = make_sph_fluid(s, execution::Backend::cuda);
  cpu->advance(100);
  gpu->advance(100);
  // Then 100 steps with 30 balls in the column, set every step: the coupling's passes too.
  std::uniform_real_distribution<double> at(0.02, 0.08), height(0.02, 0.15);
  std::vector<Vec3> xb(30), vb(30);
  std::vector<real> rb(30, real(0.004));
  for (int k = 0; k < 30; ++k) {
    xb[k] = Vec3{real(at(rng)), real(height(rng)), real(at(rng))};
    vb[k] = Vec3{0, real(-0.1), 0};
  }
  for (int k = 0; k < 100; ++k) {
    cpu->set_solid_phase(xb, vb, rb);
    gpu->set_solid_phase(xb, vb, rb);
    const std::vector<Vec3> fc = cpu->solid_phase_forces(), fg = gpu->solid_phase_forces();
    for (int b = 0; b < 30; ++b)
      ASSERT_LT(norm(fc[b] - fg[b]), 1e-8 * (norm(fc[b]) + 1e-12)) << "ball " << b << " step " << k;
    cpu->advance(1);
    gpu->advance(1);
  }
  expect_backends_agree(*cpu, *gpu, s);
  EXPECT_NEAR(cpu->wall_load().total_force.y, gpu->wall_load().total_force.y,
              1e-8 * std::abs(cpu->wall_load().total_force.y));
}

// The porous field's passes and a fluid restored from its state on the device: the stirred column
// through a field of varying solid fraction and velocity, 100 steps, then the device's state
// restored into a fresh device fluid for 50 more, against the CPU's uninterrupted run.
TEST(SphGpu, PorousFlowAndARestoredFluidFollowTheCpuBackend) {
  if (!cuda_device_available())
    GTEST_SKIP() << "no CUDA device";
  const SphFluidSetup s = stirred_column(4);
  SphPorousField f;
  f.radial = 4;
  f.angular = 8;
  f.outer_radius = 0.2;
  f.diameter = 0.01;
  for (int i = 0; i < f.radial; ++i)
    for (int j = 0; j < f.angular; ++j) {
      f.solid_fraction.push_back(real(0.1 + 0.1 * i + 0.02 * j));
      f.solid_velocity.push_back(Vec3{real(0.05 * j), real(-0.02 * i), 0});
    }
  const auto cpu = make_sph_fluid(s, execution::Backend::cpu);
  const auto gpu = make_sph_fluid(s, execution::Backend::cuda);
  cpu->set_porous_field(f);
  gpu->set_porous_field(f);
  cpu->advance(100);
  gpu->advance(100);
  SphFluidSetup parameters = s;
  const auto restored = restore_sph_fluid(parameters, gpu->save_state(), execution::Backend::cuda);
  cpu->advance(50);
  restored->advance(50);
  expect_backends_agree(*cpu, *restored, s);
}

}  // namespace
}  // namespace tumbler::charge
