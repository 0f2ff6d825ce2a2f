#include "lifter_shape.h"

#include <algorithm>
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

CornerFillet corner_fillet(const LifterShape& s, std::size_t i, double radius) {
  const Vec2& p = s.corners[i - 1];
  const Vec2& q = s.corners[i];
  const Vec2& n = s.corners[i + 1];
  const double len_in = std::hypot(q[0] - p[0], q[1] - p[1]);
  const double len_out = std::hypot(n[0] - q[0], n[1] - q[1]);
  const Vec2 d{(q[0] - p[0]) / len_in, (q[1] - p[1]) / len_in};
  const Vec2 e{(n[0] - q[0]) / len_out, (n[1] - q[1]) / len_out};
  const double tangent = radius * std::tan(0.5 * turn_angle(s, i));
  const double turn_sign = (d[0] * e[1] - d[1] * e[0]) > 0.0 ? 1.0 : -1.0;
  CornerFillet f;
  f.corner = i;
  f.radius = radius;
  f.start = {q[0] - tangent * d[0], q[1] - tangent * d[1]};
  f.end = {q[0] + tangent * e[0], q[1] + tangent * e[1]};
  f.centre = {f.start[0] - turn_sign * d[1] * radius, f.start[1] + turn_sign * d[0] * radius};
  return f;
}

std::vector<HalfOutlinePiece> trailing_half_outline(const LinerProfile& p) {
  const LifterShape shape = sharp_lifter_shape(p);
  const std::size_t half = shape.corners.size() / 2;  // trailing corners are [0, half)
  const double cr = p.lifter_corner_radius;
  const double tiny = 1e-12 * (p.lifter_base_width + p.lifter_height);
  std::vector<HalfOutlinePiece> pieces;
  Vec2 from = shape.corners[0];  // the foot is not rounded
  for (std::size_t j = 0; j < half; ++j) {
    // Segment j ends at corner j + 1; the top segment (j = half - 1) is cut at its midpoint.
    const bool top = j + 1 == half;
    const Vec2 to_corner = top ? Vec2{0.0, p.lifter_height} : shape.corners[j + 1];
    CornerFillet f;
    const bool rounded = !top && cr > 0.0;
    if (rounded)
      f = corner_fillet(shape, j + 1, cr);
    const Vec2 to = rounded ? f.start : to_corner;
    if (std::hypot(to[0] - from[0], to[1] - from[1]) > tiny) {
      HalfOutlinePiece piece;
      piece.part = top ? SurfacePart::top : shape.parts[j];
      piece.a = from;
      piece.b = to;
      pieces.push_back(piece);
    }
    from = to;
    if (rounded) {
      HalfOutlinePiece piece;
      piece.part = SurfacePart::fillet;
      piece.a = f.start;
      piece.b = f.end;
      piece.arc = true;
      piece.fillet = f;
      pieces.push_back(piece);
      from = f.end;
    }
  }
  return pieces;
}

double lifter_half_width(const std::vector<HalfOutlinePiece>& pieces, double v) {
  for (const HalfOutlinePiece& piece : pieces) {
    const double lo = std::min(piece.a[1], piece.b[1]);
    const double hi = std::max(piece.a[1], piece.b[1]);
    if (hi <= lo)
      continue;  // the flat top does not bound the width at any height below it
    if (v < lo)
      return std::abs(piece.a[0]);  // below the first piece: the parallel side down to v = 0
    if (v > hi)
      continue;
    if (!piece.arc) {
      const double s = (v - piece.a[1]) / (piece.b[1] - piece.a[1]);
      return std::abs(piece.a[0] + s * (piece.b[0] - piece.a[0]));
    }
    // Trailing arcs bulge toward -u from their centre, and their height is monotone along them.
    const CornerFillet& f = piece.fillet;
    const double dv = v - f.centre[1];
    return std::abs(f.centre[0] - std::sqrt(std::max(0.0, f.radius * f.radius - dv * dv)));
  }
  // At or above the top: the flat top's half width, where the last rising piece ends.
  for (auto it = pieces.rbegin(); it != pieces.rend(); ++it) {
    if (it->part == SurfacePart::top)
      return std::abs(it->a[0]);
  }
  return pieces.empty() ? 0.0 : std::abs(pieces.back().b[0]);
}

}  // namespace tumbler::meshes::detail
