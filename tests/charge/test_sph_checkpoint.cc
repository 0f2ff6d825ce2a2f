// An SPH fluid saved between two steps and restored into a fresh fluid (restore_sph_fluid)
// continues as if it had never stopped: on the CPU the same bit for bit, with its walls moving,
// balls in it, its slots reordered after the stop and its wall impulse booked across it
// (sph_fluid_state.h).

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "expect_same.h"
#include "sph_test_support.h"

namespace tumbler::charge::test {
namespace {

/// A layer of pulp 6 cm deep on a floor, under a lid that shakes along x and y; balls of
/// 4 mm radius drifting through it.
SphFluidSetup sheared_layer() {
  SphFluidSetup s = periodic_layer(0.01, 10, 0.06, true);
  s.max_flow_speed = 0.5;
  s.velocity.resize(s.position.size());
  for (std::size_t i = 0; i < s.velocity.size(); ++i)
    s.velocity[i] = Vec3{real(0.05 * std::sin(double(i))), 0, 0};
  return s;
}

/// What each exchange leaves: the fluid's impulse on the walls and its forces on the balls.
struct FluidRecord {
  std::vector<std::vector<Vec3>> impulses, ball_forces;
};

/// Exchanges first .. last-1 of one fluid step each: the lid moved, the balls set, the step, the
/// walls' impulse taken.
void run_exchanges(SphFluid& fluid, const SphFluidSetup& s, int first, int last, FluidRecord& r) {
  for (int k = first; k < last; ++k) {
    std::vector<Vec3> x = s.wall_vertex, v(x.size(), Vec3{0, 0, 0});
    for (std::size_t i = 4; i < x.size(); ++i) {  // the lid: vertices 4 to 7
      x[i].x += real(5e-4 * std::sin(0.3 * k));
      x[i].y += real(5e-4 * std::sin(0.5 * k));
      v[i] = Vec3{real(0.2 * std::cos(0.3 * k)), real(0.1 * std::cos(0.5 * k)), 0};
    }
    fluid.set_wall_vertices(x, v);
    std::vector<Vec3> balls(10), ball_velocity(10, Vec3{real(0.02), real(-0.01), 0});
    for (int b = 0; b < 10; ++b)
      balls[std::size_t(b)] = Vec3{real(0.008 * b + 1e-4 * k), real(0.02 + 0.002 * (b % 3)),
                                   real(0.04 + 0.003 * (b % 4))};
    fluid.set_solid_phase(balls, ball_velocity, std::vector<real>(10, real(0.004)));
    r.ball_forces.push_back(fluid.solid_phase_forces());
    fluid.advance(1);
    r.impulses.push_back(fluid.take_wall_impulse().vertex_force);
  }
}

TEST(SphCheckpoint, ARestoredFluidIsTheUninterruptedOneBitForBit) {
  const SphFluidSetup s = sheared_layer();
  // Saved after 13 steps: the slots were last reordered at step 10 and are again at step 20.
  const int exchanges = 25, stop = 13;
  FluidRecord whole, resumed;
  auto uninterrupted = make_sph_fluid(s, execution::Backend::cpu);
  run_exchanges(*uninterrupted, s, 0, exchanges, whole);

  SphFluidState saved;
  {
    auto first = make_sph_fluid(s, execution::Backend::cpu);
    run_exchanges(*first, s, 0, stop, resumed);
    saved = first->save_state();
  }
  ASSERT_EQ(saved.steps, stop);
  ASSERT_EQ(saved.ball_position.size(), 10u);
  // A fresh fluid from the setup's parameters and walls and the state alone.
  SphFluidSetup parameters = s;
  parameters.position.clear();
  parameters.velocity.clear();
  auto restored = restore_sph_fluid(parameters, saved, execution::Backend::cpu);
  EXPECT_EQ(restored->time(), saved.time);
  EXPECT_EQ(restored->steps(), saved.steps);
  EXPECT_EQ(restored->time_step().chosen, uninterrupted->time_step().chosen);
  run_exchanges(*restored, s, stop, exchanges, resumed);

  ASSERT_EQ(resumed.impulses.size(), whole.impulses.size());
  for (std::size_t k = 0; k < whole.impulses.size(); ++k) {
    expect_same_vectors(resumed.impulses[k], whole.impulses[k],
                        "wall impulse " + std::to_string(k));
    expect_same_vectors(resumed.ball_forces[k], whole.ball_forces[k],
                        "ball forces " + std::to_string(k));
  }
  const SphSnapshot a = uninterrupted->snapshot(), b = restored->snapshot();
  expect_same_vectors(b.position, a.position, "position");
  expect_same_vectors(b.velocity, a.velocity, "velocity");
  expect_same_vectors(b.wall_position, a.wall_position, "wall particles");
  EXPECT_EQ(b.density, a.density);
  EXPECT_EQ(b.pressure, a.pressure);
  expect_same_vectors(restored->wall_load().vertex_force, uninterrupted->wall_load().vertex_force,
                      "wall load");
  double impulse = 0;
  for (const Vec3& j : whole.impulses.back())
    impulse += double(norm(j));
  EXPECT_GT(impulse, 0.0);  // the pulp loads its walls
  double on_balls = 0;
  for (const Vec3& f : whole.ball_forces.back())
    on_balls += double(norm(f));
  EXPECT_GT(on_balls, 0.0);
}

TEST(SphCheckpoint, AStateOfAnotherFluidIsRefusedNamingWhatDiffers) {
  const SphFluidSetup s = sheared_layer();
  auto fluid = make_sph_fluid(s, execution::Backend::cpu);
  // Fewer particles: a state of another fill.
  SphFluidSetup fewer = s;
  fewer.position.pop_back();
  fewer.velocity.pop_back();
  const SphFluidState other = make_sph_fluid(fewer, execution::Backend::cpu)->save_state();
  try {
    fluid->restore_state(other);
    FAIL() << "a state of one particle fewer was restored";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fluid particles"), std::string::npos) << e.what();
  }
  // The state of a fluid without the lid, restored on walls with it.
  const SphFluidState open_top =
      make_sph_fluid(periodic_layer(0.01, 10, 0.06, false), execution::Backend::cpu)->save_state();
  EXPECT_THROW(restore_sph_fluid(s, open_top, execution::Backend::cpu), std::invalid_argument);
}

}  // namespace
}  // namespace tumbler::charge::test
