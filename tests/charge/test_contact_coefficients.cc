// contact_coefficients() (contact_force.h) gives the stiffnesses and dashpots that the liner's
// stable step is sized with (liner_coupler.cc). They must be the slopes of the force that
// contact_force() actually applies, for both normal laws:
//  - normal stiffness: dF_n / d delta at rest (central difference);
//  - normal dashpot: dF_n / d v_n (the law is linear in v_n while not clipped);
//  - tangential spring and dashpot: on a fresh contact that sticks, F_t = -(k_t dt + c_t) v_t,
//    so two steps dt1, dt2 separate k_t from c_t.

#include <gtest/gtest.h>

#include <cmath>

#include "charge_test_support.h"
#include "tumbler/charge/contact_force.h"

namespace tumbler::charge::test {
namespace {

const double radius = 0.015;

ContactKinematics at(double delta, double vn, double vt) {
  ContactKinematics k;
  k.normal = Vec3{0, 0, 1};
  k.overlap = real(delta);
  k.relative_velocity = Vec3{real(vt), 0, real(vn)};
  k.relative_spin = Vec3{0, 0, 0};
  k.effective_radius = real(radius);
  k.effective_mass = real(sphere_mass(radius));
  return k;
}

/// The force on a fresh contact (no history) after one step dt.
ContactForce fresh_force(const ContactModel& model,
                         const ContactPairParameters& p,
                         const ContactKinematics& k,
                         double dt) {
  ContactHistory h{};
  return contact_force(model, p, k, real(dt), h);
}

void expect_coefficients_are_the_law_slopes(NormalContactModel law) {
  ContactModel model;
  model.normal = law;
  const ContactPairParameters p = two_material_setup(law, 0.6, 0.9, 1e8, 3e5).pair[1];
  const double delta = 2e-4, m = sphere_mass(radius);
  const ContactCoefficients c = contact_coefficients(model, p, real(radius), real(m), real(delta));
  const double dt = 1e-5;
  auto fn = [&](double d, double vn) {
    return -double(fresh_force(model, p, at(d, vn, 0), dt).force.z);
  };

  const double h = 1e-4 * delta;
  const double slope = (fn(delta + h, 0) - fn(delta - h, 0)) / (2 * h);
  EXPECT_NEAR(slope, double(c.normal_stiffness), 1e-6 * double(c.normal_stiffness));

  const double vn = 0.05;
  EXPECT_NEAR((fn(delta, vn) - fn(delta, 0)) / vn, double(c.normal_damping),
              1e-8 * double(c.normal_damping));

  // A slow slip that sticks (mu F_n far above it).
  const double vt = 1e-6, dt1 = 1e-5, dt2 = 3e-5;
  const double r1 = -double(fresh_force(model, p, at(delta, 0, vt), dt1).tangential.x) / vt;
  const double r2 = -double(fresh_force(model, p, at(delta, 0, vt), dt2).tangential.x) / vt;
  const double kt = (r2 - r1) / (dt2 - dt1), ct = r1 - kt * dt1;
  EXPECT_NEAR(kt, double(c.tangential_stiffness), 1e-6 * double(c.tangential_stiffness));
  EXPECT_NEAR(ct, double(c.tangential_damping), 1e-6 * double(c.tangential_damping));
  EXPECT_GT(double(c.normal_damping), 0.0);
  EXPECT_GT(double(c.tangential_damping), 0.0);
}

TEST(ContactCoefficients, AreTheSlopesOfTheHertzMindlinForce) {
  expect_coefficients_are_the_law_slopes(NormalContactModel::hertz_mindlin);
}

TEST(ContactCoefficients, AreTheSlopesOfTheLinearForce) {
  expect_coefficients_are_the_law_slopes(NormalContactModel::linear_spring_dashpot);
}

TEST(ContactCoefficients, HertzStiffnessIsThreeHalvesOfTheForceOverTheOverlap) {
  // F = K delta^(3/2), so dF/d delta = (3/2) F / delta: a closed form independent of the slopes above.
  ContactModel model;
  model.normal = NormalContactModel::hertz_mindlin;
  const ContactPairParameters p = two_material_setup(model.normal, 0.6, 0.9, 1e8, 3e5).pair[1];
  const double delta = 1e-4;
  const double K = 4.0 / 3.0 * double(p.effective_youngs_modulus) * std::sqrt(radius);
  const ContactCoefficients c =
      contact_coefficients(model, p, real(radius), real(sphere_mass(radius)), real(delta));
  EXPECT_NEAR(double(c.normal_stiffness), 1.5 * K * std::sqrt(delta),
              1e-12 * double(c.normal_stiffness));
  EXPECT_NEAR(double(c.tangential_stiffness),
              8 * double(p.effective_shear_modulus) * std::sqrt(radius * delta),
              1e-12 * double(c.tangential_stiffness));
}

}  // namespace
}  // namespace tumbler::charge::test
