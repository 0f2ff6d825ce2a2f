#include "lifter_shape.h"

#include <cmath>
#include <limits>

namespace tumbler::meshes::detail {

double plate_rise(double radius, double half_width) {
  // R - sqrt(R^2 - h^2) written without the cancellation of two nearly equal numbers.
  const double h2 = half_width * half_width;
  return h2 / (radius + std::sqrt(radius * radius - h2));
}

LifterShape sharp_lifter_shape(const LinerProfile& p) {
  const double hb = 0.5 * p.lifter_base_width;
  const double ht = 0.5 * p.lifter_top_width;
  const double h = p.lifter_height;
  const double hc = chamfer_height(p);
  const double v0 = plate_rise(p.liner_radius, hb);
  LifterShape s;
  if (hc > 0.0) {
    s.corners = {{-hb, v0}, {-hb, h - hc}, {-ht, h}, {ht, h}, {hb, h - hc}, {hb, v0}};
    s.parts = {SurfacePart::trailing_side, SurfacePart::trailing_chamfer, SurfacePart::top,
               SurfacePart::leading_chamfer, SurfacePart::leading_side};
  } else {
    // Top as wide as the base: the chamfers have zero length and are left out.
    s.corners = {{-hb, v0}, {-hb, h}, {hb, h}, {hb, v0}};
    s.parts = {SurfacePart::trailing_side, SurfacePart::top, SurfacePart::leading_side};
  }
  return s;
}

double turn_angle(const LifterShape& s, std::size_t i) {
  const Vec2& a = s.corners[i - 1];
  const Vec2& b = s.corners[i];
  const Vec2& c = s.corners[i + 1];
  const double d1x = b[0] - a[0], d1y = b[1] - a[1];
  const double d2x = c[0] - b[0], d2y = c[1] - b[1];
  return std::atan2(std::abs(d1x * d2y - d1y * d2x), d1x * d2x + d1y * d2y);
}

double max_corner_radius(const LifterShape& s, std::size_t* limiting_segment) {
  const std::size_t m = s.corners.size() - 1;  // segment count
  double best = std::numeric_limits<double>::infinity();
  std::size_t limit = 0;
  for (std::size_t j = 0; j < m; ++j) {
    // The feet (first and last corner) meet the plate and are not rounded.
    double k = 0.0;
    if (j > 0)
      k += std::tan(0.5 * turn_angle(s, j));
    if (j + 1 < m)
      k += std::tan(0.5 * turn_angle(s, j + 1));
    if (k <= 0.0)
      continue;
    const double len =
        std::hypot(s.corners[j + 1][0] - s.corners[j][0], s.corners[j + 1][1] - s.corners[j][1]);
    if (len / k < best) {
      best = len / k;
      limit = j;
    }
  }
  if (limiting_segment != nullptr)
    *limiting_segment = limit;
  return best;
}

}  // namespace tumbler::meshes::detail
