#pragma once
/// @file ring_shell.h
/// The mill's steel shell in a slice: a linear-elastic ring behind the liner's bolted face,
/// resolved in Fourier harmonics round the circumference and integrated exactly, mode by mode.
///
/// Why this scheme. Steel's stable explicit step is about 40x below the rubber's at the same
/// element size, so a solid steel mesh would have to be subcycled some 15-25 times per liner
/// step, and one layer of trilinear hexahedra through the thickness locks in bending (the ring's
/// ovalling is bending). The shell is linear and, in the frame turning with it, uniform round the
/// circumference, so its modes are Fourier harmonics: harmonic n has three coordinates per family
/// (cos and sin), and each 3x3 block is solved for its modes once. The modes the step resolves
/// (omega dt <= 1) advance by the liner's own central differences (velocities at half steps, the
/// first step a half step), so rubber and ring are one central-difference system: the rubber's
/// force on the bolted face at t_n is the ring's load at t_n, and momentum crosses exactly. The
/// modes above follow their load statically (their inertia dropped: a static correction, as in the
/// mode-acceleration method); the ring's own cost is a projection of the bolted face's forces on
/// the harmonics and a synthesis of its motion, O(node angles x harmonics) per step. (A force held
/// over the step with each mode integrated exactly would lag it by half a step and pump energy into
/// the coupled system: z^2 + (a/2 - 2) z + 1 + a/2 = 0 has roots beyond the unit circle.)
///
/// The ring: Timoshenko (extensible, shear-deformable, with rotary inertia), midline radius
/// R = r_bolted + t/2, in plane strain along the slice (E' = E / (1 - nu^2)), per unit arc
/// w (radial, outward), v (tangential, counterclockwise), psi (section rotation):
///   membrane strain e = (v' + w) / R, curvature change k = psi' / R, shear g = psi - (v - w') / R,
///   energy (1/2) [E'A e^2 + E'I k^2 + kappa G A g^2 + k_f w^2], inertia rho A (w.^2 + v.^2) + rho I psi.^2,
/// with ' = d/dtheta, A = t L, I = L t^3 / 12 for a slice of length L, kappa = 5/6, and k_f the
/// support's radial foundation. The bolted face's nodes lie on the inner surface (zeta = -t/2):
/// u_r = w, u_theta = v + zeta psi; their rubber mass moves with the ring (spread evenly round it,
/// so the n = 1 translation carries exactly the bolted face's mass). Forces enter by virtual
/// work on those same node motions, so the power the rubber puts into the ring is the power it
/// gets.
///
/// The support in a slice (ShellSupport::heads): the full-length shell held circular at both heads
/// (diaphragm ends) under a load uniform along its length, seen at the slice's axial position.
/// Donnell's cylinder under p cos(n theta) sin(m pi z / L) adds to the ring's own stiffness the axial
/// bending D (lambda^4 + 2 lambda^2 n^2) / R^4 and the membrane E t lambda^4 / (R^2 (lambda^2 + n^2)^2),
/// lambda = m pi R / L; summing the odd m of the uniform load, the radial stiffness the ring must
/// show at the slice is 1 / sum_m c_m sin(m pi z/L) / k(m, n), c_m = 4 / (m pi), and k_f(n) is that
/// less the ring's own (n >= 1). The ring's rotation (n = 0, v) is held: the drive turns the shell.
/// The heads themselves are rigid, and the frame's Coriolis and Euler terms on the steel are left
/// out (2 omega is below 0.5% of the lowest elastic mode's frequency in a mill).

#include <array>
#include <cstdint>
#include <vector>

#include "tumbler/structure/liner_types.h"

namespace tumbler::structure {

/// What the ring is tied to: the bolted face's nodes (shell frame).
struct RingInterface {
  std::vector<double> angle;  ///< per node, polar angle in the shell frame [rad]
  double radius = 0.0;        ///< of the bolted face (the ring's inner surface) [m]
  double slice_length = 0.0;  ///< axial length of the slice [m]
  double node_mass = 0.0;     ///< the bolted face's rubber mass, which moves with the ring [kg]
};

/// A point of the ring at polar angle theta and depth zeta from the midline (outward positive):
/// radial and tangential displacement, velocity, acceleration (shell frame, relative to it) and
/// the hoop strain.
struct RingPoint {
  double u_r = 0, u_t = 0, v_r = 0, v_t = 0, a_r = 0, a_t = 0;
  double hoop_strain = 0;
};

/// At the last completed integer step t_n (as the liner's energies): [J]; the foundation's spring
/// energy is in strain, and the bolted face's rubber mass moving with the ring in kinetic.
struct RingEnergies {
  double kinetic = 0, strain = 0;
};

/// Powers at t_n of what the liner's ledger does not see on the bolted face's nodes [W].
struct RingPowers {
  double body = 0;     ///< of the steel's own body force (gravity, centrifugal)
  double damping = 0;  ///< taken by the modal damping
};

class RingShell {
 public:
  /// Throws std::invalid_argument naming the Shell/ parameter for a bad option, or for fewer than
  /// 8 interface nodes or a radius that is not positive.
  RingShell(const ShellOptions& options, RingInterface interface);

