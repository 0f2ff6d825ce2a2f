// The SPH fluid against closed forms of whole flows: a hydrostatic column on a wall of triangles,
// Couette and Poiseuille flow between walls, momentum across the walls, and CPU-GPU parity.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
  const SphSnapshot a = cpu->snapshot(), b = gpu->snapshot();
  ASSERT_EQ(a.position.size(), b.position.size());
  double dx = 0, drho = 0;
  for (std::size_t i = 0; i < a.position.size(); ++i) {
    dx = std::max(dx, double(norm(a.position[i] - b.position[i])));
    drho = std::max(drho, std::abs(double(a.density[i] - b.density[i])));
  }
  EXPECT_LT(dx, 1e-8 * s.particle_spacing);
  EXPECT_LT(drho, 1e-8 * s.rest_density);
  EXPECT_NEAR(cpu->wall_load().total_force.y, gpu->wall_load().total_force.y,
              1e-8 * std::abs(cpu->wall_load().total_force.y));
}

}  // namespace
}  // namespace tumbler::charge
