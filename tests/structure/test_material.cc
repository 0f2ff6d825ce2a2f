// Unit tests of the liner's material laws (structure/hyperelastic_material.h), the tensor and
// dual-number helpers they are built on, and the parameter checks.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tumbler/structure/dual_number.h"
#include "tumbler/structure/hyperelastic_material.h"
#include "tumbler/structure/mat3.h"

namespace tumbler::structure {
namespace {

// ---------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------

double max_abs(const Mat3& A) {
  double m = 0;
  for (double x : A.m)
    m = std::max(m, std::abs(x));
  return m;
}

double max_abs_diff(const Mat3& A, const Mat3& B) {
  return max_abs(A - B);
}

double frobenius(const Mat3& A) {
  return std::sqrt(double_contraction(A, A));
}

MaterialConstants blatz_ko(double f, double nu, double mu = 1.5e6) {
  MaterialParameters p = mat007_rubber(mu);
  p.blatz_ko_f = f;
  p.poisson_ratio = nu;
  return make_constants(p);
}

MaterialConstants neo_hookean(double nu, double mu = 1.5e6) {
  MaterialParameters p = mat007_rubber(mu);
  p.model = MaterialModel::neo_hookean;
  p.poisson_ratio = nu;
  return make_constants(p);
}

struct NamedMaterial {
  std::string name;
  MaterialConstants c;
};

/// Every law, Blatz-Ko with the presets and a general f.
std::vector<NamedMaterial> all_materials() {
  return {
      {"blatz-ko f=1 nu=0.463 (MAT_007)", make_constants(mat007_rubber(1.5e6))},
      {"blatz-ko f=0 nu=0.25 (foam)", make_constants(blatz_ko_foam(1.5e6))},
      {"blatz-ko f=0 nu=0.463", blatz_ko(0.0, 0.463)},
      {"blatz-ko f=0.3 nu=0.463", blatz_ko(0.3, 0.463)},
      {"blatz-ko f=0.3 nu=0.1", blatz_ko(0.3, 0.1)},
      {"neo-hookean nu=0.463", neo_hookean(0.463)},
      {"neo-hookean nu=-0.3", neo_hookean(-0.3)},
      {"linear elastic steel", make_constants(steel())},
  };
}

/// A general non-symmetric deformation gradient, scaled so that det F = target.
Mat3 general_F(double target_det) {
  const Mat3 G{{1.10, 0.23, -0.12, 0.17, 0.94, 0.31, -0.06, 0.13, 1.21}};
  const double s = std::cbrt(target_det / determinant(G));
  return s * G;
}

/// Rotation by `angle` about the unit vector along (ax, ay, az) (Rodrigues).
Mat3 rotation(double ax, double ay, double az, double angle) {
  const double n = std::sqrt(ax * ax + ay * ay + az * az);
  ax /= n;
  ay /= n;
  az /= n;
  const Mat3 K{{0, -az, ay, az, 0, -ax, -ay, ax, 0}};
  return identity() + std::sin(angle) * K + (1 - std::cos(angle)) * (K * K);
}

Mat3 stress(const MaterialConstants& c, const Mat3& F) {
  Mat3 P;
  EXPECT_TRUE(first_piola(c, F, &P));
  return P;
}

double energy(const MaterialConstants& c, const Mat3& F) {
  double W = 0;
  EXPECT_TRUE(strain_energy(c, F, &W));
  return W;
}

// ---------------------------------------------------------------------------------------
// Homogeneous uniaxial stress with free lateral faces.
//
// F = diag(lambda, t, t), J = lambda t^2. With the stresses of first_piola:
//   f-part:     P22 = mu (t - J^(-2 beta) / t) = 0  <=>  t^2 = (lambda t^2)^(-2 beta)
//               <=>  t^(2 + 4 beta) = lambda^(-2 beta)  <=>  t = lambda^(-beta / (1 + 2 beta))
//               = lambda^(-nu), since beta / (1 + 2 beta) = nu. Then J^(-2 beta) = t^2 and
//               P11 = mu (lambda - t^2 / lambda) = mu (lambda - lambda^(-2 nu - 1)).
//   (1-f)-part: P22 = mu (J^(2 beta) / t - t^-3) = 0  <=>  (lambda t^2)^(2 beta) = t^-2
//               <=>  the same t = lambda^(-nu), for any nu (not only 1/4). Then
//               J^(2 beta) = t^-2 = lambda^(2 nu) and P11 = mu (lambda^(2 nu - 1) - lambda^-3),
//               which is mu (lambda^(-1/2) - lambda^-3) at nu = 1/4 (closed_forms.md).
// Both parts vanish laterally at the same t, so for any f the lateral stretch is lambda^(-nu)
// and P11 = f (f-part) + (1 - f) ((1-f)-part).
// ---------------------------------------------------------------------------------------

struct UniaxialSolution {
  double t;         // lateral stretch
  double P11, P22;  // nominal stresses
  int iterations;
  bool converged;
};

/// Newton on P22(t) = 0 with the law's own tangent, dP22/dt = (A : diag(0, 1, 1))_22, and a
/// backtracking line search on |P22|: with nu = 0.463, beta = 6.3 and P22 grows like t^(-4 beta)
/// below the root, so a full step from t = 1 overshoots into that wall and plain Newton crawls.
UniaxialSolution solve_uniaxial(const MaterialConstants& c, double lambda) {
  UniaxialSolution s{1.0, 0, 0, 0, false};
  const Mat3 H = diagonal(0.0, 1.0, 1.0);
  auto lateral = [&](double t, double* P22) {
    Mat3 P;
    if (!first_piola(c, diagonal(lambda, t, t), &P))
      return false;
    *P22 = P(1, 1);
    return true;
  };
  double r = 0;
  if (!lateral(s.t, &r))
    return s;
  for (s.iterations = 0; s.iterations < 100; ++s.iterations) {
    Mat3 dP;
    if (!stress_derivative(c, diagonal(lambda, s.t, s.t), H, &dP))
      return s;
    const double dt = -r / dP(1, 1);
    double alpha = 1, r_new = 0;
    while (alpha > 1e-6 && (!lateral(s.t + alpha * dt, &r_new) || std::abs(r_new) >= std::abs(r))) {
      alpha *= 0.5;
    }
    // Past round-off no step lowers |P22|: the root is found.
    if (alpha <= 1e-6 || std::abs(alpha * dt) < 1e-15 * s.t) {
      s.converged = true;
      break;
    }
    s.t += alpha * dt;
    r = r_new;
  }
  Mat3 P = zero<double>();
  if (!first_piola(c, diagonal(lambda, s.t, s.t), &P))
    s.converged = false;
  s.P11 = P(0, 0);
  s.P22 = P(1, 1);
  return s;
}

const double kStretches[] = {0.7, 0.9, 1.2, 1.5, 2.0};

TEST(UniaxialStress, BlatzKoRubberLateralStretchAndNominalStress) {
  const double mu = 1.5e6, nu = 0.463;
  const MaterialConstants c = blatz_ko(1.0, nu, mu);
  for (double lambda : kStretches) {
    SCOPED_TRACE("lambda = " + std::to_string(lambda));
    const UniaxialSolution s = solve_uniaxial(c, lambda);
    ASSERT_TRUE(s.converged);
    EXPECT_LT(s.iterations, 30);
    const double t = std::pow(lambda, -nu);
    const double P11 = mu * (lambda - std::pow(lambda, -2 * nu - 1));
    EXPECT_NEAR(s.t, t, 1e-8 * t);
    EXPECT_NEAR(s.P11, P11, 1e-8 * std::abs(P11));
    EXPECT_LT(std::abs(s.P22), 1e-8 * std::abs(P11));
  }
}

TEST(UniaxialStress, BlatzKoFoamLateralStretchAndNominalStress) {
  const double mu = 1.5e6, nu = 0.25;
  const MaterialConstants c = blatz_ko(0.0, nu, mu);
  for (double lambda : kStretches) {
    SCOPED_TRACE("lambda = " + std::to_string(lambda));
    const UniaxialSolution s = solve_uniaxial(c, lambda);
    ASSERT_TRUE(s.converged);
    const double t = std::pow(lambda, -0.25);
    const double P11 = mu * (std::pow(lambda, -0.5) - std::pow(lambda, -3.0));
    EXPECT_NEAR(s.t, t, 1e-8 * t);
    EXPECT_NEAR(s.P11, P11, 1e-8 * std::abs(P11));
    EXPECT_LT(std::abs(s.P22), 1e-8 * std::abs(P11));
  }
}

// The f = 0 closed form holds for every nu (derivation above), not only the foam's 1/4.
TEST(UniaxialStress, BlatzKoFZeroAnyPoissonRatio) {
  const double mu = 1.5e6, nu = 0.463;
  const MaterialConstants c = blatz_ko(0.0, nu, mu);
  for (double lambda : kStretches) {
    SCOPED_TRACE("lambda = " + std::to_string(lambda));
    const UniaxialSolution s = solve_uniaxial(c, lambda);
    ASSERT_TRUE(s.converged);
    const double t = std::pow(lambda, -nu);
    const double P11 = mu * (std::pow(lambda, 2 * nu - 1) - std::pow(lambda, -3.0));
    EXPECT_NEAR(s.t, t, 1e-8 * t);
    EXPECT_NEAR(s.P11, P11, 1e-8 * std::abs(P11));
  }
}

TEST(UniaxialStress, BlatzKoGeneralFConvergesToFreeLateralFaces) {
  const double mu = 1.5e6;
  for (double f : {0.3, 0.75}) {
    for (double nu : {0.1, 0.463}) {
      const MaterialConstants c = blatz_ko(f, nu, mu);
      for (double lambda : kStretches) {
        SCOPED_TRACE("f = " + std::to_string(f) + ", nu = " + std::to_string(nu) +
                     ", lambda = " + std::to_string(lambda));
        const UniaxialSolution s = solve_uniaxial(c, lambda);
        ASSERT_TRUE(s.converged);
        EXPECT_LT(std::abs(s.P22), 1e-9 * mu);
        // The f-weighted closed form (derivation above).
        const double t = std::pow(lambda, -nu);
        const double P11 = mu * (f * (lambda - std::pow(lambda, -2 * nu - 1)) +
                                 (1 - f) * (std::pow(lambda, 2 * nu - 1) - std::pow(lambda, -3.0)));
        EXPECT_NEAR(s.t, t, 1e-8 * t);
        EXPECT_NEAR(s.P11, P11, 1e-8 * std::abs(P11));
      }
    }
  }
}

// MAT_007's Cauchy stress as LS-DYNA documents it: sigma = mu (b / J - J^(-1/(1 - 2 nu)) I).
TEST(BlatzKo, RubberCauchyStressMatchesMat007Form) {
  const double mu = 1.2e6, nu = 0.463;
  const MaterialConstants c = make_constants(mat007_rubber(mu));
  for (double det : {1.3, 0.6}) {
    const Mat3 F = general_F(det);
    const double J = determinant(F);
    const Mat3 expected =
        mu * ((1 / J) * (F * transpose(F)) - std::pow(J, -1 / (1 - 2 * nu)) * identity());
    const Mat3 sigma = cauchy_stress(stress(c, F), F);
    EXPECT_LT(max_abs_diff(sigma, expected), 1e-12 * max_abs(expected)) << "det F = " << det;
  }
}

// ---------------------------------------------------------------------------------------
// Reference configuration and small strain
// ---------------------------------------------------------------------------------------

TEST(ReferenceConfiguration, StressAndEnergyVanish) {
  for (const auto& [name, c] : all_materials()) {
    SCOPED_TRACE(name);
    const Mat3 P = stress(c, identity());
    EXPECT_LT(max_abs(P), 1e-9 * c.mu);
    EXPECT_LT(std::abs(energy(c, identity())), 1e-9 * c.mu);
  }
}

// At F = I + eps G every law must reduce to linear elasticity with the given shear modulus
// and Poisson's ratio: P / eps -> lambda tr(sym G) I + 2 mu sym G, lambda = 2 mu nu / (1 - 2 nu).
TEST(SmallStrain, EveryLawIsLinearElasticityWithTheGivenMuAndNu) {
  const double eps = 1e-7;
  const Mat3 G{{0.3, -1.1, 0.4, 0.7, -0.5, 0.9, -0.2, 0.6, 1.3}};
  const Mat3 symG = symmetric_part(G);
  const Mat3 F = identity() + eps * G;
  for (const auto& [name, c] : all_materials()) {
    SCOPED_TRACE(name);
    // lambda from the user's nu, not from the constants, so a wrong c.lambda is caught too.
    const double nu = c.beta / (1 + 2 * c.beta);
    const double lambda = 2 * c.mu * nu / (1 - 2 * nu);
    const Mat3 expected = lambda * trace(symG) * identity() + 2 * c.mu * symG;
    const Mat3 P = (1 / eps) * stress(c, F);
    EXPECT_LT(max_abs_diff(P, expected), 1e-5 * max_abs(expected));
  }
  // The same through the user-facing parameters: nu recovered above must be the one given.
  EXPECT_NEAR(blatz_ko(1.0, 0.463).beta / (1 + 2 * blatz_ko(1.0, 0.463).beta), 0.463, 1e-15);
  EXPECT_NEAR(make_constants(steel()).lambda, 2 * steel().shear_modulus * 0.3 / 0.4, 1e-3);
}

TEST(SmallStrain, PWaveModulusIsLambdaPlusTwoMu) {
  const MaterialConstants c = make_constants(steel());
  const double E = 210e9, nu = 0.3;
  // M = E (1 - nu) / ((1 + nu)(1 - 2 nu)) for an isotropic linear solid.
  const double M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  EXPECT_NEAR(p_wave_modulus(c), M, 1e-12 * M);
  const MaterialConstants r = make_constants(mat007_rubber(1.2e6));
  EXPECT_NEAR(p_wave_modulus(r), 1.2e6 * (2 + 2 * 0.463 / (1 - 2 * 0.463)), 1e-6);
}

// ---------------------------------------------------------------------------------------
// Tangent
// ---------------------------------------------------------------------------------------

std::vector<NamedMaterial> tangent_materials() {
  std::vector<NamedMaterial> v = all_materials();
  for (double f : {0.0, 0.3, 1.0}) {
    v.push_back({"blatz-ko f=" + std::to_string(f) + " nu=0.3", blatz_ko(f, 0.3)});
  }
  return v;
}

TEST(Tangent, MatchesCentralDifferencesOfTheStress) {
  for (double det : {1.3, 0.6}) {
    const Mat3 F = general_F(det);
    ASSERT_NEAR(determinant(F), det, 1e-12);
    const double h = 1e-6 * frobenius(F);
    for (const auto& [name, c] : tangent_materials()) {
      SCOPED_TRACE(name + ", det F = " + std::to_string(det));
      double A[81];
      ASSERT_TRUE(tangent(c, F, A));
      double fd[81];
      for (int kl = 0; kl < 9; ++kl) {
        Mat3 Fp = F, Fm = F;
        Fp.m[kl] += h;
        Fm.m[kl] -= h;
        const Mat3 dP = (0.5 / h) * (stress(c, Fp) - stress(c, Fm));
        for (int ij = 0; ij < 9; ++ij)
          fd[9 * ij + kl] = dP.m[ij];
      }
      double scale = 0, err = 0;
      for (int a = 0; a < 81; ++a) {
        scale = std::max(scale, std::abs(A[a]));
        err = std::max(err, std::abs(A[a] - fd[a]));
      }
      EXPECT_GT(scale, 0.1 * c.mu);
      EXPECT_LT(err, 1e-6 * scale);
    }
  }
}

TEST(Tangent, HasMajorSymmetry) {
  for (double det : {1.3, 0.6}) {
    const Mat3 F = general_F(det);
    for (const auto& [name, c] : tangent_materials()) {
      SCOPED_TRACE(name + ", det F = " + std::to_string(det));
      double A[81];
      ASSERT_TRUE(tangent(c, F, A));
      double scale = 0, asym = 0;
      for (int a = 0; a < 9; ++a) {
        for (int b = 0; b < 9; ++b) {
          scale = std::max(scale, std::abs(A[9 * a + b]));
          asym = std::max(asym, std::abs(A[9 * a + b] - A[9 * b + a]));
        }
      }
      EXPECT_LT(asym, 1e-10 * scale);
    }
  }
}

TEST(Tangent, StressDerivativeIsTangentContractedWithDirection) {
  const Mat3 H{{0.4, -0.3, 0.8, 0.1, -0.9, 0.2, 0.7, 0.5, -0.6}};
  for (double det : {1.3, 0.6}) {
    const Mat3 F = general_F(det);
    for (const auto& [name, c] : tangent_materials()) {
      SCOPED_TRACE(name + ", det F = " + std::to_string(det));
      double A[81];
      ASSERT_TRUE(tangent(c, F, A));
      Mat3 AH{};
      for (int ij = 0; ij < 9; ++ij) {
        for (int kl = 0; kl < 9; ++kl)
          AH.m[ij] += A[9 * ij + kl] * H.m[kl];
      }
      Mat3 dP;
      ASSERT_TRUE(stress_derivative(c, F, H, &dP));
      EXPECT_LT(max_abs_diff(dP, AH), 1e-12 * max_abs(AH));
    }
  }
}

// ---------------------------------------------------------------------------------------
// Energy consistency, objectivity
// ---------------------------------------------------------------------------------------

TEST(Energy, StressIsTheGradientOfTheEnergy) {
  for (double det : {1.3, 0.6}) {
    const Mat3 F = general_F(det);
    const double h = 1e-6 * frobenius(F);
    for (const auto& [name, c] : tangent_materials()) {
      SCOPED_TRACE(name + ", det F = " + std::to_string(det));
      const Mat3 P = stress(c, F);
      Mat3 dW;
      for (int kl = 0; kl < 9; ++kl) {
        Mat3 Fp = F, Fm = F;
        Fp.m[kl] += h;
        Fm.m[kl] -= h;
        dW.m[kl] = (energy(c, Fp) - energy(c, Fm)) / (2 * h);
      }
      EXPECT_GT(max_abs(P), 0.01 * c.mu);
      EXPECT_LT(max_abs_diff(P, dW), 1e-6 * max_abs(P));
    }
  }
}

TEST(Energy, EnergyWorksOnDuals) {
  // d/ds W(F + s H) at s = 0 is P : H.
  const Mat3 F = general_F(0.8);
  const Mat3 H{{0.4, -0.3, 0.8, 0.1, -0.9, 0.2, 0.7, 0.5, -0.6}};
  for (const auto& [name, c] : tangent_materials()) {
    SCOPED_TRACE(name);
    Dual<double> W;
    ASSERT_TRUE(strain_energy(c, make_dual(F, H), &W));
    EXPECT_NEAR(W.v, energy(c, F), 1e-12 * std::abs(W.v));
    const double PH = double_contraction(stress(c, F), H);
    EXPECT_NEAR(W.d, PH, 1e-11 * std::abs(PH));
  }
}

TEST(Objectivity, RotatingTheDeformationRotatesTheStress) {
  const Mat3 Q = rotation(1, 2, 3, 0.7);
  ASSERT_LT(max_abs_diff(transpose(Q) * Q, identity()), 1e-15);
  for (double det : {1.3, 0.6}) {
    const Mat3 F = general_F(det);
    for (const auto& [name, c] : tangent_materials()) {
      SCOPED_TRACE(name + ", det F = " + std::to_string(det));
      const Mat3 P = stress(c, F);
      const Mat3 PQ = stress(c, Q * F);
      EXPECT_LT(max_abs_diff(PQ, Q * P), 1e-12 * max_abs(P));
      EXPECT_NEAR(energy(c, Q * F), energy(c, F), 1e-12 * std::abs(energy(c, F)));
      const Mat3 sigma = cauchy_stress(P, F);
      EXPECT_LT(max_abs_diff(sigma, transpose(sigma)), 1e-12 * max_abs(sigma));
    }
  }
}

// ---------------------------------------------------------------------------------------
// Inverted elements
// ---------------------------------------------------------------------------------------

TEST(InvertedElement, EveryEvaluationReportsFailure) {
  const Mat3 reflection = diagonal(-1.0, 1.0, 1.0);
  const Mat3 inverted = -general_F(1.3);
  for (const auto& [name, c] : tangent_materials()) {
    for (const Mat3& F : {reflection, zero(), inverted}) {
      SCOPED_TRACE(name + ", det F = " + std::to_string(determinant(F)));
      Mat3 P, dP;
      double W = 0, A[81];
      EXPECT_FALSE(first_piola(c, F, &P));
      EXPECT_FALSE(strain_energy(c, F, &W));
      EXPECT_FALSE(stress_derivative(c, F, identity(), &dP));
      EXPECT_FALSE(tangent(c, F, A));
      Mat3T<Dual<double>> Pd;
      EXPECT_FALSE(first_piola(c, make_dual(F, identity()), &Pd));
    }
  }
}

// ---------------------------------------------------------------------------------------
// Parameter checks
// ---------------------------------------------------------------------------------------

/// Runs check_material(p, "Rubber") and returns the error it throws; fails if none.
MaterialError expect_error(const MaterialParameters& p) {
  try {
    check_material(p, "Rubber");
  } catch (const MaterialError& e) {
    return e;
  }
  ADD_FAILURE() << "check_material accepted the parameters";
  return MaterialError("", "");
}

void expect_message(const MaterialError& e,
                    const std::string& parameter,
                    const std::string& value,
                    const std::string& range) {
  EXPECT_EQ(e.parameter(), parameter);
  const std::string what = e.what();
  EXPECT_NE(what.find(parameter), std::string::npos) << what;
  EXPECT_NE(what.find("= " + value + " "), std::string::npos) << what;
  EXPECT_NE(what.find(range), std::string::npos) << what;
}

TEST(CheckMaterial, RejectsBadPoissonRatios) {
  MaterialParameters p = mat007_rubber(1.2e6);
  p.poisson_ratio = 0.5;
  expect_message(expect_error(p), "Rubber/Poisson's ratio", "0.5", "(0, 0.5)");
  p.poisson_ratio = 0.6;
  expect_message(expect_error(p), "Rubber/Poisson's ratio", "0.6", "(0, 0.5)");
  p.poisson_ratio = 0.0;  // beta = 0 divides the Blatz-Ko energy
  expect_message(expect_error(p), "Rubber/Poisson's ratio", "0", "(0, 0.5)");
  p.poisson_ratio = 0.463;
  p.model = MaterialModel::neo_hookean;
  p.poisson_ratio = -1.0;
  expect_message(expect_error(p), "Rubber/Poisson's ratio", "-1", "(-1, 0.5)");
  p.poisson_ratio = 0.5;
  expect_message(expect_error(p), "Rubber/Poisson's ratio", "0.5", "(-1, 0.5)");
  p.model = MaterialModel::linear_elastic;
  expect_message(expect_error(p), "Rubber/Poisson's ratio", "0.5", "(-1, 0.5)");
  // nu = 0 is fine for the laws whose lambda it only zeroes.
  p.poisson_ratio = 0.0;
  EXPECT_NO_THROW(check_material(p, "Rubber"));
  p.model = MaterialModel::neo_hookean;
  p.poisson_ratio = -0.5;
  EXPECT_NO_THROW(check_material(p, "Rubber"));
}

TEST(CheckMaterial, RejectsBadShearModulusFAndDensity) {
  MaterialParameters p = mat007_rubber(0.0);
  expect_message(expect_error(p), "Rubber/Shear modulus", "0", "(0, inf)");
  p.shear_modulus = std::nan("");
  expect_message(expect_error(p), "Rubber/Shear modulus", "nan", "(0, inf)");
  p.shear_modulus = 1.2e6;
  p.blatz_ko_f = 1.5;
  expect_message(expect_error(p), "Rubber/Blatz-Ko f", "1.5", "[0, 1]");
  p.blatz_ko_f = -0.1;
  expect_message(expect_error(p), "Rubber/Blatz-Ko f", "-0.1", "[0, 1]");
  p.blatz_ko_f = 0.5;
  p.density = -1;
  expect_message(expect_error(p), "Rubber/Density", "-1", "(0, inf)");
  // f does not matter to the other laws.
  p = steel();
  p.blatz_ko_f = 7;
  EXPECT_NO_THROW(check_material(p, "Insert"));
}

TEST(CheckMaterial, NamesTheFirstBadValueAndMakeConstantsChecks) {
  MaterialParameters p = mat007_rubber(-5);
  p.density = 0;
  EXPECT_EQ(expect_error(p).parameter(), "Rubber/Shear modulus");
  try {
    make_constants(p);
    ADD_FAILURE() << "make_constants accepted a negative shear modulus";
  } catch (const MaterialError& e) {
    EXPECT_EQ(e.parameter(), "Material/Shear modulus");
  }
  p.model = static_cast<MaterialModel>(42);
  EXPECT_EQ(expect_error(p).parameter(), "Rubber/Model");
}

TEST(CheckMaterial, AcceptsThePresets) {
  EXPECT_NO_THROW(check_material(mat007_rubber(1.2e6), "Rubber"));
  EXPECT_NO_THROW(check_material(blatz_ko_foam(1e5), "Foam"));
  EXPECT_NO_THROW(check_material(steel(), "Insert"));
  EXPECT_NO_THROW(check_material(MaterialParameters{}, "Rubber"));
}

TEST(ModelNames, RoundTripThroughTheCaseFileSpelling) {
  EXPECT_STREQ(to_string(MaterialModel::blatz_ko), "blatz-ko");
  EXPECT_STREQ(to_string(MaterialModel::neo_hookean), "neo-hookean");
  EXPECT_STREQ(to_string(MaterialModel::linear_elastic), "linear elastic");
  for (MaterialModel m :
       {MaterialModel::blatz_ko, MaterialModel::neo_hookean, MaterialModel::linear_elastic}) {
    EXPECT_EQ(parse_material_model(to_string(m), "Rubber"), m);
  }
  EXPECT_EQ(parse_material_model(" Blatz_Ko ", "Rubber"), MaterialModel::blatz_ko);
  EXPECT_EQ(parse_material_model("linear_elastic", "Rubber"), MaterialModel::linear_elastic);
  try {
    parse_material_model("mooney-rivlin", "Rubber");
    ADD_FAILURE() << "an unknown model was accepted";
  } catch (const MaterialError& e) {
    EXPECT_EQ(e.parameter(), "Rubber/Model");
    EXPECT_NE(std::string(e.what()).find("mooney-rivlin"), std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------
// Presets
// ---------------------------------------------------------------------------------------

TEST(Presets, Mat007RubberFoamAndSteel) {
  const MaterialParameters r = mat007_rubber(1.2e6);
  EXPECT_EQ(r.model, MaterialModel::blatz_ko);
  EXPECT_EQ(r.blatz_ko_f, 1.0);
  EXPECT_EQ(r.poisson_ratio, 0.463);
  EXPECT_EQ(r.shear_modulus, 1.2e6);
  EXPECT_EQ(r.density, 1150.0);
  const MaterialParameters foam = blatz_ko_foam(1.2e6);
  EXPECT_EQ(foam.model, MaterialModel::blatz_ko);
  EXPECT_EQ(foam.blatz_ko_f, 0.0);
  EXPECT_EQ(foam.poisson_ratio, 0.25);
  EXPECT_EQ(foam.shear_modulus, 1.2e6);
  const MaterialParameters s = steel();
  EXPECT_EQ(s.model, MaterialModel::linear_elastic);
  EXPECT_EQ(s.poisson_ratio, 0.3);
  EXPECT_NEAR(2 * s.shear_modulus * (1 + s.poisson_ratio), 210e9, 1e-3);
  EXPECT_EQ(s.density, 7850.0);
}

// At nu = 1/4, beta = 1/2 and I3^beta = sqrt(I3): the f = 0 energy
// (mu/2)[(I2/I3 - 3) + 2 (sqrt(I3) - 1)] is the classic (mu/2)(I2/I3 + 2 sqrt(I3) - 5).
// I2 is computed here from its definition, independent of the tr C^-1 the law uses.
TEST(Presets, FoamEnergyIsTheClassicBlatzKoFoamForm) {
  const double mu = 1.2e6;
  const MaterialConstants c = make_constants(blatz_ko_foam(mu));
  for (double det : {1.3, 0.6}) {
    const Mat3 F = general_F(det);
    const Mat3 C = transpose(F) * F;
    const double I2 = 0.5 * (trace(C) * trace(C) - trace(C * C));
    const double I3 = determinant(C);
    const double expected = 0.5 * mu * (I2 / I3 + 2 * std::sqrt(I3) - 5);
    EXPECT_NEAR(energy(c, F), expected, 1e-12 * std::abs(expected)) << "det F = " << det;
    // S = mu (J C^-1 - C^-2), the closed_forms.md foam stress.
    const double J = determinant(F);
    const Mat3 Ci = inverse(C, I3);
    const Mat3 S = mu * (J * Ci - Ci * Ci);
    const Mat3 P = stress(c, F);
    EXPECT_LT(max_abs_diff(P, F * S), 1e-12 * max_abs(P));
  }
}

// ---------------------------------------------------------------------------------------
// von Mises, tensors, duals
// ---------------------------------------------------------------------------------------

TEST(VonMises, UniaxialPressureAndShear) {
  EXPECT_NEAR(von_mises(diagonal(-3e6, 0.0, 0.0)), 3e6, 1e-6);
  EXPECT_NEAR(von_mises(diagonal(2.5e6, 0.0, 0.0)), 2.5e6, 1e-6);
  EXPECT_NEAR(von_mises(diagonal(-4e6, -4e6, -4e6)), 0.0, 1e-6);
  const double tau = 1e6;
  EXPECT_NEAR(von_mises(Mat3{{0, tau, 0, tau, 0, 0, 0, 0, 0}}), std::sqrt(3.0) * tau, 1e-6);
}

TEST(Mat3, AlgebraIdentities) {
  const Mat3 A = general_F(1.3);
  const Mat3 B{{0.4, -0.3, 0.8, 0.1, -0.9, 0.2, 0.7, 0.5, -0.6}};
  const double det = determinant(A);
  EXPECT_NEAR(det, 1.3, 1e-12);
  EXPECT_LT(max_abs_diff(inverse(A, det) * A, identity()), 1e-14);
  EXPECT_LT(max_abs_diff(A * inverse(A, det), identity()), 1e-14);
  EXPECT_LT(max_abs_diff(cofactor(A), det * transpose(inverse(A, det))), 1e-14);
  EXPECT_NEAR(determinant(A * B), det * determinant(B), 1e-14);
  EXPECT_NEAR(double_contraction(A, B), trace(transpose(A) * B), 1e-14);
  EXPECT_NEAR(trace(deviator(A)), 0.0, 1e-15);
  EXPECT_LT(max_abs_diff(deviator(A) + (trace(A) / 3) * identity(), A), 1e-15);
  EXPECT_EQ((A * B)(0, 1), A(0, 0) * B(0, 1) + A(0, 1) * B(1, 1) + A(0, 2) * B(2, 1));
  EXPECT_EQ(transpose(A)(2, 0), A(0, 2));
  EXPECT_EQ(max_abs(zero()), 0.0);
}

TEST(DualNumber, DerivativesOfElementaryFunctions) {
  const double x = 1.7;
  const Dual<double> X{x, 1.0};
  // f(x) = x^2.5 exp(x) / sqrt(x) + ln(x) - 3 / x + (2 - x) x
  const Dual<double> F = pow(X, 2.5) * exp(X) / sqrt(X) + log(X) - 3.0 / X + (2.0 - X) * X;
  const double f =
      std::pow(x, 2.5) * std::exp(x) / std::sqrt(x) + std::log(x) - 3 / x + (2 - x) * x;
  // f'(x) = (2 x + x^2) e^x + 1/x + 3/x^2 + 2 - 2x  (x^2.5 / sqrt x = x^2)
  const double df = (2 * x + x * x) * std::exp(x) + 1 / x + 3 / (x * x) + 2 - 2 * x;
  EXPECT_NEAR(F.v, f, 1e-13 * std::abs(f));
  EXPECT_NEAR(F.d, df, 1e-13 * std::abs(df));
  EXPECT_TRUE(X > 1.0);
  EXPECT_TRUE((X < Dual<double>{2.0, -5.0}));
  EXPECT_FALSE(X <= 0.0);
  EXPECT_EQ(value(X), x);
  EXPECT_EQ(abs(-X).d, 1.0);
  const Dual<double> Z{};
  EXPECT_EQ(Z.v, 0.0);
  EXPECT_EQ(Z.d, 0.0);
}

}  // namespace
}  // namespace tumbler::structure
