// The SPH laws against their closed forms, and the fluid's setup checks.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sph_test_support.h"
#include "tumbler/charge/sph_density_diffusion.h"
#include "tumbler/charge/sph_equation_of_state.h"
#include "tumbler/charge/sph_kernel.h"
#include "tumbler/charge/sph_viscosity.h"

namespace tumbler::charge {
namespace {

const double pi = 3.14159265358979323846;

TEST(SphKernel, IntegratesToOneAndVanishesAtItsSupport) {
  const double h = 0.013;
  const WendlandKernel k = WendlandKernel::with_smoothing_length(h);
  // Midpoint rule for the integral of 4 pi r^2 W(r) over [0, 2h].
  const int n = 20000;
  double integral = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * 2 * h / n;
    integral += 4 * pi * r * r * k.value(real(r * r)) * (2 * h / n);
  }
  EXPECT_NEAR(integral, 1.0, 1e-8);
  EXPECT_EQ(k.value(real(4 * h * h)), 0);
  EXPECT_EQ(k.gradient_factor(real(4 * h * h)), 0);
  EXPECT_NEAR(k.value(0), 21.0 / (16 * pi * h * h * h), 1e-9 / (h * h * h));
}

/// On the cubic lattice of spacing 1 around a particle: the Shepard sum sum_j W_ij, the
/// gradient's consistency -sum_j F_ij dy^2 (1 in the continuum: grad of a linear field) and
/// the Laplacian's, Morris' sum for u = y^2 over 2 (1 in the continuum).
struct LatticeSums {
  double shepard = 0, gradient = 0, laplacian = 0;
};
LatticeSums lattice_sums(double ratio) {
  const WendlandKernel k = WendlandKernel::with_smoothing_length(ratio);
  const double eta2 = 0.01 * ratio * ratio;
  LatticeSums s;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int l = -4; l <= 4; ++l) {
        const real r2 = real(i * i + j * j + l * l);
        s.shepard += k.value(r2);
        s.gradient -= k.gradient_factor(r2) * j * j;
        if (r2 > 0)
          s.laplacian -= k.gradient_factor(r2) * r2 / (r2 + eta2) * j * j;
      }
  return s;
}

TEST(SphKernel, LatticeSumsAreConsistentAtTheDefaultSmoothingRatio) {
  const LatticeSums dflt = lattice_sums(SphFluidSetup{}.smoothing_ratio);
  EXPECT_NEAR(dflt.shepard, 1.0, 0.005);
  EXPECT_NEAR(dflt.gradient, 1.0, 0.002);
  EXPECT_NEAR(dflt.laplacian, 1.0, 0.012);
  // The smaller h = 1.2 dp that some mill studies print is a few per cent off.
  const LatticeSums small = lattice_sums(1.2);
  EXPECT_GT(std::abs(small.gradient - 1.0), 0.01);
  EXPECT_GT(std::abs(small.laplacian - 1.0), 0.02);
}

TEST(SphKernel, GradientFactorIsTheDerivativeOverR) {
  const double h = 0.02;
  const WendlandKernel k = WendlandKernel::with_smoothing_length(h);
  for (double q : {0.1, 0.5, 1.0, 1.5, 1.9}) {
    const double r = q * h, e = 1e-7 * h;
    const double derivative =
        (k.value(real((r + e) * (r + e))) - k.value(real((r - e) * (r - e)))) / (2 * e);
    EXPECT_NEAR(k.gradient_factor(real(r * r)) * r, derivative, 1e-6 * std::abs(derivative))
        << "q = " << q;
  }
}

TEST(SphEquationOfState, TaitLawInvertsAndHasTheSoundSpeedAtRest) {
  const TaitEquationOfState eos = TaitEquationOfState::make(1450, 25, 7);
  for (double rho : {1400.0, 1450.0, 1470.0, 1520.0})
    EXPECT_NEAR(eos.density(eos.pressure(real(rho))), rho, 1e-9 * rho);
  const double e = 1e-4;
  const double slope = (eos.pressure(real(1450 + e)) - eos.pressure(real(1450 - e))) / (2 * e);
  EXPECT_NEAR(slope, 25.0 * 25.0, 1e-6 * 625);
  EXPECT_EQ(eos.pressure(1450), 0);
  EXPECT_NEAR(minimum_sound_speed(0.5, 0.3, 9.81), 10 * std::sqrt(9.81 * 0.3), 1e-12);
  EXPECT_NEAR(minimum_sound_speed(3.0, 0.3, 9.81), 30.0, 1e-12);
}

