#include "tumbler/structure/hyperelastic_material.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

namespace tumbler::structure {

namespace {

/// Shortest decimal spelling that reads back as the same double, so a message shows "0.6"
/// for the 0.6 the user typed rather than 0.59999999999999998.
std::string format_value(double x) {
  if (std::isnan(x))
    return "nan";
  if (std::isinf(x))
    return x > 0 ? "inf" : "-inf";
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x)
      break;
  }
  return buf;
}

[[noreturn]] void fail(const std::string& subsection,
                       const char* entry,
                       double value,
                       const std::string& range,
                       const std::string& why) {
  std::string parameter = subsection + "/" + entry;
  std::string message = parameter + " = " + format_value(value) + " is outside the allowed range " +
                        range + ": " + why;
  throw MaterialError(std::move(parameter), message);
}

bool is_valid(MaterialModel m) {
  return m == MaterialModel::blatz_ko || m == MaterialModel::neo_hookean ||
         m == MaterialModel::linear_elastic;
}

/// Lower case, with '_' and '-' read as ' ', so "Blatz_Ko", "blatz-ko" and "linear_elastic"
/// all compare equal to a to_string() spelling normalized the same way.
std::string normalize(const std::string& s) {
  std::string r;
  r.reserve(s.size());
  for (char ch : s) {
    const unsigned char u = static_cast<unsigned char>(ch);
    r.push_back(ch == '_' || ch == '-' ? ' ' : static_cast<char>(std::tolower(u)));
  }
  // Trim surrounding blanks, which a parameter file may leave.
  const auto first = r.find_first_not_of(" \t");
  if (first == std::string::npos)
    return std::string();
  const auto last = r.find_last_not_of(" \t");
  return r.substr(first, last - first + 1);
}

}  // namespace

const char* to_string(MaterialModel model) {
  switch (model) {
    case MaterialModel::blatz_ko:
      return "blatz-ko";
    case MaterialModel::neo_hookean:
      return "neo-hookean";
    case MaterialModel::linear_elastic:
      return "linear elastic";
  }
  return "unknown";
}

MaterialModel parse_material_model(const std::string& name, const std::string& subsection) {
  const std::string n = normalize(name);
  for (MaterialModel m :
       {MaterialModel::blatz_ko, MaterialModel::neo_hookean, MaterialModel::linear_elastic}) {
    if (n == normalize(to_string(m)))
      return m;
  }
  const std::string parameter = subsection + "/Model";
  throw MaterialError(parameter, parameter + " = \"" + name +
                                     "\" is not a material model; allowed: \"blatz-ko\", "
                                     "\"neo-hookean\", \"linear elastic\"");
}

MaterialError::MaterialError(std::string parameter, const std::string& message)
    : std::invalid_argument(message), parameter_(std::move(parameter)) {}

MaterialParameters mat007_rubber(double shear_modulus) {
  MaterialParameters p;
  p.model = MaterialModel::blatz_ko;
  p.shear_modulus = shear_modulus;
  p.poisson_ratio = 0.463;
  p.blatz_ko_f = 1.0;
  p.density = 1150.0;
  return p;
}

MaterialParameters blatz_ko_foam(double shear_modulus) {
  MaterialParameters p = mat007_rubber(shear_modulus);
  p.poisson_ratio = 0.25;  // beta = 1/2: I3^beta = sqrt(I3), the classic foam form
  p.blatz_ko_f = 0.0;
  return p;
}

MaterialParameters steel() {
  constexpr double E = 210e9;
  constexpr double nu = 0.3;
  MaterialParameters p;
  p.model = MaterialModel::linear_elastic;
  p.shear_modulus = E / (2.0 * (1.0 + nu));
  p.poisson_ratio = nu;
  p.blatz_ko_f = 1.0;  // unused
  p.density = 7850.0;
  return p;
}

void check_material(const MaterialParameters& p, const std::string& subsection) {
  if (!is_valid(p.model)) {
    const std::string parameter = subsection + "/Model";
    throw MaterialError(parameter, parameter + " = " + std::to_string(static_cast<int>(p.model)) +
                                       " is not a material model; allowed: \"blatz-ko\", "
                                       "\"neo-hookean\", \"linear elastic\"");
  }
  // Written as !(x > a) so NaN fails too.
  const double mu = p.shear_modulus;
  if (!(mu > 0.0) || !std::isfinite(mu)) {
    fail(subsection, "Shear modulus", mu, "(0, inf) Pa",
         "the small-strain shear modulus must be positive and finite");
  }
  const double nu = p.poisson_ratio;
  if (p.model == MaterialModel::blatz_ko) {
    if (!(nu > 0.0 && nu < 0.5)) {
      fail(subsection, "Poisson's ratio", nu, "(0, 0.5) for the Blatz-Ko law",
           "its exponent beta = nu / (1 - 2 nu) must be positive and finite (it also divides "
           "the volumetric terms; nu = 0.5 would be incompressible)");
    }
  } else if (!(nu > -1.0 && nu < 0.5)) {
    fail(subsection, "Poisson's ratio", nu,
         std::string("(-1, 0.5) for the ") + to_string(p.model) + " law",
         "the bulk modulus 2 mu (1 + nu) / (3 (1 - 2 nu)) must be positive and finite "
         "(nu = 0.5 would be incompressible)");
  }
  if (p.model == MaterialModel::blatz_ko) {
    const double f = p.blatz_ko_f;
    if (!(f >= 0.0 && f <= 1.0)) {
      fail(subsection, "Blatz-Ko f", f, "[0, 1]",
           "f weighs the rubber part (f = 1) against the foam part (f = 0) of the energy");
    }
  }
  const double rho = p.density;
  if (!(rho > 0.0) || !std::isfinite(rho)) {
    fail(subsection, "Density", rho, "(0, inf) kg/m^3",
         "the lumped mass and the critical time step need a positive, finite density");
  }
}

MaterialConstants make_constants(const MaterialParameters& p) {
  check_material(p, "Material");
  MaterialConstants c;
  c.model = p.model;
  c.mu = p.shear_modulus;
  const double nu = p.poisson_ratio;
  c.beta = nu / (1.0 - 2.0 * nu);
  c.lambda = 2.0 * c.mu * c.beta;  // = 2 mu nu / (1 - 2 nu)
  c.f = p.model == MaterialModel::blatz_ko ? p.blatz_ko_f : 0.0;
  c.density = p.density;
  return c;
}

bool tangent(const MaterialConstants& c, const Mat3& F, double A[81]) {
  for (int kl = 0; kl < 9; ++kl) {
    Mat3 H{};
    H.m[kl] = 1.0;
    Mat3 dP;
    if (!stress_derivative(c, F, H, &dP))
      return false;
    // Column kL of A holds dP_iJ / dF_kL.
    for (int iJ = 0; iJ < 9; ++iJ)
      A[9 * iJ + kl] = dP.m[iJ];
  }
  return true;
}

}  // namespace tumbler::structure
