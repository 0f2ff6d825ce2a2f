#pragma once
/// @file vec3.h
/// A three-component vector of plain data, usable on host and device.

#include <cmath>

#include "tumbler/charge/config.h"

namespace tumbler::charge {

struct Vec3 {
  real x, y, z;
};

TUMBLER_HD_INLINE Vec3 make_vec3(real x, real y, real z) {
  return Vec3{x, y, z};
}
TUMBLER_HD_INLINE Vec3 operator+(Vec3 a, Vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
TUMBLER_HD_INLINE Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
TUMBLER_HD_INLINE Vec3 operator-(Vec3 a) {
  return {-a.x, -a.y, -a.z};
}
TUMBLER_HD_INLINE Vec3 operator*(real s, Vec3 a) {
  return {s * a.x, s * a.y, s * a.z};
}
TUMBLER_HD_INLINE Vec3 operator*(Vec3 a, real s) {
  return {s * a.x, s * a.y, s * a.z};
}
TUMBLER_HD_INLINE Vec3& operator+=(Vec3& a, Vec3 b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
TUMBLER_HD_INLINE Vec3& operator-=(Vec3& a, Vec3 b) {
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
  return a;
}
TUMBLER_HD_INLINE real dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
TUMBLER_HD_INLINE Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
TUMBLER_HD_INLINE real norm2(Vec3 a) {
  return dot(a, a);
}
TUMBLER_HD_INLINE real norm(Vec3 a) {
  return std::sqrt(dot(a, a));
}

/// Shortest periodic image of a difference along an axis of period `period` (periodic 0: d).
TUMBLER_HD_INLINE real periodic_delta(real d, int periodic, real period) {
  if (!periodic)
    return d;
  if (d > real(0.5) * period)
    return d - period;
  if (d < real(-0.5) * period)
    return d + period;
  return d;
}

/// Rotation of a vector about the z axis by an angle whose cosine and sine are given.
TUMBLER_HD_INLINE Vec3 rotate_z(Vec3 a, real c, real s) {
  return {c * a.x - s * a.y, s * a.x + c * a.y, a.z};
}

}  // namespace tumbler::charge
