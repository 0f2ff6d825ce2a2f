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
  Vec3 normal;   ///< unit vector from i's centre towards the contact partner
  real overlap;  ///< delta > 0 [m]
  Vec3
      relative_velocity;  ///< velocity of i's surface point minus the partner's, at the contact [m/s]
  Vec3 relative_spin;     ///< omega_i - omega_partner [rad/s]
  real effective_radius;  ///< R* [m]
  real effective_mass;    ///< m* [kg]
};

/// Force and rolling torque on particle i. The torque from the tangential force about i's
/// centre is lever * normal x tangential_force, added by the caller, who knows the lever.
struct ContactForce {
  Vec3 force;           ///< total force on i [N]
  Vec3 tangential;      ///< tangential part of force [N]
  Vec3 rolling_torque;  ///< rolling-resistance torque on i [N m]
};

/// Stored elastic energy of a Hertz contact, (2/5) K delta^(5/2), or of a linear one, k delta^2 / 2.
TUMBLER_HD_INLINE real normal_elastic_energy(NormalContactModel model,
                                             const ContactPairParameters& p,
                                             real effective_radius,
                                             real overlap) {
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
  if (before == real(0))
    return v;
  Vec3 t = v - dot(v, n) * n;
  const real after = norm2(t);
  return after > real(0) ? std::sqrt(before / after) * t : Vec3{0, 0, 0};
}

/// The law's stiffnesses and dashpots at overlap delta, for the force below and for whoever must
/// know what a contact loads its partner with (the liner's stable step: exchange_plan.cc).
struct ContactCoefficients {
  /// Tangent dF_n/d delta: (3/2) K sqrt(delta) = 2 E* sqrt(R* delta), or k_n [N/m].
  real normal_stiffness;
  real normal_damping;        ///< c_n: gamma sqrt(K m*) delta^(1/4), or 2 zeta sqrt(m* k_n) [N s/m]
  real tangential_stiffness;  ///< k_t: 8 G* sqrt(R* delta), or ratio k_n [N/m]
  real tangential_damping;    ///< c_t = 2 zeta sqrt(m* k_t) [N s/m]
};

TUMBLER_HD_INLINE ContactCoefficients contact_coefficients(const ContactModel& model,
                                                           const ContactPairParameters& p,
                                                           real effective_radius,
                                                           real effective_mass,
                                                           real delta) {
  ContactCoefficients c;
  const real m = effective_mass;
  if (model.normal == NormalContactModel::hertz_mindlin) {
    const real sqrt_rd = std::sqrt(effective_radius * delta);
    const real kh = real(4) / real(3) * p.effective_youngs_modulus * std::sqrt(effective_radius);
    c.normal_stiffness = real(2) * p.effective_youngs_modulus * sqrt_rd;
    c.normal_damping = p.hertz_damping * std::sqrt(kh * m) * std::sqrt(std::sqrt(delta));
    c.tangential_stiffness = real(8) * p.effective_shear_modulus * sqrt_rd;
  } else {
    c.normal_stiffness = p.normal_stiffness;
    c.normal_damping = real(2) * p.damping_ratio * std::sqrt(m * p.normal_stiffness);
    c.tangential_stiffness = p.tangential_stiffness_ratio * p.normal_stiffness;
  }
  c.tangential_damping = real(2) * p.damping_ratio * std::sqrt(m * c.tangential_stiffness);
  return c;
}

