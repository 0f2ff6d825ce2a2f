#pragma once
/// @file hyperelastic_material.h
/// The liner's material laws: general Blatz-Ko rubber/foam, compressible neo-Hookean, and
/// St. Venant-Kirchhoff for the steel inserts.
///
/// Every law is written once, as an inline template on the scalar type: with `T = double` it
/// gives the first Piola-Kirchhoff stress in the explicit cell loop; with `T = Dual<double>`
/// the same code gives the exact directional derivative of that stress (the consistent tangent
/// applied to a direction) for the static Newton solver. Hence there is no hand-written tangent
/// that could drift from the stress.
///
/// Conventions: F is the deformation gradient, J = det F, C = F^T F, b = F F^T,
/// I1 = tr C, I3 = det C = J^2, I2 / I3 = tr C^-1, cof F = J F^-T. Stresses in Pa, energy
/// density in J/m^3 (= Pa) per unit reference volume. mu and nu are always the small-strain
/// shear modulus and Poisson's ratio, whatever the law, so that one pair of numbers means the
/// same initial stiffness in every model (tested in test_material.cc).

#include <cmath>
#include <stdexcept>
#include <string>

#include "tumbler/structure/dual_number.h"
#include "tumbler/structure/kernel/volume_power.h"
#include "tumbler/structure/mat3.h"

