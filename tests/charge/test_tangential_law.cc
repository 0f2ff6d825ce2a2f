// The tangential law of contact_force() (contact_force.h), called directly with prescribed
// kinematics (the last two for both normal laws):
//  - the first step of an oblique Hertz impact, where k_t ~ sqrt(delta) is tiny and the dashpot
//    dominates, caps the force at mu F_n and stretches the spring by less than the step's slip
//    (a reset to -F_t / k_t would have stretched it far past it);
//  - in steady sliding the spring alone carries the Coulomb force and every step dissipates
//    mu F_n |v_t| dt, to round-off;
//  - over a whole prescribed collision with stick and slip, the force never exceeds mu F_n,
//    the spring is released when the normal load vanishes at the end, and the shear
//    dissipation booked is exactly the work the tangential force took from the relative
//    motion at the steps' mid-point velocities (the stored energy telescopes), to round-off.

#include <gtest/gtest.h>

#include <cmath>

#include "charge_test_support.h"
#include "tumbler/charge/contact_force.h"

namespace tumbler::charge::test {
namespace {

const double radius = 0.01, mu = 0.3, linear_kn = 2e5;

ContactModel model_of(NormalContactModel law) {
  ContactModel m;
  m.normal = law;
  return m;
}

ContactPairParameters pair_of(NormalContactModel law) {
  return two_material_setup(law, 0.5, mu, 1e8, linear_kn).pair[1];
}

/// The tangential stiffness the law documents.
double tangential_stiffness(NormalContactModel law, const ContactPairParameters& p, double delta) {
  return law == NormalContactModel::hertz_mindlin
             ? 8 * p.effective_shear_modulus * std::sqrt(radius * delta)
             : p.tangential_stiffness_ratio * p.normal_stiffness;
}

ContactKinematics kinematics(Vec3 n, double delta, double vn, Vec3 vt) {
  ContactKinematics k;
  k.normal = n;
  k.overlap = real(delta);
  k.relative_velocity = real(vn) * n + vt;
  k.relative_spin = Vec3{0, 0, 0};
  k.effective_radius = real(radius);
  k.effective_mass = real(sphere_mass(radius));
  return k;
}

double normal_force(const ContactForce& f, Vec3 n) {
  return -dot(f.force, n);
}

TEST(TangentialLaw, FirstStepOfAHertzImpactStretchesTheSpringByLessThanTheSlip) {
  const NormalContactModel law = NormalContactModel::hertz_mindlin;
  const ContactPairParameters p = pair_of(law);
  // A 1 m/s impact at 40 deg, 2000 steps per contact: the first step's overlap is vn dt.
  const double vn = std::sin(40 * M_PI / 180), vt = std::cos(40 * M_PI / 180), dt = 7e-7;
  const double delta = vn * dt;
  const Vec3 n{0, -1, 0}, t{real(vt), 0, 0};
  ContactHistory h{};
  const ContactForce f = contact_force(model_of(law), p, kinematics(n, delta, vn, t), real(dt), h);
  const double cap = mu * normal_force(f, n);
  ASSERT_GT(cap, 0);
  EXPECT_NEAR(norm(f.tangential) / cap, 1.0, 1e-12);  // sliding
  EXPECT_LT(dot(f.tangential, t), 0.0);
  const double kt = tangential_stiffness(law, p, delta);
  // The premise: the spring alone would need far more than the slip to carry the cap.
  EXPECT_GT(cap / kt, 10 * vt * dt);
  const Vec3 xi = h.tangential_spring;
  EXPECT_GT(dot(xi, t), 0.0);
  EXPECT_LT(norm(xi), vt * dt);
  // The dissipation booked is the step's first half of the work (the second half goes with the
  // next step's velocity) less the spring's energy, and both are positive.
  const double work = -0.5 * dot(f.tangential, t) * dt;
  EXPECT_NEAR(h.shear_dissipation, work - 0.5 * kt * norm2(xi), 1e-12 * work);
  EXPECT_GT(h.shear_dissipation, 0.0);
}

class TangentialLawBothLaws : public ::testing::TestWithParam<NormalContactModel> {};

TEST_P(TangentialLawBothLaws, SteadySlidingDissipatesMuFnVt) {
  const NormalContactModel law = GetParam();
  const ContactPairParameters p = pair_of(law);
  const double delta = 1e-5, dt = 2e-6;
  const Vec3 n = real(1 / std::sqrt(3.0)) * Vec3{1, -1, 1};
  const Vec3 vt = real(0.5 / std::sqrt(2.0)) * Vec3{1, 1, 0};  // 0.5 m/s in the contact plane
  const ContactKinematics k = kinematics(n, delta, 0, vt);
  ContactHistory h{};
  for (int step = 0; step < 10000; ++step) {
    const double before = h.shear_dissipation;
    const ContactForce f = contact_force(model_of(law), p, k, real(dt), h);
    // The spring loads through its dashpot, with the time constant c_t / k_t (about 200 steps).
    if (step < 9900)
      continue;
    const double cap = mu * normal_force(f, n);
    EXPECT_NEAR(norm(f.tangential) / cap, 1.0, 1e-12);
    EXPECT_NEAR(dot(f.tangential, vt) / (norm(f.tangential) * norm(vt)), -1.0, 1e-12);
    EXPECT_NEAR((h.shear_dissipation - before) / (cap * norm(vt) * dt), 1.0, 1e-9)
        << "step " << step;
    // The spring alone carries the force.
    const double kt = tangential_stiffness(law, p, delta);
    EXPECT_LT(norm(f.tangential + real(kt) * h.tangential_spring), 1e-9 * cap);
  }
}

TEST_P(TangentialLawBothLaws, CollisionDissipationIsTheTangentialWork) {
  const NormalContactModel law = GetParam();
  const ContactPairParameters p = pair_of(law);
  const ContactModel model = model_of(law);
  // An overlap delta_max sin(pi t / T) with the normal speed of its steps, and a tangential
  // slip that turns and reverses, so that the contact sticks and slides in turn.
  const int steps = 4000;
  const double delta_max = 5e-5, T = 2e-3, dt = T / steps;  // an impact at about 0.1 m/s
  const Vec3 n{0, 0, 1};
  ContactHistory h{};
  // The work of each step's force with the step's mid-point velocity, (v^{n-1/2} + v^{n+1/2}) / 2
  // (the prescribed vt of step s is v^{s-1/2}).
  double work = 0, previous = 0;
  Vec3 last_force{0, 0, 0}, last_vt{0, 0, 0};
  int sliding = 0, sticking = 0;
  for (int s = 1; s < steps; ++s) {
    const double delta = delta_max * std::sin(M_PI * s / steps);
    const double vn = (delta - previous) / dt;
    previous = delta;
    const double phase = 3 * M_PI * s / steps;
    const Vec3 vt{real(0.05 * std::cos(phase)), real(0.02 * std::sin(2 * phase)), 0};
    const ContactForce f = contact_force(model, p, kinematics(n, delta, vn, vt), real(dt), h);
    const double cap = mu * std::max(normal_force(f, n), 0.0);
    const double ft = norm(f.tangential);
    EXPECT_LE(ft, cap * (1 + 1e-12)) << "step " << s;
    if (ft > 0 && ft >= cap * (1 - 1e-12)) {
      ++sliding;
    } else if (ft > 0) {
      ++sticking;
    }
    work += -dot(last_force, real(0.5) * (last_vt + vt)) * dt;
    last_force = f.tangential;
    last_vt = vt;
  }
  // The last force is zero (the normal load has vanished): nothing is left for the step after.
  EXPECT_EQ(norm(last_force), 0.0);
  EXPECT_GT(sliding, 100);  // 2069 and 1071 steps with Hertz, 175 and 3485 linear
  EXPECT_GT(sticking, 100);
  // The normal load vanishes before the overlap does (the dashpot pulls), releasing the spring.
  EXPECT_EQ(norm(h.tangential_spring), 0.0);
  ASSERT_GT(work, 0.0);
  EXPECT_NEAR(h.shear_dissipation / work, 1.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(BothLaws,
                         TangentialLawBothLaws,
                         ::testing::Values(NormalContactModel::hertz_mindlin,
                                           NormalContactModel::linear_spring_dashpot),
                         [](const auto& info) {
                           return info.param == NormalContactModel::hertz_mindlin ? "hertz"
                                                                                  : "linear";
                         });

}  // namespace
}  // namespace tumbler::charge::test
