#include "tumbler/coupling/exchange/exchange_plan.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "tumbler/charge/contact_calibration.h"
#include "tumbler/charge/contact_force.h"
#include "tumbler/coupling/case/case_error.h"
#include "tumbler/meshes/angle_convention.h"
#include "tumbler/structure/explicit/explicit_liner.h"

namespace tumbler::coupling::exchange {
namespace {

/// What a ball-liner contact puts on one surface vertex at its stiffest: the tangent stiffness
/// and the dashpot, each the larger of normal and tangential, over the size classes.
struct VertexContactLoad {
  double stiffness = 0;  ///< [N/m]
  double damping = 0;    ///< [N s/m]
};

/// The stiffest ball-liner impact at the impact speed, the law of contact_force.h with the
/// ball's mass as the effective mass (the wall as the charge sees it): Hertz K = 4/3 E* sqrt(R*),
/// (2/5) K delta^(5/2) = m v^2 / 2, normal k = 3/2 K sqrt(delta), c = gamma sqrt(K m) delta^(1/4),
/// tangential k_t = 8 G* sqrt(R* delta), c_t = 2 zeta sqrt(m k_t); linear k_n, c = 2 zeta sqrt(m k_n).
VertexContactLoad ball_liner_contact_load(const cases::Case& c, const cases::MillModel& m) {
  const int n = m.setup.material_count, liner = n - 1;
  VertexContactLoad load;
  for (const cases::ChargeSizeClass& k : c.mill.classes) {
    const auto it = std::find(m.material_names.begin(), m.material_names.end(), k.material);
    const int mat = int(it - m.material_names.begin());
    const charge::ContactPairParameters& pair = m.setup.pair[std::size_t(mat) * n + liner];
    double density = 7800;
    for (const cases::ChargeMaterial& cm : c.mill.materials)
      if (cm.name == k.material)
        density = cm.density;
    const double mass = meshes::kPi / 6 * std::pow(k.diameter, 3) * density;
    // A ball on a wall: R* = r and m* = m; the coefficients at the largest overlap of an impact
    // at the case's impact speed.
    const double r = 0.5 * k.diameter;
    const double delta = charge::impact_overlap(c.mill.model, pair, r, mass, m.impact_speed);
    const charge::ContactCoefficients law = charge::contact_coefficients(
        c.mill.model, pair, charge::real(r), charge::real(mass), charge::real(delta));
    load.stiffness =
        std::max({load.stiffness, double(law.normal_stiffness), double(law.tangential_stiffness)});
    load.damping =
        std::max({load.damping, double(law.normal_damping), double(law.tangential_damping)});
  }
  return load;
}

/// The user's n: checked against the stable step with the mass the limit allows.
void plan_user_choice(const cases::Case& c,
                      const structure::ExplicitLiner& model,
                      ExchangePlan& p) {
  const unsigned user_n = c.coupling.charge_steps_per_exchange;
  const double budget = c.coupling.added_mass_limit * p.liner_mass;
  p.reason = ExchangePlan::Reason::user_choice;
  p.charge_steps_per_exchange = int(user_n);
  const double dt = p.charge_steps_per_exchange * p.charge_time_step;
  const double needed =
      dt > p.unscaled_stable_time_step
          ? model.contact_surface_mass_needed(dt, p.contact_stiffness, p.contact_damping)
          : 0.0;
  if (!(needed <= budget))
    throw cases::CaseError(
        "Coupling/Charge steps per exchange",
        fmt::format(
            "{} charge steps of {:.4e} s make a structure step of {:.4e} s, above the stable "
            "step {:.4e} s (Structure/Time step safety x the critical step with a contact "
            "spring of {:.4g} N/m and dashpot of {:.4g} N s/m per surface vertex), and {}; the "
            "largest n allowed without added mass is {}",
            user_n, p.charge_time_step, dt, p.unscaled_stable_time_step, p.contact_stiffness,
            p.contact_damping,
            std::isfinite(needed)
                ? fmt::format("making it stable needs {:.4g} kg on the contact surface, above "
                              "Coupling/Added mass limit = {} of the liner's {:.4g} kg",
                              needed, c.coupling.added_mass_limit, p.liner_mass)
                : std::string("no added mass makes it stable: the liner's cells alone forbid it"),
            std::max(0, int(std::floor(p.unscaled_stable_time_step / p.charge_time_step)))));
  p.why = fmt::format("Coupling/Charge steps per exchange = {}", user_n);
}

/// One charge step is above the structure's stable step. The exchange itself must be within the
/// stable step: a ball's contact on a surface node is part of the structure's fastest mode
/// (holding its force over several structure steps, or seeing the node only every charge step,
/// lets that mode grow until cells invert). So the structure steps with the charge, n = 1: with
/// mass added to the contact-surface vertices that need it when the budget allows, else with the
/// charge stepping at the largest step the budget makes stable.
void plan_one_step_per_exchange(const cases::Case& c,
                                const structure::ExplicitLiner& model,
                                ExchangePlan& p) {
  const double budget = c.coupling.added_mass_limit * p.liner_mass;
  auto needed_mass = [&](double dt) {
    return model.contact_surface_mass_needed(dt, p.contact_stiffness, p.contact_damping);
  };
  p.charge_steps_per_exchange = 1;
  p.reason = ExchangePlan::Reason::added_mass;
  const double own_step = p.charge_time_step;
  if (!(needed_mass(p.charge_time_step) <= budget)) {
    double lo = p.unscaled_stable_time_step, hi = p.charge_time_step;
    for (int i = 0; i < 60 && hi - lo > 1e-9 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (needed_mass(mid) <= budget ? lo : hi) = mid;
    }
    p.charge_time_step = lo;
    p.reason = ExchangePlan::Reason::charge_step_reduced;
  }
  p.why = p.reason == ExchangePlan::Reason::added_mass
              ? fmt::format(
                    "the charge's step {:.3e} s is above the structure's stable step {:.3e} s: one "
                    "charge "
                    "step per exchange, with mass added to the contact surface",
                    own_step, p.unscaled_stable_time_step)
              : fmt::format(
                    "the charge's step {:.3e} s is above the structure's stable step {:.3e} s and "
                    "the mass "
                    "that would keep it exceeds Coupling/Added mass limit: one charge step per "
                    "exchange "
                    "at {:.3e} s",
                    own_step, p.unscaled_stable_time_step, p.charge_time_step);
}

}  // namespace

ExchangePlan plan_exchange(const cases::Case& c,
                           const cases::MillModel& mm,
                           const structure::ExplicitLiner& model) {
  ExchangePlan p;
  p.charge_time_step = mm.setup.time_step;
  const VertexContactLoad law = ball_liner_contact_load(c, mm);
  p.contact_stiffness =
      c.coupling.contact_stiffness > 0 ? c.coupling.contact_stiffness : law.stiffness;
  p.contact_damping = c.coupling.contact_damping > 0 ? c.coupling.contact_damping : law.damping;
  p.liner_mass = model.mass();
  p.unscaled_stable_time_step = c.structure.options.time_step_safety *
                                model.critical_time_step(p.contact_stiffness, p.contact_damping);
  if (c.coupling.charge_steps_per_exchange > 0) {
    plan_user_choice(c, model, p);
  } else if (p.charge_time_step <= p.unscaled_stable_time_step) {
    p.reason = ExchangePlan::Reason::stable_step;
    p.charge_steps_per_exchange = std::max(
        1, int(std::floor(p.unscaled_stable_time_step / p.charge_time_step * (1 - 1e-12))));
    p.why =
        fmt::format("the largest n with n x {:.3e} s within the structure's stable step {:.3e} s",
                    p.charge_time_step, p.unscaled_stable_time_step);
  } else {
    plan_one_step_per_exchange(c, model, p);
  }
  p.structure_time_step = p.charge_steps_per_exchange * p.charge_time_step;
  return p;
}

}  // namespace tumbler::coupling::exchange
