// A charge saved between two steps and restored into a fresh solver of the same setup continues
// the run as if it had never stopped: on the CPU the same bit for bit, the lists, contact
// histories, accumulators and a deforming wall's bins included (charge_state.h).

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "charge_test_support.h"
#include "expect_same.h"

namespace tumbler::charge::test {
namespace {

/// What a run leaves to compare.
struct RunRecord {
  ParticleSnapshot particles;
  std::vector<std::vector<Vec3>> impulses;  ///< each exchange's vertex impulses
  std::vector<WallWear> wear;               ///< each take's
  std::vector<double> torques;
  CollisionSpectrum spectrum;
  ChargeStatistics statistics;
};

/// The drum's wall breathing radially by a few tenths of a millimetre (a deforming liner), as a
/// function of the exchange alone.
std::vector<Vec3> breathing_wall(const ChargeSetup& s, int exchange, std::vector<Vec3>* velocity) {
  std::vector<Vec3> x = s.wall_vertex;
  velocity->assign(x.size(), Vec3{0, 0, 0});
  for (std::size_t v = 0; v < x.size(); ++v) {
    const double a = std::atan2(double(x[v].y), double(x[v].x));
    const double grow = 1.0 + 0.002 * std::sin(0.3 * exchange + 3 * a);
    x[v].x = real(x[v].x * grow);
    x[v].y = real(x[v].y * grow);
    (*velocity)[v] = Vec3{real(0.01 * std::cos(a)), real(0.01 * std::sin(a)), 0};
  }
  return x;
}

/// Exchanges first .. last-1 of 60 steps each, as a coupler does them: the wall moved, forces
/// from outside (a slurry's) set every third exchange and held between, the steps, the vertex
/// impulses taken; the wear taken every 7 exchanges, the torque every 5. With
/// `stop_at`, the state is saved after that exchange's steps, before its takes, and the run ends.
void run_exchanges(ChargeSolver& solver,
                   const ChargeSetup& s,
                   int first,
                   int last,
                   RunRecord& r,
                   int stop_at = -1,
                   ChargeState* saved = nullptr) {
  for (int k = first; k < last; ++k) {
    std::vector<Vec3> velocity;
    const std::vector<Vec3> x = breathing_wall(s, k, &velocity);
    solver.set_wall_vertices(x, velocity);
    if (k % 3 == 0) {
      std::vector<Vec3> pushed(s.position.size());
      for (std::size_t id = 0; id < pushed.size(); ++id)
        pushed[id] = Vec3{real(1e-3 * std::sin(0.7 * k + double(id))), 0, 0};
      solver.set_external_forces(pushed);
    }
    solver.advance(60);
    if (k == stop_at && saved) {
      *saved = solver.save_state();
      return;
    }
    r.impulses.push_back(solver.take_vertex_impulse());
    if (k % 7 == 6)
      r.wear.push_back(solver.take_wall_wear());
    if (k % 5 == 4)
      r.torques.push_back(solver.take_mean_wall_torque());
  }
  r.particles = solver.snapshot();
  r.spectrum = solver.spectrum();
  r.statistics = solver.statistics();
}

ChargeSetup checkpoint_case() {
  ChargeSetup s = drum_case();
  s.record_vertex_impulse = true;
  s.record_wall_wear = true;
  return s;
}

// On one thread: the wear and the spectra sum by atomics, in an order that more threads change
// from run to run (the trajectory, the vertex impulses and the torque do not depend on it).
TEST(ChargeCheckpoint, ARestoredRunIsTheUninterruptedOneBitForBit) {
  struct OneThread {
    int before = omp_get_max_threads();
    OneThread() { omp_set_num_threads(1); }
    ~OneThread() { omp_set_num_threads(before); }
  } one_thread;
  const ChargeSetup s = checkpoint_case();
  // The heap reaches the wall after about 50 exchanges; the state is saved with balls in contact
  // with one another and with the wall.
  const int exchanges = 90, stop = 61;
  RunRecord whole;
  {
    auto solver = make_charge_solver(s, Backend::cpu);
    solver->set_shell_omega(3.0);
    run_exchanges(*solver, s, 0, exchanges, whole);
  }
  ChargeState saved;
  RunRecord first_part;
  {
    auto solver = make_charge_solver(s, Backend::cpu);
    solver->set_shell_omega(3.0);
    run_exchanges(*solver, s, 0, exchanges, first_part, stop, &saved);
  }
  auto in_contact = [](const NeighbourListState& l, std::int64_t entries) {
    int n = 0;
    for (std::int64_t e = 0; e < entries; ++e)
      n += l.active[std::size_t(e)];
    return n;
  };
  ASSERT_GT(in_contact(saved.particle_list, saved.particle_list_entries), 0);
  ASSERT_GT(in_contact(saved.wall_list, saved.wall_list_entries), 0);
  ASSERT_FALSE(saved.external_force.empty());  // set at exchange 60, held over 61 and 62
  RunRecord resumed = first_part;
  {
    auto solver = make_charge_solver(s, Backend::cpu);  // a fresh solver of the same setup
    solver->restore_state(saved);
    EXPECT_EQ(solver->time(), saved.time);
    EXPECT_EQ(solver->shell_omega(), 3.0);
    // The exchange the state was saved in, from its takes on, then the rest.
    resumed.impulses.push_back(solver->take_vertex_impulse());
    if (stop % 7 == 6)
      resumed.wear.push_back(solver->take_wall_wear());
    if (stop % 5 == 4)
      resumed.torques.push_back(solver->take_mean_wall_torque());
    run_exchanges(*solver, s, stop + 1, exchanges, resumed);
  }
  EXPECT_GT(whole.statistics.list_builds, saved.list_builds);  // lists rebuilt after the stop
  EXPECT_EQ(resumed.statistics.steps, whole.statistics.steps);
  EXPECT_EQ(resumed.statistics.list_builds, whole.statistics.list_builds);
  expect_same_vectors(resumed.particles.position, whole.particles.position, "position");
  expect_same_vectors(resumed.particles.velocity, whole.particles.velocity, "velocity");
  expect_same_vectors(resumed.particles.spin, whole.particles.spin, "spin");
  ASSERT_EQ(resumed.impulses.size(), whole.impulses.size());
  for (std::size_t k = 0; k < whole.impulses.size(); ++k)
    expect_same_vectors(resumed.impulses[k], whole.impulses[k], "vertex impulse");
  ASSERT_EQ(resumed.torques, whole.torques);
  ASSERT_EQ(resumed.wear.size(), whole.wear.size());
  for (std::size_t k = 0; k < whole.wear.size(); ++k)
    for (const WallWearField& f : wall_wear_fields)
      EXPECT_EQ(resumed.wear[k].*f.member, whole.wear[k].*f.member) << f.name << " take " << k;
  EXPECT_EQ(resumed.spectrum.energy, whole.spectrum.energy);
  EXPECT_EQ(resumed.spectrum.count, whole.spectrum.count);
  double impulse = 0;
  for (const Vec3& j : whole.impulses.back())
    impulse += double(norm(j));
  EXPECT_GT(impulse, 0.0);  // the balls load the wall at the end
}

TEST(ChargeCheckpoint, AStateOfAnotherSetupIsRefusedNamingWhatDiffers) {
  const ChargeSetup s = checkpoint_case();
  ChargeSetup fewer = s;
  for (auto* v : {&fewer.position, &fewer.velocity, &fewer.spin})
    v->pop_back();
  fewer.radius.pop_back();
  fewer.density.pop_back();
  fewer.material.pop_back();
  auto other = make_charge_solver(fewer, Backend::cpu);
  const ChargeState st = other->save_state();
  auto solver = make_charge_solver(s, Backend::cpu);
  try {
    solver->restore_state(st);
    FAIL() << "a state of 1999 particles was restored into a solver of 2000";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("particle array"), std::string::npos) << e.what();
  }
  ChargeSetup no_wear = s;
  no_wear.record_wall_wear = false;
  const ChargeState without = make_charge_solver(no_wear, Backend::cpu)->save_state();
  EXPECT_THROW(solver->restore_state(without), std::invalid_argument);
}

}  // namespace
}  // namespace tumbler::charge::test
