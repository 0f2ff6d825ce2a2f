// A wall made of many triangles must push like one smooth plane (docs/physics_charge.md):
//  - the closest-point regions of a triangle (face, edge, vertex) are right;
//  - a ball resting over a face, over a shared edge and over a vertex where six
//    triangles meet feels mg within 0.5% (a double-counted contact would give 2-6 mg);
//  - a ball rolling across the wall, over edges and vertices, keeps its normal force
//    within 0.5% of mg at every step, with no spike;
//  - a ball at a convex edge is pushed once, along the bisector.

#include <gtest/gtest.h>

#include <cmath>

#include "charge_test_support.h"
#include "tumbler/charge/triangle_contact.h"

namespace tumbler::charge::test {
namespace {

TEST(ClosestPointOnTriangle, FeatureRegions) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  auto face = closest_point_on_triangle(Vec3{real(0.2), real(0.2), 1}, a, b, c);
  EXPECT_EQ(face.feature, TriangleFeature::face);
  EXPECT_NEAR(face.point.x, 0.2, 1e-14);
  EXPECT_NEAR(face.point.z, 0.0, 1e-14);
  EXPECT_NEAR(face.w0 + face.w1 + face.w2, 1.0, 1e-14);
  auto edge = closest_point_on_triangle(Vec3{real(0.5), real(-1), 0}, a, b, c);
  EXPECT_EQ(edge.feature, TriangleFeature::edge);
  EXPECT_NEAR(edge.point.x, 0.5, 1e-14);
  auto hyp = closest_point_on_triangle(Vec3{1, 1, 0}, a, b, c);
  EXPECT_EQ(hyp.feature, TriangleFeature::edge);
  EXPECT_NEAR(hyp.point.x, 0.5, 1e-14);
  EXPECT_NEAR(hyp.w1, 0.5, 1e-14);
  auto vertex = closest_point_on_triangle(Vec3{-1, -1, 0}, a, b, c);
  EXPECT_EQ(vertex.feature, TriangleFeature::vertex);
  EXPECT_NEAR(vertex.w0, 1.0, 1e-14);
}

struct Ball {
  ChargeSetup setup;
  double mg;
};

Ball ball_on_wall(double x, double z, double vx, double vz, int divisions) {
  const double radius = 0.01, g = 9.81;
  Ball b;
  ChargeSetup& s = b.setup;
  s = two_material_setup(NormalContactModel::hertz_mindlin, 0.5, 0.5);
  s.gravity = Vec3{0, real(-g), 0};
  s.time_step = 2e-6;
  s.skin = 0.002;
  s.domain_min = Vec3{real(-0.2), real(-0.1), real(-0.2)};
  s.domain_max = Vec3{real(0.2), real(0.1), real(0.2)};
  add_flat_wall(s, 0.0, -0.1, 0.1, -0.1, 0.1, divisions);
  const double m = sphere_mass(radius);
  const double k = 4.0 / 3.0 * s.pair[1].effective_youngs_modulus * std::sqrt(radius);
  const double overlap = std::pow(m * g / k, 2.0 / 3.0);
  // Rolling without slip from the start: omega_z = -vx / R, omega_x = vz / R.
  add_particle(s, Vec3{real(x), real(radius - overlap), real(z)}, Vec3{real(vx), 0, real(vz)},
               real(radius), 7800, Vec3{real(vz / radius), 0, real(-vx / radius)});
  b.mg = m * g;
  return b;
}

TEST(SmoothTriangleWall, RestingBallFeelsItsWeightOverFaceEdgeAndVertex) {
  // 10 x 10 squares of 0.02 m on [-0.1, 0.1]^2: vertices at multiples of 0.02 m; the
  // diagonal of each square runs from (i, k) to (i+1, k+1), so 6 triangles meet at a vertex.
  const double positions[][2] = {{0.013, 0.007}, {0.02, 0.011}, {0.013, 0.013}, {0.02, 0.04}};
  for (const auto& xz : positions) {
    Ball b = ball_on_wall(xz[0], xz[1], 0, 0, 10);
    auto solver = make_charge_solver(b.setup, Backend::cpu);
    solver->advance(20000);  // 0.04 s: the small start-up oscillation is damped away
    const ParticleSnapshot p = solver->snapshot();
    const double contact_force = p.force[0].y + b.mg;
    EXPECT_NEAR(contact_force / b.mg, 1.0, 0.005) << "at x = " << xz[0] << ", z = " << xz[1];
  }
}

TEST(SmoothTriangleWall, RollingBallFeelsNoEdgeOrVertexSpike) {
  // Rolls 0.1 m diagonally over 20 x 20 triangles pairs (0.01 m squares, smaller than
  // the ball), crossing many shared edges and vertices.
  Ball b = ball_on_wall(-0.05, -0.03, 0.5, 0.3, 20);
  auto solver = make_charge_solver(b.setup, Backend::cpu);
  double worst = 0;
  for (int step = 0; step < 100000; ++step) {
    solver->advance(1);
    const ParticleSnapshot p = solver->snapshot();
    const double contact_force = p.force[0].y + b.mg;
    worst = std::max(worst, std::abs(contact_force / b.mg - 1.0));
  }
  EXPECT_LT(worst, 0.005);
  const ParticleSnapshot p = solver->snapshot();
  EXPECT_GT(p.position[0].x, 0.04);  // it did roll across
}

TEST(SmoothTriangleWall, ConvexEdgeIsOneContact) {
  // The half-planes y = 0 (x < 0) and x = 0 (y < 0) bound a solid filling the quadrant
  // x < 0, y < 0: a convex, right-angled edge along z at the origin. A ball in the opposite
  // quadrant, its centre on the bisector, touches only that edge, and the two triangles
  // sharing it must give one contact.
  TriangleContactCandidate c[2];
  const Vec3 centre{real(0.005), real(0.005), 0};
  const Vec3 a{0, 0, -1}, b{0, 0, 1}, top{-1, 0, 0}, side{0, -1, 0};
  const Vec3 tri[2][3] = {{a, b, top}, {a, side, b}};
  for (int k = 0; k < 2; ++k) {
    c[k].closest = closest_point_on_triangle(centre, tri[k][0], tri[k][1], tri[k][2]);
    const Vec3 r = c[k].closest.point - centre;
    c[k].distance = norm(r);
    c[k].normal = (real(1) / c[k].distance) * r;
    c[k].entry = k;
    c[k].accepted = 0;
    EXPECT_EQ(c[k].closest.feature, TriangleFeature::edge);
  }
  select_smooth_wall_contacts(c, 2, real(1e-9));
  EXPECT_EQ(c[0].accepted + c[1].accepted, 1);
}

TEST(SmoothTriangleWall, ConcaveCornerIsTwoFaceContacts) {
  // A ball in the corner between a floor (y = 0) and a wall (x = 0) touches both faces.
  TriangleContactCandidate c[4];
  const Vec3 centre{real(0.009), real(0.009), 0};
  const Vec3 floor_tris[2][3] = {{{0, 0, -1}, {0, 0, 1}, {1, 0, 1}},
                                 {{0, 0, -1}, {1, 0, 1}, {1, 0, -1}}};
  const Vec3 wall_tris[2][3] = {{{0, 0, -1}, {0, 1, -1}, {0, 1, 1}},
                                {{0, 0, -1}, {0, 1, 1}, {0, 0, 1}}};
  int n = 0;
  for (const auto* set : {floor_tris, wall_tris})
    for (int k = 0; k < 2; ++k) {
      TriangleContactCandidate& x = c[n];
      x.closest = closest_point_on_triangle(centre, set[k][0], set[k][1], set[k][2]);
      const Vec3 r = x.closest.point - centre;
      x.distance = norm(r);
      x.normal = (real(1) / x.distance) * r;
      x.entry = n;
      x.accepted = 0;
      ++n;
    }
  select_smooth_wall_contacts(c, n, real(1e-9));
  int faces = 0, total = 0;
  for (int k = 0; k < n; ++k) {
    total += c[k].accepted;
    faces += c[k].accepted && c[k].closest.feature == TriangleFeature::face;
  }
  EXPECT_EQ(total, 2);
  EXPECT_EQ(faces, 2);
}

/// The contact candidates of a sphere centred at `centre` with each triangle of `tri`.
void fill_candidates(TriangleContactCandidate* c,
                     const Vec3& centre,
                     const Vec3* const* tri,
                     int count) {
  for (int k = 0; k < count; ++k) {
    c[k].closest = closest_point_on_triangle(centre, tri[k][0], tri[k][1], tri[k][2]);
    const Vec3 r = c[k].closest.point - centre;
    c[k].distance = norm(r);
    c[k].normal = (real(1) / c[k].distance) * r;
    c[k].entry = k;
    c[k].accepted = 0;
  }
}

TEST(SmoothTriangleWall, SlightlyBentWallIsStillOneContact) {
  // A floor y = 0 made of a triangle A and a triangle C that shares only the vertex V = origin
  // with A, C bent toward the ball by a hair, as on a deformed liner or a CAD mesh. A ball over
  // A near V rests on A alone; C's edge from V, a hair in front of A's plane, is the same surface.
  for (const double bend : {0.0, 1e-9, 1e-6, 1e-4}) {
    TriangleContactCandidate c[2];
    const Vec3 centre{real(-0.0002), real(0.0099), real(0.0002)};
    const Vec3 V{0, 0, 0};
    const Vec3 A[3] = {V, Vec3{-1, 0, 0}, Vec3{0, 0, 1}};
    const Vec3 C[3] = {V, Vec3{1, real(bend), real(-1)}, Vec3{1, real(bend), real(-0.5)}};
    const Vec3* tri[2] = {A, C};
    fill_candidates(c, centre, tri, 2);
    ASSERT_EQ(c[0].closest.feature, TriangleFeature::face);
    ASSERT_NE(c[1].closest.feature, TriangleFeature::face);
    select_smooth_wall_contacts(c, 2, real(1e-9));
    EXPECT_EQ(c[0].accepted, 1) << "bend " << bend;
    EXPECT_EQ(c[1].accepted, 0) << "bend " << bend;
  }
}

TEST(SmoothTriangleWall, ASeparateCornerStillCounts) {
  // A ball (radius 0.01) on a floor y = 0 touching, beside it, the convex edge of a step whose
  // top face is at y = 0.008 from x = 0.003 on: two contacts, 77 degrees apart.
  TriangleContactCandidate c[2];
  const Vec3 centre{real(-0.005), real(0.0099), 0};
  const Vec3 floor[3] = {Vec3{-1, 0, -1}, Vec3{-1, 0, 1}, Vec3{real(0.5), 0, 0}};
  const Vec3 step[3] = {Vec3{real(0.003), real(0.008), -1}, Vec3{real(0.003), real(0.008), 1},
                        Vec3{1, real(0.008), 0}};
  const Vec3* tri[2] = {floor, step};
  fill_candidates(c, centre, tri, 2);
  ASSERT_EQ(c[0].closest.feature, TriangleFeature::face);
  ASSERT_EQ(c[1].closest.feature, TriangleFeature::edge);
  ASSERT_LT(c[1].distance, real(0.01));
  select_smooth_wall_contacts(c, 2, real(1e-9));
  EXPECT_EQ(c[0].accepted + c[1].accepted, 2);
}

}  // namespace
}  // namespace tumbler::charge::test
