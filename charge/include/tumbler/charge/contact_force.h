#pragma once
/// @file contact_force.h
/// The contact law, written once for particle-particle and particle-wall contacts and
/// for both backends. Inputs are the contact's kinematics; outputs are the force and
/// rolling torque on particle i; the contact history is updated in place.

#include <cmath>

#include "tumbler/charge/contact_model.h"

namespace tumbler::charge {

/// Kinematics of one contact seen from particle i.
struct ContactKinematics {
  Vec3 normal;              ///< unit vector from i's centre towards the contact partner
  real overlap;             ///< delta > 0 [m]
  Vec3 relative_velocity;   ///< velocity of i's surface point minus the partner's, at the contact [m/s]
  Vec3 relative_spin;       ///< omega_i - omega_partner [rad/s]
  real effective_radius;    ///< R* [m]
  real effective_mass;      ///< m* [kg]
};

/// Force and rolling torque on particle i. The torque from the tangential force about i's
/// centre is lever * normal x tangential_force, added by the caller, who knows the lever.
struct ContactForce {
  Vec3 force;           ///< total force on i [N]
  Vec3 tangential;      ///< tangential part of force [N]
  Vec3 rolling_torque;  ///< rolling-resistance torque on i [N m]
};

/// Stored elastic energy of a Hertz contact, (2/5) K delta^(5/2), or of a linear one, k delta^2 / 2.
TUMBLER_HD_INLINE real normal_elastic_energy(NormalContactModel model, const ContactPairParameters& p,
                                             real effective_radius, real overlap) {
  if (model == NormalContactModel::hertz_mindlin) {
    const real k = real(4) / real(3) * p.effective_youngs_modulus * std::sqrt(effective_radius);
    return real(0.4) * k * overlap * overlap * std::sqrt(overlap);
  }
  return real(0.5) * p.normal_stiffness * overlap * overlap;
}

/// Removes the normal component of a history vector and restores its length, so a
/// tangential spring follows the contact plane as the pair rotates.
TUMBLER_HD_INLINE Vec3 project_to_contact_plane(Vec3 v, Vec3 n) {
  const real before = norm2(v);
  if (before == real(0)) return v;
  Vec3 t = v - dot(v, n) * n;
  const real after = norm2(t);
  return after > real(0) ? std::sqrt(before / after) * t : Vec3{0, 0, 0};
}

/// Contact force for one time step dt (the history is advanced by dt).
///
/// Normal, Hertz:  F_n = max(0, K delta^(3/2) + gamma sqrt(K m*) delta^(1/4) v_n),
///                 K = (4/3) E* sqrt(R*)                       [Hertz 1882; Tsuji et al. 1992]
/// Normal, linear: F_n = k_n delta + 2 zeta sqrt(m* k_n) v_n   (not clipped: e is exact)
/// with v_n = relative_velocity . normal (> 0 approaching). The force on i points along -normal.
/// Tangential (Mindlin-Deresiewicz, incremental): xi += v_t dt,
///                 F_t = -k_t xi - 2 zeta sqrt(m* k_t) v_t, |F_t| <= mu F_n;
///                 on sliding the spring is reset to xi = -F_t / k_t.
/// Rolling: see RollingResistanceModel.
/// Dissipation: the non-elastic part of each force times its displacement increment.
TUMBLER_HD_INLINE ContactForce contact_force(const ContactModel& model,
                                             const ContactPairParameters& p,
                                             const ContactKinematics& k, real dt,
                                             ContactHistory& h) {
  const Vec3 n = k.normal;
  const real delta = k.overlap;
  const real vn = dot(k.relative_velocity, n);
  const Vec3 vt = k.relative_velocity - vn * n;
  const real m = k.effective_mass;

  if (!h.active) {
    h.tangential_spring = Vec3{0, 0, 0};
    h.rolling_torque = Vec3{0, 0, 0};
    h.normal_dissipation = 0;
    h.shear_dissipation = 0;
    h.impact_speed = vn > real(0) ? vn : real(0);
    h.active = 1;
  }

  // --- normal ---
  real fn;           // magnitude of the normal force, repulsive > 0
  real kn_tangent;   // tangent normal stiffness, for the tangential and rolling springs
  real kt;           // tangential stiffness
  if (model.normal == NormalContactModel::hertz_mindlin) {
    const real sqrt_rd = std::sqrt(k.effective_radius * delta);
    const real kh = real(4) / real(3) * p.effective_youngs_modulus * std::sqrt(k.effective_radius);
    const real f_elastic = kh * delta * std::sqrt(delta);
    const real c = p.hertz_damping * std::sqrt(kh * m) * std::sqrt(std::sqrt(delta));
    fn = f_elastic + c * vn;
    if (fn < real(0)) fn = real(0);
    h.normal_dissipation += (fn - f_elastic) * vn * dt;
    kn_tangent = real(2) * p.effective_youngs_modulus * sqrt_rd;
    kt = real(8) * p.effective_shear_modulus * sqrt_rd;
  } else {
    const real c = real(2) * p.damping_ratio * std::sqrt(m * p.normal_stiffness);
    fn = p.normal_stiffness * delta + c * vn;
    h.normal_dissipation += c * vn * vn * dt;
    kn_tangent = p.normal_stiffness;
    kt = p.tangential_stiffness_ratio * p.normal_stiffness;
  }

  // --- tangential ---
  const Vec3 xi_trial = project_to_contact_plane(h.tangential_spring, n) + dt * vt;
  const real ct = real(2) * p.damping_ratio * std::sqrt(m * kt);
  Vec3 ft = -kt * xi_trial - ct * vt;
  const real ft_limit = p.friction * (fn > real(0) ? fn : real(0));
  const real ft_mag = norm(ft);
  if (ft_mag > ft_limit) {
    ft = ft_mag > real(0) ? (ft_limit / ft_mag) * ft : Vec3{0, 0, 0};
    const Vec3 xi_new = (real(-1) / kt) * ft;
    h.shear_dissipation += ft_limit * norm(xi_trial - xi_new);
    h.tangential_spring = xi_new;
  } else {
    h.shear_dissipation += ct * norm2(vt) * dt;
    h.tangential_spring = xi_trial;
  }

  // --- rolling ---
  Vec3 mr{0, 0, 0};
  if (model.rolling != RollingResistanceModel::none) {
    const Vec3 w = k.relative_spin - dot(k.relative_spin, n) * n;  // rolling, not twisting
    const real w_mag = norm(w);
    const real limit = p.rolling_friction * k.effective_radius * fn;
    if (model.rolling == RollingResistanceModel::constant_torque) {
      if (w_mag > real(0)) {
        mr = (-limit / w_mag) * w;
        h.shear_dissipation += limit * w_mag * dt;
      }
    } else {
      const real kr = real(2.25) * kn_tangent * p.rolling_friction * p.rolling_friction *
                      k.effective_radius * k.effective_radius;
      const Vec3 trial = project_to_contact_plane(h.rolling_torque, n) - (kr * dt) * w;
      const real trial_mag = norm(trial);
      if (trial_mag > limit) {
        mr = (limit / trial_mag) * trial;
        h.shear_dissipation += (trial_mag - limit) * (kr > real(0) ? limit / kr : real(0));
      } else {
        mr = trial;
      }
      h.rolling_torque = mr;
    }
  }

  ContactForce out;
  out.tangential = ft;
  out.force = ft - fn * n;
  out.rolling_torque = mr;
  return out;
}

}  // namespace tumbler::charge
