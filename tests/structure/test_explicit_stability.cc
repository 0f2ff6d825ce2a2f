// The closed forms of explicit_stability.h against central differences run on one node: the
// critical step is where a damped, contact-loaded oscillator stops being bounded, and the stable
// mass is the mass whose critical step is the given one.
#include <gtest/gtest.h>

#include <cmath>

#include "tumbler/structure/explicit_stability.h"

namespace tumbler::structure {
namespace {

/// Largest |u| over the run of m u'' = -(C + k) u - (alpha m + beta C + c) u',
/// central differences with the damping at v^{n-1/2}, as LinerModel::step and the charge's lag do.
double largest_amplitude(const NodeOscillator& o, double mass, double dt, int steps) {
  double u = 1.0, v = 1.0, largest = 1.0;
  const double stiffness = o.cell_stiffness + o.contact_stiffness;
  const double damping = o.alpha * mass + o.beta * o.cell_stiffness + o.contact_damping;
  for (int s = 0; s < steps; ++s) {
    const double a = (-stiffness * u - damping * v) / mass;
    v += dt * a;
    u += dt * v;
    largest = std::max(largest, std::abs(u));
  }
  return largest;
}

NodeOscillator heavy_dashpot() {
  // A 30 mm steel ball's dashpot (about 120 N s/m) and spring on a 1 g rubber node whose cells
  // alone give it omega^2 = 4e8 1/s^2.
  NodeOscillator o;
  o.cell_stiffness = 4e5;
  o.alpha = 5.0;
  o.beta = 1e-7;
  o.contact_stiffness = 8e5;
  o.contact_damping = 120.0;
  return o;
}

TEST(ExplicitStability, CriticalStepSeparatesBoundedFromGrowingMotion) {
  for (const NodeOscillator& o :
       {heavy_dashpot(), NodeOscillator{4e5, 0, 0, 8e5, 0}, NodeOscillator{0, 0, 0, 0, 50}}) {
    const double mass = 1e-3;
    const double dt = central_difference_critical_step(o, mass);
    ASSERT_TRUE(std::isfinite(dt) && dt > 0);
    EXPECT_LT(largest_amplitude(o, mass, 0.999 * dt, 20000), 100.0);
    EXPECT_GT(largest_amplitude(o, mass, 1.01 * dt, 20000), 1e6);
  }
}

TEST(ExplicitStability, TheDashpotOnALightNodeLimitsTheStepBeforeTheSpring) {
  const NodeOscillator o = heavy_dashpot();
  NodeOscillator spring_only = o;
  spring_only.contact_damping = 0;
  const double mass = 1e-3;
  // c dt / m <= 2 alone would allow 1.7e-5 s; with the spring and cells it is far less than the
  // spring's own bound.
  EXPECT_LT(central_difference_critical_step(o, mass),
            0.5 * central_difference_critical_step(spring_only, mass));
}

TEST(ExplicitStability, StableMassHasTheGivenCriticalStep) {
  const NodeOscillator o = heavy_dashpot();
  for (double dt : {5e-6, 2e-5, 4e-5}) {
    const double m = central_difference_stable_mass(o, dt);
    ASSERT_TRUE(std::isfinite(m));
    EXPECT_NEAR(central_difference_critical_step(o, m), dt, 1e-12 * dt);
    EXPECT_LT(largest_amplitude(o, m, 0.999 * dt, 20000), 100.0);
    EXPECT_GT(largest_amplitude(o, 0.98 * m, dt, 20000), 1e6);
  }
}

TEST(ExplicitStability, AddedMassAlsoLightensTheCellsShare) {
  // Beyond the step the 1 g node's cells alone allow, mass still makes it stable: the cells'
  // stiffness C stays what it is while m grows (Irons' bound node by node).
  const NodeOscillator o = heavy_dashpot();
  const double own_mass = 1e-3;
  const double cells_only = central_difference_critical_step(
      NodeOscillator{o.cell_stiffness, o.alpha, o.beta, 0, 0}, own_mass);
  const double dt = 1.5 * cells_only;
  const double m = central_difference_stable_mass(o, dt);
  ASSERT_TRUE(std::isfinite(m));
  EXPECT_GT(m, own_mass);
  EXPECT_LT(largest_amplitude(o, m, 0.999 * dt, 20000), 100.0);
  EXPECT_GT(largest_amplitude(o, 0.98 * m, dt, 20000), 1e6);
  // Only the mass-proportional damping forbids a step whatever the mass: alpha dt >= 2.
  EXPECT_TRUE(std::isfinite(central_difference_stable_mass(o, 1.99 / o.alpha)));
  EXPECT_TRUE(std::isinf(central_difference_stable_mass(o, 2.0 / o.alpha)));
}

}  // namespace
}  // namespace tumbler::structure
