#pragma once
/// @file contact_model.h
/// The choice of contact laws and the per-material-pair constants they need.
/// Plain data, shared by the CPU and CUDA backends.

#include "tumbler/charge/config.h"
#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

/// Normal force law.
enum class NormalContactModel : int {
  /// Hertz normal force (4/3) E* sqrt(R*) delta^(3/2) with a dashpot
  /// gamma sqrt(K m*) delta^(1/4) v_n, i.e. damping proportional to the square root
  /// of the *secant* stiffness K sqrt(delta) times m* (Tsuji form); gamma is calibrated
  /// from the restitution so that the coefficient is exactly e at any speed.
  /// Tangential stiffness is Mindlin's 8 G* sqrt(R* delta).
  hertz_mindlin = 0,
  /// Linear spring k_n delta with dashpot c_n = 2 zeta sqrt(m* k_n), restitution exactly e;
  /// tangential stiffness k_t = ratio * k_n. The law used in most mill DEM.
  linear_spring_dashpot = 1,
};

/// Rolling resistance law (Ai et al. 2011, Powder Technol. 206: models A and C).
enum class RollingResistanceModel : int {
  none = 0,
  /// Constant torque mu_r R* F_n opposing the relative rolling velocity (model A).
  constant_torque = 1,
  /// Elastic-plastic spring: stiffness k_r = 2.25 k_n mu_r^2 R*^2, torque capped at
  /// mu_r R* F_n (model C without its viscous part).
  elastic_plastic = 2,
};

/// Per-material-pair constants, precomputed once (one table per pair type).
struct ContactPairParameters {
  real effective_youngs_modulus;    ///< E* = 1/((1-nu_i^2)/E_i + (1-nu_j^2)/E_j) [Pa]
  real effective_shear_modulus;     ///< G* = 1/(2(2-nu_i)(1+nu_i)/E_i + ...) [Pa]
  real hertz_damping;               ///< gamma(e) of the Hertz dashpot [-]
  real damping_ratio;               ///< zeta = -ln e / sqrt(pi^2 + ln^2 e) [-]
  real normal_stiffness;            ///< k_n of the linear law [N/m]
  real tangential_stiffness_ratio;  ///< k_t / k_n of the linear law [-]
  real friction;                    ///< Coulomb coefficient mu [-]
  real rolling_friction;            ///< rolling coefficient mu_r [-]
};

/// The laws chosen for a run (one set for all pairs).
struct ContactModel {
  NormalContactModel normal = NormalContactModel::hertz_mindlin;
  RollingResistanceModel rolling = RollingResistanceModel::none;
};

/// State a contact carries from step to step; a new contact starts from a zero one
/// (ContactHistory{}). Whether an entry of a list is in contact is kept beside it
/// (NeighbourListView::active), so that the entries out of contact never touch this.
struct ContactHistory {
  Vec3 tangential_spring;   ///< accumulated tangential displacement xi [m]
  Vec3 rolling_torque;      ///< elastic-plastic rolling spring torque [N m]
  real normal_dissipation;  ///< energy dissipated so far in the normal dashpot [J]
  real
      shear_dissipation;  ///< energy dissipated so far by friction, tangential dashpot and rolling [J]
  /// The last step's dissipative forces, for booking each step's dissipation with the step's
  /// mid-point velocity (contact_force.h): the normal force's dashpot part F_n - F_elastic [N]
  /// and the tangential force [N].
  real normal_damping_force;
  Vec3 tangential_force;
};

}  // namespace tumbler::charge
