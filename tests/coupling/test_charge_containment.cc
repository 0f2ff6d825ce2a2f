// A particle that has gone through the liner stops the run (charge_containment.h): the
// region is the liner's contact surface plus one largest radius (and the slice's z range
// between end walls); the first particle outside is found, NaN counts as outside, and the
// message names the particle, where and when it was, the limit and how many are out.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tumbler/coupling/analysis/charge_containment.h"

namespace tumbler::coupling {
namespace {

using namespace analysis;

charge::ParticleSnapshot snapshot_of(std::initializer_list<charge::Vec3> positions) {
  charge::ParticleSnapshot p;
  for (const charge::Vec3& x : positions) {
    p.position.push_back(x);
    p.velocity_now.push_back(charge::Vec3{0, -3, 4});
    p.radius.push_back(charge::real(0.005));
  }
  return p;
}

TEST(ChargeContainment, TheRegionIsTheLinerPlusOneLargestRadius) {
  const ChargeContainment r = charge_containment(0.705, 0.015, false, 0.1);
  EXPECT_DOUBLE_EQ(r.radius, 0.72);
  EXPECT_DOUBLE_EQ(r.z_min, -0.015);
  EXPECT_DOUBLE_EQ(r.z_max, 0.115);
}

TEST(ChargeContainment, FindsTheFirstParticleBeyondTheLiner) {
  const ChargeContainment r = charge_containment(0.705, 0.015, true, 0.1);
  // On the liner (a ball touching it, even deep in), and far along z in a periodic slice: inside.
  EXPECT_EQ(
      first_particle_outside(snapshot_of({{0.70, 0, 0.05}, {0, -0.719, 0.05}, {0.3, 0.3, 5.0}}), r),
      -1);
  // Through the liner at 0.75 m from the axis: the second particle.
  EXPECT_EQ(
      first_particle_outside(snapshot_of({{0.5, 0, 0.05}, {0.6, 0.45, 0.05}, {0.9, 0, 0}}), r), 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(first_particle_outside(snapshot_of({{0.1, 0, 0}, {charge::real(nan), 0, 0}}), r), 1);
}

TEST(ChargeContainment, EndWallsBoundTheAxialRange) {
  const ChargeContainment walls = charge_containment(0.705, 0.015, false, 0.1);
  EXPECT_EQ(first_particle_outside(snapshot_of({{0.3, 0, 0.11}}), walls), -1);
  EXPECT_EQ(first_particle_outside(snapshot_of({{0.3, 0, 0.12}}), walls), 0);
  EXPECT_EQ(first_particle_outside(snapshot_of({{0.3, 0, -0.02}}), walls), 0);
}

TEST(ChargeContainment, TheMessageSaysWhichParticleWhereAndWhen) {
  const ChargeContainment r = charge_containment(0.705, 0.015, true, 0.1);
  const charge::ParticleSnapshot p = snapshot_of({{0.1, 0, 0}, {0, -6.1, 0.0986}, {3, 4, 0}});
  const std::string m = lost_particle_message(p, 1, r, 1.7321);
  EXPECT_NE(m.find("particle 1 (diameter 10 mm)"), std::string::npos) << m;
  EXPECT_NE(m.find("t = 1.7321 s"), std::string::npos) << m;
  EXPECT_NE(m.find("6.1 m from the axis"), std::string::npos) << m;
  EXPECT_NE(m.find("limit 0.72 m"), std::string::npos) << m;
  EXPECT_NE(m.find("moving at 5 m/s"), std::string::npos) << m;
  EXPECT_NE(m.find("2 particle(s) are outside"), std::string::npos) << m;
}

}  // namespace
}  // namespace tumbler::coupling
