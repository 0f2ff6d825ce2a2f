// The neighbour lists of a periodic slice of any length down to twice the reach: every pair
// within reach of its shortest image listed once, also where the grid has only two cells along
// the axis (the neighbours' cells wrap onto the same cells).

#include <gtest/gtest.h>

#include <random>

#include "charge_test_support.h"

namespace tumbler::charge {
namespace {

ChargeSetup random_periodic_box(double length, int particles) {
  ChargeSetup s = test::two_material_setup(NormalContactModel::hertz_mindlin, 0.5, 0.5);
  s.time_step = 1e-6;
  s.skin = 0.002;
  s.gravity = Vec3{0, 0, 0};
  s.periodic_z = true;
  s.domain_min = Vec3{0, 0, 0};
  s.domain_max = Vec3{0.06, 0.06, real(length)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < particles; ++k)
    test::add_particle(s, Vec3{real(0.06 * u(rng)), real(0.06 * u(rng)), real(length * u(rng))},
                       Vec3{0, 0, 0}, real(0.003 + 0.002 * u(rng)));
  return s;
}

/// Pairs whose shortest images are within r_i + r_j + skin.
long long pairs_within_reach(const ChargeSetup& s) {
  const double L = s.domain_max.z;
  long long n = 0;
  for (std::size_t i = 0; i < s.position.size(); ++i)
    for (std::size_t j = i + 1; j < s.position.size(); ++j) {
      const double dx = s.position[j].x - s.position[i].x, dy = s.position[j].y - s.position[i].y;
      double dz = s.position[j].z - s.position[i].z;
      dz -= L * std::round(dz / L);
      const double reach = s.radius[i] + s.radius[j] + s.skin;
      n += dx * dx + dy * dy + dz * dz < reach * reach;
    }
  return n;
}

class PeriodicGrid : public ::testing::TestWithParam<double> {};

TEST_P(PeriodicGrid, ListsEveryPairWithinReachOnce) {
  // Cells of 2 x 5 mm + 2 mm = 12 mm: 2, 3 and 5 cells along the period.
  const ChargeSetup s = random_periodic_box(GetParam(), 400);
  auto solver = make_charge_solver(s, Backend::cpu);
  const long long expected = pairs_within_reach(s);
  EXPECT_GT(expected, 50);
  EXPECT_EQ(solver->statistics().particle_list_entries, expected);
}

INSTANTIATE_TEST_SUITE_P(Lengths, PeriodicGrid, ::testing::Values(0.0245, 0.037, 0.061));

TEST(PeriodicGrid, APeriodShorterThanTwiceTheReachIsRefused) {
  const ChargeSetup s = random_periodic_box(0.0235, 10);  // 2 x 12 mm = 0.024 m
  try {
    make_charge_solver(s, Backend::cpu);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("twice the largest diameter plus skin"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tumbler::charge
