#pragma once
// Small independent geometry helpers for the mesh tests. They deliberately do not reuse library
// code, so that the tests check the library against a second derivation.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "tumbler/meshes/angle_convention.h"

namespace tumbler::meshes::test {

using P2 = std::array<double, 2>;

using V3 = std::array<double, 3>;

inline V3 sub(const V3& a, const V3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const V3& a, const V3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

using meshes::kPi;
inline constexpr double kDeg = kPi / 180.0;

/// Shoelace area; positive for a counterclockwise polygon.
inline double signed_area(const std::vector<P2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const P2& q = p[i];
    const P2& r = p[(i + 1) % p.size()];
    a += q[0] * r[1] - r[0] * q[1];
  }
  return 0.5 * a;
}

inline double orient(const P2& a, const P2& b, const P2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

inline bool on_segment(const P2& a, const P2& b, const P2& p) {
  return std::min(a[0], b[0]) <= p[0] && p[0] <= std::max(a[0], b[0]) &&
         std::min(a[1], b[1]) <= p[1] && p[1] <= std::max(a[1], b[1]);
}

/// Closed segments ab and cd share a point (touching counts).
inline bool segments_intersect(const P2& a, const P2& b, const P2& c, const P2& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d);
  const double o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
    return true;
  }
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) ||
         (o3 == 0 && on_segment(c, d, a)) || (o4 == 0 && on_segment(c, d, b));
}

/// Number of pairs of non-adjacent segments of the closed polygon that intersect (0 = simple).
inline std::size_t self_intersections(const std::vector<P2>& p) {
  const std::size_t n = p.size();
  std::size_t hits = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1)
        continue;  // adjacent through the closing segment
      if (segments_intersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]))
        ++hits;
    }
  }
  return hits;
}

/// Shell point -> lifter frame (u across, v radially inward from the plate circle) of the lifter
/// whose centre line is at math angle phi [rad]: inverts P = (R - v) e_r + u e_t.
inline P2 to_lifter_frame(const P2& p, double phi, double radius) {
  const double er[2] = {std::cos(phi), std::sin(phi)};
  const double et[2] = {-std::sin(phi), std::cos(phi)};
  return {p[0] * et[0] + p[1] * et[1], radius - (p[0] * er[0] + p[1] * er[1])};
}

/// Signed angle difference a - b wrapped to (-pi, pi].
inline double angle_diff(double a, double b) {
  double d = std::fmod(a - b, 2.0 * kPi);
  if (d > kPi)
    d -= 2.0 * kPi;
  if (d <= -kPi)
    d += 2.0 * kPi;
  return d;
}

}  // namespace tumbler::meshes::test
