// The averaged fields on the polar grid: a phase's volume fraction and velocities from known
// particles, the toe and shoulder of a known arc, and where the pulp is between a bed, its
// dilute part and a pool.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "tumbler/coupling/analysis/charge_field_average.h"
#include "tumbler/coupling/analysis/slurry_distribution.h"

namespace tumbler::coupling::analysis {
namespace {

using charge::real;
using charge::Vec3;

constexpr double kR = 1.0, kL = 0.1;
constexpr int kRings = 10, kSectors = 36;

/// The point at radius r and sensor angle a (0 at 9 o'clock, counterclockwise).
Vec3 at(double r, double a_deg) {
  const double t = (a_deg + 180.0) * M_PI / 180.0;
  return Vec3{real(r * std::cos(t)), real(r * std::sin(t)), real(0.05)};
}

/// `count` points at the centre of cell (ring, sector), moving at `speed` along the rotation.
void fill_cell(
    std::vector<Vec3>& x, std::vector<Vec3>& u, int ring, int sector, int count, double speed) {
  const double r = (ring + 0.5) * kR / kRings, a = (sector + 0.5) * 360.0 / kSectors;
  for (int k = 0; k < count; ++k) {
    x.push_back(at(r, a));
    const double t = (a + 180.0) * M_PI / 180.0;
    u.push_back(Vec3{real(-speed * std::sin(t)), real(speed * std::cos(t)), 0});
  }
}

TEST(FieldAverage, VolumeFractionAndVelocitiesOfKnownPoints) {
  ChargeFieldAverage f(kR, kL, kRings, kSectors);
  std::vector<Vec3> x, u;
  fill_cell(x, u, 7, 9, 5, 2.0);  // ring 7, sector 9 (90-100 deg: the bottom)
  const double v = 1e-4;
  f.add(x, u, v);
  f.add(x, u, v);
  const double area = M_PI * (0.8 * 0.8 - 0.7 * 0.7) / kSectors;
  EXPECT_NEAR(f.cell_area(7), area, 1e-15);
  const std::size_t cell = 7 * kSectors + 9;
  EXPECT_NEAR(f.solid_fraction()[cell], 5 * v / (area * kL), 1e-12);
  EXPECT_NEAR(f.tangential_velocity()[cell], 2.0, 1e-12);
  EXPECT_NEAR(f.radial_velocity()[cell], 0.0, 1e-12);
  double elsewhere = 0;
  for (std::size_t k = 0; k < f.solid_fraction().size(); ++k)
    if (k != cell)
      elsewhere += f.solid_fraction()[k];
  EXPECT_EQ(elsewhere, 0.0);
}

TEST(FieldAverage, ToeAndShoulderOfAnArcAreItsEnds) {
  // A uniform arc of ring 8 from 40 to 200 deg: its ends are where the profile falls below half
  // its peak, interpolated to the middle of the neighbouring sectors' gap.
  ChargeFieldAverage f(kR, kL, kRings, kSectors);
  std::vector<Vec3> x, u;
  for (int s = 4; s < 20; ++s)
    fill_cell(x, u, 8, s, 10, 0.0);
  f.add(x, u, 1e-4);
  const ChargeFieldAverage::ToeShoulder ts = f.toe_and_shoulder(0.8, 0.9);
  ASSERT_TRUE(ts.found);
  EXPECT_NEAR(ts.toe_deg, 40.0, 1e-9);
  EXPECT_NEAR(ts.shoulder_deg, 200.0, 1e-9);
}

TEST(SlurryDistribution, SharesOfBedDiluteAndPoolAndTheBedsSaturation) {
  // Bed solid fraction 0.6. Cell A holds balls at 0.6 (the bed) and pulp at 0.3, B balls at 0.12
  // (dilute) and pulp at 0.1, C no balls and pulp at 0.5 (the pool).
  const double cell = M_PI * (0.9 * 0.9 - 0.8 * 0.8) / kSectors * kL;
  ChargeFieldAverage balls(kR, kL, kRings, kSectors), pulp(kR, kL, kRings, kSectors);
  std::vector<Vec3> x, u;
  fill_cell(x, u, 8, 9, 50, 0);   // A: 50 x 0.012
  fill_cell(x, u, 8, 20, 10, 0);  // B: 10 x 0.012
  balls.add(x, u, 0.012 * cell);
  x.clear();
  u.clear();
  fill_cell(x, u, 8, 9, 30, 0);   // A: 30 x 0.01
  fill_cell(x, u, 8, 20, 10, 0);  // B: 10 x 0.01
  fill_cell(x, u, 8, 30, 50, 0);  // C: 50 x 0.01
  pulp.add(x, u, 0.01 * cell);
  const SlurryDistribution d = slurry_distribution(balls, pulp, 0.6);
  ASSERT_TRUE(d.found);
  EXPECT_NEAR(d.bed_share, 0.3 / 0.9, 1e-12);
  EXPECT_NEAR(d.dilute_share, 0.1 / 0.9, 1e-12);
  EXPECT_NEAR(d.pool_share, 0.5 / 0.9, 1e-12);
  EXPECT_NEAR(d.bed_saturation, 0.3 / 0.4, 1e-12);
  // No pulp sampled: nothing found; grids that differ: an error.
  EXPECT_FALSE(slurry_distribution(balls, ChargeFieldAverage(kR, kL, kRings, kSectors), 0.6).found);
  EXPECT_THROW(slurry_distribution(balls, ChargeFieldAverage(kR, kL, kRings, 18), 0.6),
               std::invalid_argument);
}

}  // namespace
}  // namespace tumbler::coupling::analysis