/// Contact force for one time step dt (the history is advanced by dt; a new contact passes a
/// zero one).
///
/// Normal, Hertz:  F_n = max(0, K delta^(3/2) + gamma sqrt(K m*) delta^(1/4) v_n),
///                 K = (4/3) E* sqrt(R*)                       [Hertz 1882; Tsuji et al. 1992]
/// Normal, linear: F_n = k_n delta + 2 zeta sqrt(m* k_n) v_n   (not clipped: e is exact)
/// with v_n = relative_velocity . normal (> 0 approaching). The force on i points along -normal.
///
/// Tangential (Mindlin-Deresiewicz, incremental): a spring xi of stiffness k_t
/// (8 G* sqrt(R* delta), or ratio * k_n) with a dashpot c_t = 2 zeta sqrt(m* k_t) on its
/// stretching rate, in series with a Coulomb slider of strength mu F_n. Each step the old
/// spring is turned into the contact plane (xi_old) and stretched by the slip:
///   stick:  xi = xi_old + v_t dt,  F_t = -k_t xi - c_t v_t,        if |F_t| <= mu F_n;
///   slide:  F_t = mu F_n (trial F_t)/|trial F_t|, and the spring keeps only the stretch that,
///           with its dashpot, carries that force: -k_t xi - c_t (xi - xi_old)/dt = F_t, i.e.
///           xi = (c_t xi_old / dt - F_t) / (k_t + c_t / dt);
///           without a normal load (mu F_n = 0: the Hertz force clipped, the linear one
///           tensile) the spring is released, xi = 0.
/// While sliding the slider takes the rest of the slip: the spring stretches by less than the
/// step's slip, and in steady sliding it comes to hold -F_t alone (its dashpot at rest, after a
/// few c_t / k_t), so a Hertz impact whose first steps are dominated by the dashpot (k_t ~
/// sqrt(delta) tiny) does not load the spring past the real slip (the former reset
/// xi = -F_t / k_t put 430 times the slip into it on the first step of a 40 deg impact). In
/// stick the two agree. Resetting instead to xi = -(F_t + c_t v_t) / k_t, the LAMMPS form,
/// puts the dashpot on the whole slip; with c_t ~ delta^(1/4) that winds the spring backwards
/// by ~ c_t v_t / k_t ~ delta^(-1/4) near the start and end of an impact, with an energy
/// ~ 2 zeta^2 m* v_t^2 that does not vanish with k_t, and the growth of k_t turns it into a
/// forward push: a 20 deg impact that slides throughout got 18% less than the Coulomb impulse
/// mu (1 + e) m v_n, and a 60 deg one did not converge with dt. (In LAMMPS's
/// gran/hertz/history the dashpot scales as k_t: the backward stretch stays finite and its
/// energy vanishes with k_t.)
///
/// Rolling: see RollingResistanceModel.
///
/// Dissipation bookkeeping (ContactHistory). The leapfrog's velocities are half-step ones: the
/// force F^n of step n acts while the velocity goes from v^{n-1/2} to v^{n+1/2}, and the kinetic
/// energy it takes is exactly F^n . (v^{n-1/2} + v^{n+1/2}) / 2 dt. Booked with v^{n-1/2} alone, a
/// damped impact's dissipation came out too large by about zeta pi / N of it (N steps per contact;
/// 3% of a head-on impact at N = 20, 10-20% of an oblique one) and the run's energy ledger short
/// by 2-4% of the drive work. So each step books, for its dissipative force D (the dashpot part
/// of the normal force, the whole tangential force), (D^{n-1} + D^n) / 2 . v^{n-1/2} dt, the same
/// sum by parts, and the contact's end books the last D^n / 2 . v^{n+1/2} dt
/// (book_contact_end):
///  - normal: (F_n - F_elastic) v_n dt, the dashpot's force times the step's approach;
///  - tangential: the work the force takes from the relative motion less the change of the
///    spring's stored energy E = k_t |xi|^2 / 2:
///      dD = -F_t . v_t dt - (k_t |xi|^2 - k_t,old |xi_old|^2) / 2,
///    k_t,old the stiffness at the last step's overlap delta - v_n dt (exact for a flat wall,
///    second order in dt otherwise; the rotation into the contact plane keeps |xi|). The sum
///    telescopes: over a collision D = -sum F_t . v_t dt - E(end), and E(end) = 0 (damped, the
///    normal load vanishes before the overlap does and releases the spring; undamped,
///    k_t |xi| <= mu F_n -> 0), so D is the tangential and rotational kinetic energy lost, to the
///    leapfrog's second-order error (with the mid-point velocity a spring in stick books no
///    spurious k_t |v_t|^2 dt^2 / 2 a step). In steady sliding dD = mu F_n |v_t| dt.
///    Increments can be negative where k_t grows under a stretched spring (the incremental
///    spring is not conservative when its stiffness changes). Booking E with the current k_t
///    for both terms would leave that stiffness work out of the sum: 2% too much in a 40 deg
///    Hertz impact, 22% in an 80 deg one, whatever the step;
///  - rolling, constant torque: mu_r R* F_n |omega_r| dt, exactly its work; elastic-plastic:
///    the torque cap times the plastic rotation, (|M_trial| - M_max) M_max / k_r. The latter
///    leaves out the energy that the changes of k_r ~ sqrt(delta) put into or take from the
///    rolling spring: in a 40 deg Hertz impact with spin and mu_r = 0.1 the shear dissipation
///    is then 0.26-0.30% above the tangential and rotational energy lost, whatever the step
///    (0.06% and converging when it is booked as the work less the change of |M|^2 / (2 k_r),
///    as above).
TUMBLER_HD_INLINE ContactForce contact_force(const ContactModel& model,
                                             const ContactPairParameters& p,
                                             const ContactKinematics& k,
                                             real dt,
                                             ContactHistory& h) {
  const Vec3 n = k.normal;
  const real delta = k.overlap;
  const real vn = dot(k.relative_velocity, n);
  const Vec3 vt = k.relative_velocity - vn * n;
  const real m = k.effective_mass;

  // --- normal ---
  const ContactCoefficients cc = contact_coefficients(model, p, k.effective_radius, m, delta);
  real fn;             // magnitude of the normal force, repulsive > 0
  real damping_force;  // its dashpot part, F_n - F_elastic
  if (model.normal == NormalContactModel::hertz_mindlin) {
    const real kh = real(4) / real(3) * p.effective_youngs_modulus * std::sqrt(k.effective_radius);
    const real f_elastic = kh * delta * std::sqrt(delta);
    fn = f_elastic + cc.normal_damping * vn;
    if (fn < real(0))
      fn = real(0);
    damping_force = fn - f_elastic;
  } else {
    fn = p.normal_stiffness * delta + cc.normal_damping * vn;
    damping_force = cc.normal_damping * vn;
  }
  h.normal_dissipation += real(0.5) * (h.normal_damping_force + damping_force) * vn * dt;
  h.normal_damping_force = damping_force;
  const real kn_tangent = cc.normal_stiffness;  // for the tangential and rolling springs
  const real kt = cc.tangential_stiffness;

  // --- tangential ---
  const Vec3 xi_old = project_to_contact_plane(h.tangential_spring, n);
  const Vec3 xi_trial = xi_old + dt * vt;
  const real ct = cc.tangential_damping;
  Vec3 ft = -kt * xi_trial - ct * vt;
  Vec3 xi_new = xi_trial;
  const real ft_limit = p.friction * (fn > real(0) ? fn : real(0));
  const real ft_mag = norm(ft);
  if (ft_mag > ft_limit) {
    ft = (ft_limit / ft_mag) * ft;
    // Without a normal load (the Hertz force clipped, the linear one tensile) the contact
    // holds no tangential spring: it is released, its energy booked as dissipated.
    const real c_dt = ct / dt;
    const real stiffness = kt + c_dt;
    xi_new = ft_limit > real(0) && stiffness > real(0)
                 ? (real(1) / stiffness) * (c_dt * xi_old - ft)
                 : Vec3{0, 0, 0};
  }
  h.tangential_spring = xi_new;
  real kt_old = kt;  // the linear law's k_t is constant
  if (model.normal == NormalContactModel::hertz_mindlin) {
    const real delta_old = delta - vn * dt;
    kt_old = delta_old > real(0)
                 ? real(8) * p.effective_shear_modulus * std::sqrt(k.effective_radius * delta_old)
                 : real(0);
  }
  // The last step's force with the whole relative velocity: its part along today's normal is
  // the turn of the contact plane since.
  h.shear_dissipation +=
      -real(0.5) * (dot(h.tangential_force, k.relative_velocity) + dot(ft, vt)) * dt -
      real(0.5) * (kt * norm2(xi_new) - kt_old * norm2(xi_old));
  h.tangential_force = ft;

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

/// The end of a contact: the second half of its last step's dissipation (contact_force's
/// bookkeeping, above), with the relative velocity v^{n+1/2} of the step that found the partners
/// apart and the unit normal from i towards the partner.
TUMBLER_HD_INLINE void book_contact_end(ContactHistory& h,
                                        const Vec3& relative_velocity,
                                        const Vec3& normal,
                                        real dt) {
  h.normal_dissipation += real(0.5) * h.normal_damping_force * dot(relative_velocity, normal) * dt;
  h.shear_dissipation += -real(0.5) * dot(h.tangential_force, relative_velocity) * dt;
}

}  // namespace tumbler::charge
