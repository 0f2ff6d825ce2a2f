#pragma once
/// @file liner_profile.h
/// The one definition of the mill's liner cross-section: a circle of rubber plates with equally
/// spaced trapezoidal lifters bolted through them. Everything that needs the liner shape (the
/// outline, the wall mesh of the charge solver, the shell's FE model, the validation cases)
/// derives it from this struct, so that the shapes cannot drift apart.
///
/// Lifter frame. Each lifter is described in its own frame: u across the lifter, v radially
/// inward along its centre line, with v = 0 where the centre line meets the plate circle. The
/// sides are at u = +-base/2, parallel to the centre line, from where they meet the plate circle
/// (v = R - sqrt(R^2 - u^2), slightly inside v = 0 because the circle curves inward away from the
/// centre line) up to v = H - hc, where hc = (base - top)/2 / tan(face angle) is the chamfer
/// height. The chamfers run from (+-base/2, H - hc) to (+-top/2, H) and the flat top is at v = H.
/// A point (u, v) of the lifter centred at math angle phi is, in the shell frame,
///   P = (R - v) e_r + u e_t,   e_r = (cos phi, sin phi),   e_t = (-sin phi, cos phi).
/// e_t points in the direction of rotation, so u > 0 is the lifter's leading side.
///
/// Angles follow angle_convention.h: lifter k's centre line is at sensor angle
///   theta_k = first_lifter_angle_deg + k * 360 / lifter_count,
/// i.e. at math angle 180 + theta_k.

#include <stdexcept>
#include <string>
#include <utility>

namespace tumbler::meshes {

/// Liner cross-section parameters. Defaults describe the reference mill (1.41 m internal diameter,
/// 12 lifters). Lengths in metres, angles in degrees.
struct LinerProfile {
  /// Radius R of the exposed plate surface (half the internal diameter) [m].
  double liner_radius = 0.705;
  /// Rubber plate thickness; the bolted face is at R + plate_thickness [m].
  double plate_thickness = 0.04;
  /// Number of equally spaced lifters; 0 gives a plain liner (plates only).
  unsigned lifter_count = 12;
  /// H: from the plate surface to the lifter top, along the lifter's centre line [m].
  double lifter_height = 0.10;
  /// Width between the lifter's parallel sides [m].
  double lifter_base_width = 0.10;
  /// Width of the flat top [m].
  double lifter_top_width = 0.04;
  /// Angle of the chamfer faces from the lifter's centre line [deg], in (0, 90).
  double lifter_face_angle_deg = 45;
  /// Fillet radius at the lifter's convex corners [m]; 0 = sharp.
  double lifter_corner_radius = 0;
  /// Sensor angle of lifter 0's centre line [deg].
  double first_lifter_angle_deg = 15;
  /// Longest straight segment of the outline [m].
  double max_segment_length = 0.02;
};

/// A profile parameter outside its valid range. parameter() names it exactly as the case file
/// spells it ("Lifter base width"), so that input readers can point the user at the offending
/// line; what() says the value, the allowed range and why.
class ProfileError : public std::invalid_argument {
 public:
  ProfileError(std::string parameter, const std::string& message)
      : std::invalid_argument(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

/// Throws ProfileError for the first invalid parameter. With lifter_count == 0 the lifter
/// parameters are not used and therefore not checked. Checks that lifters neither overlap at the
/// plate nor touch higher up (their sides converge toward the axis), that the chamfers leave a
/// side of positive length, and that the corner fillets fit on the segments they round off.
void check_profile(const LinerProfile& profile);

/// Chamfer height hc = (base - top)/2 / tan(face angle) [m]; 0 when top == base. No checks.
double chamfer_height(const LinerProfile& profile);

/// Sensor angle [deg] of lifter k's centre line at shell angle 0, not wrapped (angle_convention.h
/// wraps): first_lifter_angle_deg + 360 k / lifter_count (a count of 0 counts as 1). No checks.
double lifter_centre_sensor_angle_deg(const LinerProfile& profile, unsigned k);

/// Math angle [rad] of the same centre line (from +x, counterclockwise): the sensor angle + 180 deg.
double lifter_centre_math_angle_rad(const LinerProfile& profile, unsigned k);

/// The opening between two adjacent lifters at the plate: the straight distance between where the
/// leading side of one lifter and the trailing side of the next meet the plate circle,
/// 2 R sin((360/n - beta)/2) with beta = 2 asin(base / (2 R)). A ball must fit through it to reach
/// the plate. Higher up the opening is narrower, because each side is parallel to its own lifter's
/// centre line and adjacent centre lines converge toward the axis. Infinity when lifter_count < 2.
/// Calls check_profile first.
double min_gap_between_lifters(const LinerProfile& profile);

}  // namespace tumbler::meshes
