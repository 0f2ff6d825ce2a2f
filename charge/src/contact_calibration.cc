#include "tumbler/charge/contact_calibration.h"

#include <cmath>
#include <map>
#include <stdexcept>

namespace tumbler::charge {

double damping_ratio_for_restitution(double e) {
  if (!(e > 0.0) || e > 1.0)
    throw std::invalid_argument("restitution must be in (0, 1]");
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

DimensionlessHertzImpact solve_dimensionless_hertz_impact(double gamma) {
  // x'' = -max(0, x^1.5 + gamma x^0.25 x'), x(0) = 0, x'(0) = 1. The undamped contact lasts
  // about 3.22 time units; a step of 2e-5 keeps the RK4 error far below 1e-6 even though
  // x^0.25 is not smooth at x = 0.
  auto accel = [gamma](double x, double v) {
    if (x <= 0.0)
      return 0.0;
    const double f = x * std::sqrt(x) + gamma * std::sqrt(std::sqrt(x)) * v;
    return f > 0.0 ? -f : 0.0;
  };
  const double h = 2e-5;
  double x = 0.0, v = 1.0, t = 0.0, xmax = 0.0;
  for (int step = 0; step < 10000000; ++step) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0.0 && step > 0) {
      // Linear interpolation of the crossing x = 0 inside the last step.
      const double s = x / (x - xn);
      return {-(v + s * (vn - v)), t + s * h, xmax};
    }
    x = xn;
    v = vn;
    t += h;
    if (x > xmax)
      xmax = x;
  }
  throw std::runtime_error("Hertz impact did not end");
}

double hertz_damping_for_restitution(double e) {
  if (!(e > 0.0) || e > 1.0)
    throw std::invalid_argument("restitution must be in (0, 1]");
  if (e == 1.0)
    return 0.0;
  double lo = 0.0, hi = 1.0;
  while (solve_dimensionless_hertz_impact(hi).restitution > e)
    hi *= 2.0;
  for (int it = 0; it < 32; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (solve_dimensionless_hertz_impact(mid).restitution > e) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

namespace {
/// The overlap unit of solve_dimensionless_hertz_impact, (m* v0^2 / K)^(2/5).
double hertz_overlap_unit(const ContactPairParameters& p,
                          double effective_radius,
                          double effective_mass,
                          double impact_speed) {
  const double k = 4.0 / 3.0 * p.effective_youngs_modulus * std::sqrt(effective_radius);
  return std::pow(effective_mass * impact_speed * impact_speed / k, 0.4);
}
}  // namespace

double contact_time(const ContactModel& model,
                    const ContactPairParameters& p,
                    double effective_radius,
                    double effective_mass,
                    double impact_speed) {
  if (model.normal == NormalContactModel::hertz_mindlin) {
    const double delta0 = hertz_overlap_unit(p, effective_radius, effective_mass, impact_speed);
    return solve_dimensionless_hertz_impact(p.hertz_damping).contact_time * delta0 / impact_speed;
  }
  const double w0 = std::sqrt(p.normal_stiffness / effective_mass);
  return M_PI / (w0 * std::sqrt(1.0 - p.damping_ratio * p.damping_ratio));
}

double impact_overlap(const ContactModel& model,
                      const ContactPairParameters& p,
                      double effective_radius,
                      double effective_mass,
                      double impact_speed) {
  if (model.normal != NormalContactModel::hertz_mindlin)
    return 0.0;
  // Undamped energy balance m* v0^2 / 2 = (2/5) K delta^(5/2): delta = 1.25^(2/5) units.
  return std::pow(1.25, 0.4) *
         hertz_overlap_unit(p, effective_radius, effective_mass, impact_speed);
}

double rayleigh_time_step(double radius, double density, double youngs_modulus, double nu) {
  const double g = youngs_modulus / (2.0 * (1.0 + nu));
  return M_PI * radius * std::sqrt(density / g) / (0.1631 * nu + 0.8766);
}

std::vector<ContactPairParameters> make_pair_table(const std::vector<Material>& materials,
                                                   const std::vector<PairInteraction>& interaction,
                                                   double linear_normal_stiffness,
                                                   double linear_tangential_ratio) {
  const std::size_t n = materials.size();
  if (interaction.size() != n * n)
    throw std::invalid_argument("pair table size mismatch");
  std::vector<ContactPairParameters> table(n * n);
  std::map<double, double> gamma_of_restitution;  // the calibration is costly; pairs repeat values
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const Material& a = materials[i];
      const Material& b = materials[j];
      const PairInteraction& q = interaction[i * n + j];
      ContactPairParameters& p = table[i * n + j];
      p.effective_youngs_modulus =
          real(1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                      (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus));
      p.effective_shear_modulus =
          real(1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                      2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus));
      auto cached = gamma_of_restitution.find(q.restitution);
      if (cached == gamma_of_restitution.end())
        cached = gamma_of_restitution
                     .emplace(q.restitution, hertz_damping_for_restitution(q.restitution))
                     .first;
      p.hertz_damping = real(cached->second);
      p.damping_ratio = real(damping_ratio_for_restitution(q.restitution));
      p.normal_stiffness = real(linear_normal_stiffness);
      p.tangential_stiffness_ratio = real(linear_tangential_ratio);
      p.friction = real(q.friction);
      p.rolling_friction = real(q.rolling_friction);
    }
  return table;
}

}  // namespace tumbler::charge
