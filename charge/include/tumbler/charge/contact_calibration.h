#pragma once
/// @file contact_calibration.h
/// Host-side constants of the contact laws: the Hertz dashpot calibrated from the
/// restitution, contact times and the stable time step, material pair tables.

#include <string>
#include <vector>

#include "tumbler/charge/contact_model.h"

namespace tumbler::charge {

/// Damping ratio of a linear spring-dashpot with restitution e:
/// zeta = -ln e / sqrt(pi^2 + ln^2 e).
double damping_ratio_for_restitution(double e);

/// The undamped-or-damped Hertz impact in the units delta0 = (m* v0^2 / K)^(2/5),
/// t0 = delta0 / v0, where the law reads x'' = -max(0, x^(3/2) + gamma x^(1/4) x').
struct DimensionlessHertzImpact {
  double restitution;   ///< -x'(end)
  double contact_time;  ///< tau at which x returns to 0
  double max_overlap;   ///< max x
};
/// Integrates the dimensionless impact (RK4, fine steps) for a damping constant gamma.
DimensionlessHertzImpact solve_dimensionless_hertz_impact(double gamma);

/// The gamma for which the Hertz law of contact_force.h rebounds with restitution e
/// (bisection on solve_dimensionless_hertz_impact; independent of the impact speed).
double hertz_damping_for_restitution(double e);

/// Duration of a head-on impact at speed v0 of a pair with effective radius R* and mass m*.
double contact_time(const ContactModel& model,
                    const ContactPairParameters& p,
                    double effective_radius,
                    double effective_mass,
                    double impact_speed);

/// Largest overlap of an undamped head-on impact at speed v0 of a pair with effective radius R*
/// and mass m*: (5 m* v0^2 / (4 K))^(2/5), K = (4/3) E* sqrt(R*), for Hertz; 0 for the linear law,
/// whose stiffness and dashpot do not depend on the overlap. (The dashpot only makes it smaller.)
double impact_overlap(const ContactModel& model,
                      const ContactPairParameters& p,
                      double effective_radius,
                      double effective_mass,
                      double impact_speed);

/// Rayleigh time step pi R sqrt(rho/G) / (0.1631 nu + 0.8766) of a sphere.
double rayleigh_time_step(double radius,
                          double density,
                          double youngs_modulus,
                          double poisson_ratio);

/// A material of particles or walls.
struct Material {
  std::string name;
  double density = 7800;        ///< [kg/m^3] (unused for walls)
  double youngs_modulus = 1e8;  ///< [Pa] (reduced, as mill DEM does, to keep the step practical)
  double poisson_ratio = 0.3;
  bool is_wall = false;
};

/// Restitution, friction and rolling friction of one material pair.
struct PairInteraction {
  double restitution = 0.5;
  double friction = 0.5;
  double rolling_friction = 0.0;
};

/// Builds the table of ContactPairParameters, [i * n + j], symmetric.
/// `interaction[i * n + j]` must be symmetric too; normal_stiffness and the tangential
/// ratio serve the linear law only.
std::vector<ContactPairParameters> make_pair_table(const std::vector<Material>& materials,
                                                   const std::vector<PairInteraction>& interaction,
                                                   double linear_normal_stiffness,
                                                   double linear_tangential_ratio);

}  // namespace tumbler::charge
