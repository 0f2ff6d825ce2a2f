// The steady-state test of the charge benchmark, and the contact counts it reads.

#include <gtest/gtest.h>

#include <cmath>

#include "charge_test_support.h"
#include "tumbler/charge/steady_state.h"

namespace tumbler::charge {
namespace {

TEST(SteadyState, NeedsAFullSetOfWindows) {
  SteadyStateMonitor m;
  for (int k = 0; k < 3; ++k) {
    m.add(-100, 2.0);
    EXPECT_FALSE(m.steady());
    EXPECT_TRUE(std::isinf(m.torque_spread()));
  }
  m.add(-100, 2.0);
  EXPECT_TRUE(m.steady());
  EXPECT_EQ(m.torque_spread(), 0.0);
}

TEST(SteadyState, ARisingChargeIsNotSteadyUntilItLevels) {
  // Torque rising like a charge lifted to its shoulder, 1 - exp(-k / 3) per window, the
  // contacts steady: steady only once four windows span less than 6% of their mean.
  SteadyStateMonitor m;
  int first_steady = -1;
  for (int k = 0; k < 40 && first_steady < 0; ++k) {
    m.add(-500 * (1 - std::exp(-k / 3.0)), 1.5);
    if (m.steady())
      first_steady = k;
  }
  // Four windows k-3..k span 500 e^{-k/3} (e - 1) over a mean of 500 (1 - the mean of their
  // e^{-j/3}): 6.5% at k = 10 (0.0613 / 0.937), 4.6% at k = 11 (0.0440 / 0.955).
  EXPECT_EQ(first_steady, 11);
  EXPECT_LE(m.torque_spread(), 0.06);
}

TEST(SteadyState, ContactsThatStillFallKeepItUnsteady) {
  SteadyStateMonitor m;
  for (int k = 0; k < 10; ++k)
    m.add(-500, 3.0 - 0.15 * k);  // 0.45 over four windows of about 1.9: 24% > 15%
  EXPECT_FALSE(m.steady());
  EXPECT_NEAR(m.contact_spread(), 0.45 / 1.875, 1e-12);
}

TEST(ContactCounts, CountEachTouchingPairAndEachWallContactOnce) {
  ChargeSetup s = test::two_material_setup(NormalContactModel::hertz_mindlin, 0.5, 0.5);
  s.time_step = 1e-6;
  s.skin = 2e-3;
  s.gravity = Vec3{0, 0, 0};
  s.domain_min = Vec3{-0.1, -0.1, -0.1};
  s.domain_max = Vec3{0.1, 0.1, 0.1};
  test::add_flat_wall(s, 0.0, -0.05, 0.05, -0.05, 0.05, 2, 1);
  const real r = 0.005;
  // Two balls overlapping each other, the first also pressed into the wall; a third near the
  // pair (within the skin) but touching nothing.
  test::add_particle(s, Vec3{0, r - real(1e-5), 0}, Vec3{0, 0, 0}, r);
  test::add_particle(s, Vec3{2 * r - real(5e-5), r + real(1e-4), 0}, Vec3{0, 0, 0}, r);
  test::add_particle(s, Vec3{-2 * r - real(1e-3), r + real(3e-3), 0}, Vec3{0, 0, 0}, r);
  auto solver = make_charge_solver(s, Backend::cpu);
  solver->advance(1);
  const ContactCounts c = solver->contact_counts();
  EXPECT_EQ(c.particle_pairs, 1);
  EXPECT_EQ(c.wall_contacts, 1);
  EXPECT_EQ(solver->statistics().particle_list_entries, 2);  // the third ball is listed
}

}  // namespace
}  // namespace tumbler::charge
