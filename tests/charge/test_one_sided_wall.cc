// The faces of solids (the liner, the end walls) are one-sided walls: a ball rammed past a face's
// plane is pushed back out of the solid, where a two-sided sheet pushes it on through.
//  - one_sided_contact: in front of a face it is the two-sided contact; behind it, over the
//    face, the normal still points into the solid and the overlap is more than a radius; deeper
//    than a radius no contact; off the face in front, the edge contact of a convex corner;
//    off the face behind, the push toward the edge (the bottom of a dent seen from below).
//  - A ball thrown at a soft one-sided wall fast enough for the undamped Hertz overlap to reach
//    1.5 radii comes back with its speed, after reaching the closed-form overlap; thrown at the
//    same wall as a two-sided sheet it goes through.
//  - CPU and CUDA agree on such impacts (on a CUDA host only).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "charge_test_support.h"
#include "tumbler/charge/triangle_contact.h"

namespace tumbler::charge::test {
namespace {

// The triangle (0,0,0), (0,0,1), (1,0,1): counterclockwise seen from +y, so its normal is +y.
const Vec3 ta{0, 0, 0}, tb{0, 0, 1}, tc{1, 0, 1};

WallContact contact_at(Vec3 centre, real radius) {
  return one_sided_contact(centre, radius, ta, tb, tc,
                           closest_point_on_triangle(centre, ta, tb, tc));
}

TEST(OneSidedContact, InFrontOfTheFaceIsTheTwoSidedContact) {
  const WallContact c = contact_at(Vec3{real(0.2), real(0.03), real(0.6)}, real(0.05));
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.distance, 0.03, 1e-15);
  EXPECT_NEAR(c.normal.y, -1.0, 1e-15);
  EXPECT_FALSE(contact_at(Vec3{real(0.2), real(0.06), real(0.6)}, real(0.05)).touching);
}

TEST(OneSidedContact, BehindTheFacePushesOutOfTheSolid) {
  const WallContact c = contact_at(Vec3{real(0.2), real(-0.03), real(0.6)}, real(0.05));
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.distance, -0.03, 1e-15);  // overlap r - h = 0.08, more than the radius
  EXPECT_NEAR(c.normal.x, 0.0, 1e-15);
  EXPECT_NEAR(c.normal.y, -1.0, 1e-15);  // toward the wall from the centre: the push is along +y
  EXPECT_NEAR(c.normal.z, 0.0, 1e-15);
  // Exactly on the plane: overlap one radius, still outward.
  const WallContact on = contact_at(Vec3{real(0.2), real(0), real(0.6)}, real(0.05));
  ASSERT_TRUE(on.touching);
  EXPECT_NEAR(on.normal.y, -1.0, 1e-15);
  // Deeper than a radius: the far face of a thin part, not this one.
  EXPECT_FALSE(contact_at(Vec3{real(0.2), real(-0.051), real(0.6)}, real(0.05)).touching);
}

