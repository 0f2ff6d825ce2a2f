#pragma once
/// @file exchange_plan.h
/// How the charge and the liner take turns: n charge steps of dt_c per structure step of
/// dt_s = n dt_c, chosen so that dt_s is within the structure's stable step with the stiffest
/// ball-liner contact's spring and dashpot on a surface vertex (Irons' bound, node by node).

#include <string>

#include "tumbler/coupling/case/case_parameters.h"

namespace tumbler::structure {
class ExplicitLiner;
}

namespace tumbler::coupling::exchange {

struct ExchangePlan {
  /// Why n and the steps are what they are.
  enum class Reason {
    user_choice,  ///< Coupling/Charge steps per exchange, with mass added where it needs it
    stable_step,  ///< the largest n the structure's own stable step allows
    added_mass,  ///< n = 1, mass added to the contact surface so the structure keeps the charge's step
    charge_step_reduced,  ///< n = 1, the charge's step lowered to the largest the added-mass limit makes stable
  };
  int charge_steps_per_exchange = 1;     ///< n
  double charge_time_step = 0;           ///< dt_c, possibly lowered from the model's [s]
  double structure_time_step = 0;        ///< dt_s = n dt_c [s]
  double unscaled_stable_time_step = 0;  ///< the structure's stable step before added mass [s]
  double contact_stiffness = 0;          ///< per surface vertex [N/m]
  double contact_damping = 0;            ///< per surface vertex [N s/m]
  double liner_mass = 0;                 ///< before mass scaling [kg]
  Reason reason = Reason::stable_step;
  std::string why;  ///< the reason in words, with its figures

  bool adds_mass() const { return structure_time_step > unscaled_stable_time_step; }
  bool charge_step_reduced() const { return reason == Reason::charge_step_reduced; }
};

/// Plans the exchange of case `c` between the charge of `model` and `liner`. When one charge step
/// is already above the stable step, n = 1: mass is to be added to the contact-surface vertices
/// that need it, up to Coupling/Added mass limit of the liner's mass, and beyond that the charge
/// step is lowered to the largest step the limit makes stable. Throws
/// CaseError("Coupling/Charge steps per exchange") with the stable step, the mass it would need
/// and the largest n allowed when a user's n is too large. Changes nothing.
ExchangePlan plan_exchange(const cases::Case& c,
                           const cases::MillModel& model,
                           const structure::ExplicitLiner& liner);

}  // namespace tumbler::coupling::exchange