TEST(SphDensityDiffusion, VanishesOnTheHydrostaticProfileAndDiffusesADeparture) {
  // Particle i in a lattice whose densities follow the hydrostatic profile: Fourtakas' term is
  // zero to round-off; with a bump at i it pulls i back toward its neighbours.
  const double dp = 0.01, h = 1.5 * dp, rho0 = 1000, c0 = 20;
  const WendlandKernel k = WendlandKernel::with_smoothing_length(h);
  const TaitEquationOfState eos = TaitEquationOfState::make(rho0, c0, 7);
  const Vec3 g{0, real(-9.81), 0};
  auto rho_h = [&](Vec3 x) { return eos.density(real(rho0) * dot(g, x - Vec3{0, 1, 0})); };
  const Vec3 xi{0, real(0.5), 0};
  const double mass = rho0 * dp * dp * dp, delta_h_c0 = 0.1 * h * c0, eta2 = 0.01 * h * h;
  for (double bump : {0.0, 1.0}) {
    double d = 0;
    for (int a = -4; a <= 4; ++a)
      for (int b = -4; b <= 4; ++b)
        for (int c = -4; c <= 4; ++c) {
          if (a == 0 && b == 0 && c == 0)
            continue;
          const Vec3 xj = xi + Vec3{real(a * dp), real(b * dp), real(c * dp)};
          const Vec3 r = xi - xj;
          const real r2 = norm2(r);
          const real rho_i = real(rho_h(xi) + bump), rho_j = rho_h(xj);
          d += fourtakas_density_diffusion(real(delta_h_c0), eos, real(mass), rho_i, rho_j,
                                           eos.pressure(rho_i), eos.pressure(rho_j), r, r2,
                                           k.gradient_factor(r2), real(eta2), g);
        }
    if (bump == 0)
      EXPECT_NEAR(d, 0.0, 1e-9 * rho0 * c0 / h);  // exact on Tait's hydrostatic profile
    else
      EXPECT_LT(d, -0.1 * c0 / h);  // a density above the neighbours' decreases
  }
}

TEST(SphViscosity, LaminarTermRecoversTheLaplacianOfAShearProfile) {
  // u = (y^2, 0, 0) on a lattice: Morris' sum gives nu lap u = 2 nu in x.
  const double dp = 0.001, h = 1.5 * dp, rho = 1000, mu = 0.5;
  const WendlandKernel k = WendlandKernel::with_smoothing_length(h);
  const double mass = rho * dp * dp * dp, eta2 = 0.01 * h * h;
  const Vec3 xi{0, real(0.01), 0};
  Vec3 a{0, 0, 0};
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      for (int l = -4; l <= 4; ++l) {
        if (i == 0 && j == 0 && l == 0)
          continue;
        const Vec3 xj = xi + Vec3{real(i * dp), real(j * dp), real(l * dp)};
        const Vec3 r = xi - xj;
        const real r2 = norm2(r);
        const Vec3 v_ij{xi.y * xi.y - xj.y * xj.y, 0, 0};
        a += morris_laminar_viscosity(real(mu), real(mu), real(mass), real(rho), real(rho), v_ij,
                                      r2, k.gradient_factor(r2), real(eta2));
      }
  EXPECT_NEAR(a.x, 2 * mu / rho, 0.012 * 2 * mu / rho);
  EXPECT_NEAR(a.y, 0.0, 1e-9);
}