  unsigned harmonics() const { return harmonics_; }
  double midline_radius() const { return R_; }
  double steel_mass() const;  ///< [kg]
  /// Radial stiffness of the support per unit shell area for harmonic n [N/m^3] (0 when free).
  double foundation_stiffness(unsigned n) const;
  /// The frequencies of the elastic modes [Hz], ascending (both families; rigid and held left out).
  std::vector<double> frequencies() const;

  /// The forces on the interface nodes (x, y, shell frame, 2 per node) [N] plus the steel's own
  /// body force, the frame's gravity R(-theta) g [m/s^2] and omega [rad/s] (centrifugal), held over
  /// the coming step.
  void set_loads(const std::vector<double>& node_force_xy, const Vector3& gravity, double omega);
  /// Static equilibrium under the loads set (the rigid-body modes of a free ring stay as they are).
  void solve_static();
  /// Advances the ring by dt under the loads set (see the scheme above); returns the powers at t_n.
  RingPowers step(double dt);

  /// The interface nodes' displacement (x, y, 2 per node).
  std::vector<double> node_displacements() const;
  RingPoint point(double theta, double zeta) const;
  /// The ring's linear momentum (x, y) [kg m/s], the bolted face's mass included.
  std::array<double, 2> momentum() const;
  RingEnergies energies() const;

  /// The ring's state between two steps (modal coordinates now and a step before, the loads set,
  /// the step count), as numbers for a checkpoint; set_state takes what state() gave a ring of
  /// the same options and interface, else throws std::invalid_argument.
  std::vector<double> state() const;
  void set_state(const std::vector<double>& values);

 private:
  /// One harmonic n and family (cos: w ~ cos, v, psi ~ sin; sin: w ~ sin, v, psi ~ -cos): its
  /// coordinates (W, V, Psi), their modes q = shape eta (mass-normalised) and the modes' state.
  struct Block {
    unsigned n = 0;
    int family = 0;  ///< 0 cos, 1 sin
    int modes = 0;
    std::array<double, 3> mass{};
    std::array<std::array<double, 3>, 3> stiffness{};
    std::array<std::array<double, 3>, 3> shape{};  ///< shape[mode][coordinate]
    std::array<double, 3> omega{};
    /// eta^{n+1}, eta_dot^{n+1/2}, and the step before: eta^n, eta_dot^{n-1/2}.
    std::array<double, 3> eta{}, eta_dot{}, eta_previous{}, eta_dot_previous{};
    std::array<double, 3> force{}, body_force{};  ///< modal loads: all, and the steel's own
  };
  void project(std::vector<std::array<double, 3>>& q, bool body_only) const;
  RingPoint evaluate(double theta, double zeta) const;
  double velocity_at_step(const Block& b, int mode) const;  ///< eta_dot at t_n

  ShellOptions options_;
  RingInterface interface_;
  unsigned harmonics_ = 0;
  double R_ = 0, zeta_interface_ = 0;
  double rho_a_ = 0,
         rho_i_ = 0;        ///< inertia per unit arc: translation (steel + bolted face), rotation
  double steel_rho_a_ = 0;  ///< steel alone, per unit arc [kg/m]
  std::vector<Block> blocks_;
  /// The interface nodes grouped by angle (the axial layers of one angle move as one).
  std::vector<double> group_angle_;
  std::vector<std::uint32_t> group_of_node_;
  std::vector<double> node_cos_, node_sin_;  ///< of each node's angle
  std::vector<double> group_force_;          ///< (r, theta) per group
  /// cos(n theta_g) and sin(n theta_g), n = 0 .. harmonics, by angle ([g][n], the projection's
  /// inner loop runs over the harmonics) and by harmonic ([n][g], the synthesis's over the angles):
  /// both are then plain vector loops, where the angle-addition recursion was a serial chain.
  std::vector<double> cos_by_angle_, sin_by_angle_, cos_by_harmonic_, sin_by_harmonic_;
  Vector3 gravity_{};
  double omega_ = 0.0;
  double dt_previous_ = 0.0;
  std::uint64_t steps_ = 0;
};

}  // namespace tumbler::structure