TEST(OneSidedContact, OffTheFaceFromTheFrontAndFromBehind) {
  // Beyond the edge x = 0, in front: the edge pushes, from the edge point to the centre.
  const WallContact front = contact_at(Vec3{real(-0.03), real(0.03), real(0.6)}, real(0.05));
  ASSERT_TRUE(front.touching);
  EXPECT_NEAR(front.distance, std::sqrt(0.0018), 1e-15);
  EXPECT_NEAR(front.normal.x, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(front.normal.y, -std::sqrt(0.5), 1e-15);
  // The same place mirrored behind the plane: the edge pulls the centre back toward itself.
  const WallContact behind = contact_at(Vec3{real(-0.03), real(-0.03), real(0.6)}, real(0.05));
  ASSERT_TRUE(behind.touching);
  EXPECT_NEAR(behind.distance, -std::sqrt(0.0018), 1e-15);
  EXPECT_NEAR(behind.normal.x, -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(behind.normal.y, -std::sqrt(0.5), 1e-15);
}

TEST(OneSidedContact, UnderTheBottomOfADentBothFacesPushOut) {
  // A V valley along z: faces y = -x (x < 0) and y = x (x > 0), the solid below. A centre just
  // under the valley's bottom projects off both faces; both give their shared edge, pushing up.
  const Vec3 p0{0, 0, 0}, p1{0, 0, 1}, left{-1, 1, 0}, right{1, 1, 0};
  const Vec3 centre{0, real(-0.01), real(0.5)};
  for (const auto& tri : {std::array<Vec3, 3>{p0, left, p1}, std::array<Vec3, 3>{p0, p1, right}}) {
    const TriangleClosestPoint cp = closest_point_on_triangle(centre, tri[0], tri[1], tri[2]);
    ASSERT_EQ(cp.feature, TriangleFeature::edge);
    const WallContact c = one_sided_contact(centre, real(0.05), tri[0], tri[1], tri[2], cp);
    ASSERT_TRUE(c.touching);
    EXPECT_NEAR(c.distance, -0.01, 1e-15);
    EXPECT_NEAR(c.normal.y, -1.0, 1e-15);
  }
  // Two-sided, the same edge would push the centre down, further in.
}

struct RammedBall {
  ChargeSetup setup;
  double speed = 0, expected_overlap = 0, contact_time = 0;
};

/// A ball of 10 mm radius thrown straight down at a flat wall y = 0 of soft contact (E = 1e6 Pa,
/// no damping, no gravity) at the speed whose undamped Hertz overlap is 1.5 radii.
RammedBall rammed_ball(bool one_sided, double x = 0.013, double z = 0.007) {
  const double radius = 0.01;
  RammedBall b;
  ChargeSetup& s = b.setup;
  s = two_material_setup(NormalContactModel::hertz_mindlin, 1.0, 0.0, 1e6);
  s.gravity = Vec3{0, 0, 0};
  add_flat_wall(s, 0.0, -0.1, 0.1, -0.1, 0.1, 4);
  s.wall_triangle_one_sided.assign(s.wall_triangle_material.size(), one_sided ? 1 : 0);
  const double m = sphere_mass(radius);
  const ContactPairParameters& wall = s.pair[1];
  // impact_overlap grows as v^(4/5).
  b.speed = std::pow(1.5 * radius / impact_overlap(s.model, wall, radius, m, 1.0), 1.25);
  b.expected_overlap = impact_overlap(s.model, wall, radius, m, b.speed);
  b.contact_time = contact_time(s.model, wall, radius, m, b.speed);
  s.time_step = b.contact_time / 2000;
  s.skin = 0.002;
  s.domain_min = Vec3{real(-0.2), real(-0.1), real(-0.2)};
  s.domain_max = Vec3{real(0.2), real(0.1), real(0.2)};
  add_particle(s, Vec3{real(x), real(radius), real(z)}, Vec3{0, real(-b.speed), 0}, real(radius));
  return b;
}

TEST(OneSidedWall, BallRammedPastThePlaneComesBackWithItsSpeed) {
  RammedBall b = rammed_ball(true);
  ASSERT_NEAR(b.expected_overlap, 0.015, 1e-12);
  auto solver = make_charge_solver(b.setup, Backend::cpu);
  double lowest = 1;
  const int steps = int(std::ceil(1.5 * b.contact_time / b.setup.time_step));
  for (int k = 0; k < steps; k += 10) {
    solver->advance(10);
    lowest = std::min(lowest, double(solver->snapshot().position[0].y));
  }
  const ParticleSnapshot p = solver->snapshot();
  // The centre went half a radius behind the plane and came back out.
  EXPECT_NEAR(0.01 - lowest, b.expected_overlap, 2e-3 * b.expected_overlap);
  EXPECT_GT(p.position[0].y, 0.01);
  EXPECT_NEAR(p.velocity[0].y / b.speed, 1.0, 1e-3);
  EXPECT_NEAR(p.velocity[0].x, 0.0, 1e-9);
  EXPECT_NEAR(p.velocity[0].z, 0.0, 1e-9);
}

TEST(OneSidedWall, WallWearCountsTheStepsTheCentreSpentBehindTheFace) {
  RammedBall b = rammed_ball(true);
  b.setup.record_wall_wear = true;
  auto solver = make_charge_solver(b.setup, Backend::cpu);
  int behind = 0;
  const int steps = int(std::ceil(1.5 * b.contact_time / b.setup.time_step));
  for (int k = 0; k < steps; ++k) {
    solver->advance(1);
    behind += solver->snapshot().position[0].y < 0 ? 1 : 0;
  }
  const WallWear w = solver->take_wall_wear();
  double counted = 0;
  for (double x : w.behind_face_steps)
    counted += x;
  // The count is taken where the force is, at the step's start: at most a step off at each end.
  ASSERT_GT(behind, 100);
  EXPECT_NEAR(counted, behind, 2.0);
}

TEST(OneSidedWall, TheSameBallGoesThroughATwoSidedSheet) {
  RammedBall b = rammed_ball(false);
  auto solver = make_charge_solver(b.setup, Backend::cpu);
  solver->advance(int(std::ceil(1.5 * b.contact_time / b.setup.time_step)));
  const ParticleSnapshot p = solver->snapshot();
  EXPECT_LT(p.position[0].y, -0.01);
  EXPECT_LT(p.velocity[0].y, 0.0);
}

TEST(OneSidedWallGpu, CpuAndCudaAgreeOnRammedBalls) {
  if (!cuda_device_available())
    GTEST_SKIP() << "no CUDA device: the parity test runs on a CUDA host";
  // Over a face, over a shared edge and over a vertex where six triangles meet.
  for (const auto& xz : {std::array<double, 2>{0.013, 0.007}, {0.05, 0.011}, {0.05, 0.05}}) {
    const RammedBall b = rammed_ball(true, xz[0], xz[1]);
    auto cpu = make_charge_solver(b.setup, Backend::cpu);
    auto gpu = make_charge_solver(b.setup, Backend::cuda);
    const int steps = int(std::ceil(1.5 * b.contact_time / b.setup.time_step));
    cpu->advance(steps);
    gpu->advance(steps);
    const ParticleSnapshot a = cpu->snapshot(), g = gpu->snapshot();
    EXPECT_LT(norm(a.position[0] - g.position[0]), 1e-9) << "at x = " << xz[0] << ", z = " << xz[1];
    EXPECT_LT(norm(a.velocity[0] - g.velocity[0]), 1e-7 * b.speed)
        << "at x = " << xz[0] << ", z = " << xz[1];
    EXPECT_GT(a.velocity[0].y, 0.0);
  }
}

}  // namespace
}  // namespace tumbler::charge::test