TEST(SphViscosity, HerschelBulkleyLimits) {
  const HerschelBulkleyViscosity newtonian{real(0.02), 1, 0, 100, 1000};
  EXPECT_TRUE(newtonian.newtonian());
  EXPECT_DOUBLE_EQ(newtonian.at(0.0), 0.02);
  EXPECT_DOUBLE_EQ(newtonian.at(500.0), 0.02);
  const HerschelBulkleyViscosity bingham{real(0.02), 1, real(5), 100, 1000};
  EXPECT_NEAR(bingham.at(1000.0), 0.02 + 5.0 / 1000.0, 1e-9);  // (1 - e^-1e5) = 1
  EXPECT_NEAR(bingham.at(0.0), 0.02 + 5.0 * 100, 1e-6);        // tau_y m at rest
  const HerschelBulkleyViscosity thinning{real(0.3), real(0.5), 0, 100, 1000};
  EXPECT_NEAR(thinning.at(100.0), 0.3 / 10, 1e-9);
  const HerschelBulkleyViscosity capped{real(0.02), 1, real(50), 1000, 10};
  EXPECT_DOUBLE_EQ(capped.at(0.0), 10.0);
}

/// The message of make_sph_fluid's error for a setup, or "" if it builds.
std::string setup_error(const SphFluidSetup& s) {
  try {
    make_sph_fluid(s, execution::Backend::cpu);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SphFluidSetupChecks, BadInputIsRefusedNamingTheParameter) {
  const SphFluidSetup good = test::periodic_layer(0.01, 10, 0.1, false);
  EXPECT_EQ(setup_error(good), "");

  SphFluidSetup s = good;
  s.sound_speed = 2;  // below 10 sqrt(g H) = 9.9 m/s
  EXPECT_NE(setup_error(s).find("SphFluidSetup.sound_speed = 2 (allowed: >= 9.9"),
            std::string::npos)
      << setup_error(s);

  s = good;
  s.position.push_back(Vec3{real(0.05), real(-0.015), real(0.05)});  // below the floor
  EXPECT_NE(setup_error(s).find("lies behind wall triangle"), std::string::npos) << setup_error(s);

  s = good;
  s.wall_layers = 2;  // 2 dp < 2h = 3 dp
  EXPECT_NE(setup_error(s).find("SphFluidSetup.wall_layers = 2 (allowed: layers covering"),
            std::string::npos)
      << setup_error(s);

  s = good;
  s.domain_max.x = real(0.08);  // under three supports of 2h = 0.03 m along a periodic axis
  EXPECT_NE(setup_error(s).find("domain_max.x - domain_min.x"), std::string::npos)
      << setup_error(s);

  s = good;
  s.time_step = 1.0;
  EXPECT_NE(setup_error(s).find("SphFluidSetup.time_step = 1 (allowed: up to the stable"),
            std::string::npos)
      << setup_error(s);

  s = good;
  s.smoothing_ratio = 3;
  EXPECT_NE(setup_error(s).find("SphFluidSetup.smoothing_ratio = 3 (allowed: 1 to 2)"),
            std::string::npos)
      << setup_error(s);
}

TEST(SphWallParticles, LayersBehindAFloorAndTheStepLimits) {
  const SphFluidSetup s = test::periodic_layer(0.01, 10, 0.1, false);
  const std::vector<SphWallBinding> walls = sample_sph_wall_particles(s);
  EXPECT_EQ(walls.size(), std::size_t(10 * 10 * 3));  // three layers under a 10 x 10 floor
  for (const SphWallBinding& b : walls) {
    EXPECT_LT(b.offset.z, 0);
    EXPECT_GT(b.offset.z, -0.03 - 1e-12);
  }
  const SphTimeStep t = sph_time_step(s);
  EXPECT_NEAR(t.depth, 0.1, 1e-9);
  EXPECT_NEAR(t.sound_speed, 10 * std::sqrt(9.81 * 0.1), 1e-9);
  EXPECT_NEAR(t.acoustic, 0.2 * 0.015 / t.sound_speed, 1e-12);
  EXPECT_DOUBLE_EQ(t.chosen, std::min({t.acoustic, t.force, t.viscous}));
}

}  // namespace
}  // namespace tumbler::charge