namespace tumbler::structure {

/// Which strain-energy function a material uses.
enum class MaterialModel { blatz_ko, neo_hookean, linear_elastic };

/// "blatz-ko", "neo-hookean" or "linear elastic": the spelling of the case file's "Model" entry.
const char* to_string(MaterialModel model);

/// The model named by a case file's "Model" entry (a to_string() spelling, any letter case;
/// '_' accepted for '-' and ' '). Throws MaterialError naming "<subsection>/Model" otherwise.
MaterialModel parse_material_model(const std::string& name, const std::string& subsection);

/// User-facing parameters (SI).
struct MaterialParameters {
  MaterialModel model = MaterialModel::blatz_ko;
  double shear_modulus = 1.5e6;  ///< mu [Pa], small-strain shear modulus
  double poisson_ratio = 0.463;  ///< nu [-], small-strain Poisson's ratio
  double blatz_ko_f = 1.0;       ///< f in [0, 1]; only for blatz_ko (1: rubber, 0: foam)
  double density = 1150;         ///< [kg/m^3]
};

/// Blatz-Ko rubber as LS-DYNA's *MAT_007 (*MAT_BLATZ-KO_RUBBER): f = 1, nu = 0.463,
/// density 1150 kg/m^3, with the given small-strain shear modulus [Pa].
MaterialParameters mat007_rubber(double shear_modulus);
/// The classic Blatz-Ko foam W = (mu/2)(I2/I3 + 2 sqrt(I3) - 5): f = 0, nu = 1/4.
MaterialParameters blatz_ko_foam(double shear_modulus);
/// Steel for inserts: linear elastic (St. Venant-Kirchhoff), E = 210 GPa, nu = 0.3,
/// density 7850 kg/m^3; shear modulus E / (2 (1 + nu)).
MaterialParameters steel();

/// Error in a material parameter. parameter() is "<subsection>/<entry>" as the case file spells
/// it, e.g. "Rubber/Poisson's ratio", with entries "Model", "Shear modulus", "Poisson's ratio",
/// "Blatz-Ko f", "Density". what() is `message` unchanged; the messages check_material() builds
/// start with the parameter and give the bad value, the allowed range and why.
class MaterialError : public std::invalid_argument {
 public:
  MaterialError(std::string parameter, const std::string& message);
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

/// Throws MaterialError naming the first bad value (in the order Model, Shear modulus,
/// Poisson's ratio, Blatz-Ko f, Density): shear modulus > 0 and finite, density > 0 and finite,
/// f in [0, 1] (Blatz-Ko only), nu in (-1, 0.5) for neo-Hookean and linear elastic (positive
/// bulk modulus) and in (0, 0.5) for Blatz-Ko (beta = nu / (1 - 2 nu) must be positive and
/// finite: it divides the volumetric terms and is their exponent).
void check_material(const MaterialParameters& p, const std::string& subsection);

/// Precomputed constants used by the laws (plain data, so a GPU kernel can take it by value).
struct MaterialConstants {
  MaterialModel model;
  double mu;       ///< shear modulus [Pa]
  double lambda;   ///< small-strain Lame constant 2 mu nu / (1 - 2 nu) [Pa]
  double beta;     ///< Blatz-Ko exponent nu / (1 - 2 nu) [-]; lambda = 2 mu beta
  double f;        ///< Blatz-Ko f [-]; 0 for the other models
  double density;  ///< [kg/m^3]
};

/// Checks `p` (check_material(p, "Material")) and precomputes the constants.
MaterialConstants make_constants(const MaterialParameters& p);

// -----------------------------------------------------------------------------------------
// The laws
// -----------------------------------------------------------------------------------------

/// First Piola-Kirchhoff stress P(F) [Pa]. Returns false (and leaves *P unspecified) when
/// det F <= 0 or is not a number; the caller reports where. Runs with T = double and
/// T = Dual<double>.
///
/// Derivatives used (dI1/dF = 2 F, dJ/dF = J F^-T = cof F, d tr(C^-1)/dF = -2 F^-T C^-1
/// = -2 F C^-2; the last from d(F^-1) = -F^-1 dF F^-1 and tr C^-1 = F^-1 : F^-1).
///
/// - Blatz-Ko, W = f (mu/2) [(I1 - 3) + (J^(-2 beta) - 1)/beta]
///             + (1 - f)(mu/2) [(tr C^-1 - 3) + (J^(2 beta) - 1)/beta]   (I3^beta = J^(2 beta)):
///     f-part:       P = mu (F - J^(-2 beta) F^-T)          = mu (F - J^(-2 beta - 1) cof F),
///                   i.e. S = mu (I - I3^(-beta) C^-1);
///     (1-f)-part:   P = mu (J^(2 beta) F^-T - F^-T C^-1)   = mu (J^(2 beta - 1) cof F - G G^T G),
///                   G = F^-T, i.e. S = mu (I3^beta C^-1 - C^-2).
///   Linearized at F = I + H both parts give P = mu (H + H^T) + 2 mu beta tr(H) I, so the
///   small-strain Lame constant is lambda = 2 mu beta: beta = nu / (1 - 2 nu) makes nu the
///   small-strain Poisson's ratio for every f. f = 1 and f = 0 are special-cased so the unused
///   part costs nothing; each branch calls pow once.
/// - Neo-Hookean, W = (mu/2)(I1 - 3) - mu ln J + (lambda/2)(ln J)^2:
///     P = mu (F - F^-T) + lambda ln J F^-T = mu F + ((lambda ln J - mu) / J) cof F.
/// - St. Venant-Kirchhoff ("linear elastic"), W = (lambda/2)(tr E)^2 + mu E : E,
///   E = (C - I)/2:   S = lambda tr(E) I + 2 mu E,  P = F S.
///   Exactly linear elasticity at small strain, yet frame-invariant under large rotations
///   (E does not change under F -> Q F), which the steel inserts of a rotating mill need.
///   Valid for small strains only (it softens in strong compression); det F <= 0 is
///   rejected as for the other laws.
/// The part of a law's stress that depends on J = det F alone: P = c_F F + k(J) cof F - c_G G G^T G
/// (G = cof F / J) for Blatz-Ko and neo-Hookean. Split out so that a caller evaluating the stress
/// at several F of one J (mean dilatation: every Gauss point of a cell has J = Jbar) takes the
/// power once. St. Venant-Kirchhoff does not use it.
template <class T>
struct VolumetricFactor {
  T J;  ///< det F
  T k;  ///< coefficient of cof F [Pa]
};

/// k(J) of the law (formulas at first_piola); one pow (Blatz-Ko) or one log (neo-Hookean).
template <class T>
TUMBLER_HD_INLINE VolumetricFactor<T> volumetric_factor(const MaterialConstants& c, const T& J) {
  using std::log;
  switch (c.model) {
    case MaterialModel::blatz_ko: {
      if (c.f == 1.0)
        return {J, -c.mu * volume_power(J, -2.0 * c.beta - 1.0)};  // -mu J^(-2 beta - 1)
      if (c.f == 0.0)
        return {J, c.mu * volume_power(J, 2.0 * c.beta - 1.0)};  // mu J^(2 beta - 1)
      // f mu (-J^(-2 beta - 1)) + (1 - f) mu J^(2 beta - 1), with
      // J^(2 beta - 1) = 1 / (J^(-2 beta - 1) J^2) to keep to one pow.
      const double mf = c.f * c.mu, mg = c.mu - mf;
      const T p = volume_power(J, -2.0 * c.beta - 1.0);
      return {J, mg / (J * J * p) - mf * p};
    }
    case MaterialModel::neo_hookean:
      return {J, (c.lambda * log(J) - c.mu) / J};  // (lambda ln J - mu) / J
    case MaterialModel::linear_elastic:
      return {J, T{0}};
  }
  return {J, T{0}};
}

/// The stress from F, its cofactor K = cof F and the volumetric factor of det F (which the
/// caller has checked to be positive).
template <class T>
TUMBLER_HD_INLINE void first_piola_from(const MaterialConstants& c,
                                        const Mat3T<T>& F,
                                        const Mat3T<T>& K,
                                        const VolumetricFactor<T>& v,
                                        Mat3T<T>* P) {
  switch (c.model) {
    case MaterialModel::blatz_ko: {
      const double mf = c.f * c.mu, mg = c.mu - mf;  // f mu, (1 - f) mu
      if (c.f == 1.0) {
        // P = mu F - mu J^(-2 beta - 1) cof F   [Pa]
        for (int i = 0; i < 9; ++i)
          P->m[i] = mf * F.m[i] + v.k * K.m[i];
        return;
      }
      // The (1 - f) part needs G G^T G = F^-T C^-1 with G = cof F / J:
      // P = f mu F + k cof F - (1 - f) mu G G^T G   [Pa]
      const T inv_J = 1.0 / v.J;
      const Mat3T<T> G = inv_J * K;
      const Mat3T<T> GGtG = (G * transpose(G)) * G;
      for (int i = 0; i < 9; ++i)
        P->m[i] = mf * F.m[i] + v.k * K.m[i] - mg * GGtG.m[i];
      return;
    }
    case MaterialModel::neo_hookean: {
      // P = mu F + ((lambda ln J - mu) / J) cof F   [Pa]
      for (int i = 0; i < 9; ++i)
        P->m[i] = c.mu * F.m[i] + v.k * K.m[i];
      return;
    }
    case MaterialModel::linear_elastic: {
      // E = (F^T F - I)/2, S = lambda tr(E) I + 2 mu E, P = F S   [Pa]
      Mat3T<T> S = transpose(F) * F;  // C
      const T trE = 0.5 * (trace(S) - 3.0);
      const T d = c.lambda * trE - c.mu;  // S = mu C + (lambda tr E - mu) I
      for (int i = 0; i < 9; ++i)
        S.m[i] = c.mu * S.m[i];
      S.m[0] += d;
      S.m[4] += d;
      S.m[8] += d;
      *P = F * S;
      return;
    }
  }
  *P = zero<T>();  // not reached (every model returns above); tells the compiler *P is always set
}

template <class T>
TUMBLER_HD_INLINE bool first_piola(const MaterialConstants& c, const Mat3T<T>& F, Mat3T<T>* P) {
  const Mat3T<T> K = cofactor(F);  // J F^-T
  // Expansion of det F along the first row reuses the cofactors.
  const T J = F.m[0] * K.m[0] + F.m[1] * K.m[1] + F.m[2] * K.m[2];
  if (!(J > 0.0))
    return false;  // also rejects NaN
  first_piola_from(c, F, K, volumetric_factor(c, J), P);
  return true;
}

/// Strain energy density W(F) [J/m^3] per unit reference volume (formulas above at
/// first_piola); false when det F <= 0 or is not a number. W(I) = 0 for every law.
template <class T>
TUMBLER_HD_INLINE bool strain_energy(const MaterialConstants& c, const Mat3T<T>& F, T* W) {
  using std::log;
  const Mat3T<T> K = cofactor(F);
  const T J = F.m[0] * K.m[0] + F.m[1] * K.m[1] + F.m[2] * K.m[2];
  if (!(J > 0.0))
    return false;
  switch (c.model) {
    case MaterialModel::blatz_ko: {
      T w = T{0};
      if (c.f != 0.0) {
        // (mu/2) [(I1 - 3) + (J^(-2 beta) - 1) / beta]
        const T I1 = double_contraction(F, F);
        w = w + c.f * (0.5 * c.mu) * ((I1 - 3.0) + (volume_power(J, -2.0 * c.beta) - 1.0) / c.beta);
      }
      if (c.f != 1.0) {
        // (mu/2) [(tr C^-1 - 3) + (J^(2 beta) - 1) / beta],  tr C^-1 = |F^-1|^2 = |cof F|^2 / J^2
        const T trCinv = double_contraction(K, K) / (J * J);
        w = w + (1.0 - c.f) * (0.5 * c.mu) *
                    ((trCinv - 3.0) + (volume_power(J, 2.0 * c.beta) - 1.0) / c.beta);
      }
      *W = w;
      return true;
    }
    case MaterialModel::neo_hookean: {
      // (mu/2)(I1 - 3) - mu ln J + (lambda/2)(ln J)^2
      const T lnJ = log(J);
      *W = (0.5 * c.mu) * (double_contraction(F, F) - 3.0) - c.mu * lnJ +
           (0.5 * c.lambda) * lnJ * lnJ;
      return true;
    }
    case MaterialModel::linear_elastic: {
      // (lambda/2)(tr E)^2 + mu E : E
      Mat3T<T> E = 0.5 * (transpose(F) * F - identity<T>());
      const T trE = trace(E);
      *W = (0.5 * c.lambda) * trE * trE + c.mu * double_contraction(E, E);
      return true;
    }
  }
  return false;
}

/// Directional derivative dP = A(F) : H [Pa] of the stress (the consistent tangent applied to
/// H), exact to round-off: one evaluation of first_piola on the dual tensor F + H eps.
/// false when det F <= 0.
inline bool stress_derivative(const MaterialConstants& c, const Mat3& F, const Mat3& H, Mat3* dP) {
  Mat3T<Dual<double>> P;
  if (!first_piola(c, make_dual(F, H), &P))
    return false;
  *dP = derivative(P);
  return true;
}

/// Full tangent A_iJkL = dP_iJ / dF_kL [Pa], stored A[9 * (3 i + J) + (3 k + L)], from nine
/// directional derivatives. Has the major symmetry A_iJkL = A_kLiJ (W exists). false when
/// det F <= 0.
bool tangent(const MaterialConstants& c, const Mat3& F, double A[81]);

/// Cauchy stress sigma = P F^T / J [Pa]. The caller has checked J > 0.
TUMBLER_HD inline Mat3 cauchy_stress(const Mat3& P, const Mat3& F) {
  return (1.0 / determinant(F)) * (P * transpose(F));
}

/// von Mises equivalent stress sqrt(3/2 s : s), s = dev sigma [Pa], of a Cauchy stress.
TUMBLER_HD inline double von_mises(const Mat3& sigma) {
  const Mat3 s = deviator(sigma);
  return std::sqrt(1.5 * double_contraction(s, s));
}

/// Small-strain P-wave (dilatational) modulus M = lambda + 2 mu [Pa]; the fastest wave speed
/// of the undeformed material is sqrt(M / rho), which bounds the explicit time step.
TUMBLER_HD inline double p_wave_modulus(const MaterialConstants& c) {
  return c.lambda + 2.0 * c.mu;
}

}  // namespace tumbler::structure
