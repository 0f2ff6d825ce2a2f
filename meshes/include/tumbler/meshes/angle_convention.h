#pragma once
/// @file angle_convention.h
/// The one angle convention of the shell, and its conversion to the mathematical angle that the
/// geometry code uses.
///
/// The mill turns counterclockwise about +z (seen from +z) and gravity points along -y.
///
/// - Sensor angle theta [deg]: 0 at the 9 o'clock position (the point (-R, 0)), growing
///   counterclockwise, i.e. in the direction a point of the shell travels. The bottom of the mill
///   (6 o'clock, (0, -R)) is theta = 90 and 3 o'clock is theta = 180. Case files, lifter positions
///   and angle-resolved outputs use this convention so that the toe of the charge shows up as an
///   angle a little below 90 and the shoulder a little above, independently of the mill's size.
/// - Math angle phi [deg]: measured from +x, counterclockwise. phi = 180 + theta.
///
/// Both helpers wrap their result to [0, 360).

#include <cmath>

namespace tumbler::meshes {

/// pi, the one definition the project's geometry, sensors and tests use.
inline constexpr double kPi = 3.14159265358979323846;

/// An angle in degrees wrapped to [0, 360). NaN stays NaN.
inline double wrap_degrees(double a) {
  double w = std::fmod(a, 360.0);
  if (w < 0.0)
    w += 360.0;
  // A tiny negative input gives -tiny + 360 == 360 in floating point; 360 is outside the range.
  if (w >= 360.0)
    w = 0.0;
  return w;
}

/// Sensor angle theta [deg] of a direction whose math angle is phi [deg].
inline double sensor_angle_from_math_deg(double phi) {
  return wrap_degrees(phi - 180.0);
}

/// Math angle phi [deg] of a direction whose sensor angle is theta [deg].
inline double math_angle_from_sensor_deg(double theta) {
  return wrap_degrees(theta + 180.0);
}

}  // namespace tumbler::meshes
