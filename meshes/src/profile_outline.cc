#include "tumbler/meshes/profile_outline.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lifter_shape.h"
#include "tumbler/meshes/angle_convention.h"

namespace tumbler::meshes {
namespace {

using detail::Vec2;

constexpr double kDeg = kPi / 180.0;
// Largest angular step of sampled arcs (plates and fillets), so that arcs keep their shape even
// when max_segment_length is coarse compared with their radius.
constexpr double kMaxArcStep = 10.0 * kDeg;

/// Number of equal steps for an arc of the given radius and angle (> 0): chords no longer than
/// max_chord and steps of at most kMaxArcStep.
unsigned arc_steps(double radius, double angle, double max_chord) {
  const double chord_step = 2.0 * std::asin(std::min(1.0, 0.5 * max_chord / radius));
  const double step = std::min(kMaxArcStep, chord_step);
  auto m = static_cast<unsigned>(std::max(1.0, std::ceil(angle / step)));
  // ceil() of a quotient that is an integer up to round-off may fall one short.
  while (2.0 * radius * std::sin(0.5 * angle / m) > max_chord)
    ++m;
  return m;
}

/// Collects segment start points; each point starts a segment with the given part and lifter.
struct Walk {
  ProfileOutline out;
  void add(const Vec2& p, SurfacePart part, int lifter) {
    out.points.push_back(p);
    out.part.push_back(part);
    out.lifter.push_back(lifter);
  }
};

/// A polyline in the lifter frame, from the trailing foot up to (excluding) the leading foot.
struct LocalPath {
  std::vector<Vec2> points;
  std::vector<SurfacePart> parts;
};

/// Appends the straight piece a -> b split into equal parts no longer than max_len (b excluded).
void add_straight(LocalPath& path, const Vec2& a, const Vec2& b, SurfacePart part, double max_len) {
  const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
  const auto m = static_cast<unsigned>(std::max(1.0, std::ceil(len / max_len)));
  for (unsigned i = 0; i < m; ++i) {
    const double s = static_cast<double>(i) / m;
    path.points.push_back(i == 0 ? a : Vec2{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])});
    path.parts.push_back(part);
  }
}

/// The lifter outline in its own frame with the convex corners rounded by fillets of radius cr.
LocalPath lifter_path(const LinerProfile& p) {
  const detail::LifterShape shape = detail::sharp_lifter_shape(p);
  const std::vector<Vec2>& w = shape.corners;
  const std::size_t m = w.size() - 1;
  const double cr = p.lifter_corner_radius;
  const double l = p.max_segment_length;
  // Straight pieces shorter than this are what is left when fillets use a whole segment.
  const double tiny = 1e-12 * (p.lifter_base_width + p.lifter_height);

  std::vector<double> tangent(w.size(), 0.0);  // fillet tangent length at each corner
  if (cr > 0.0) {
    for (std::size_t i = 1; i < m; ++i)
      tangent[i] = cr * std::tan(0.5 * detail::turn_angle(shape, i));
  }

  LocalPath path;
  for (std::size_t j = 0; j < m; ++j) {
    const double len = std::hypot(w[j + 1][0] - w[j][0], w[j + 1][1] - w[j][1]);
    const Vec2 d{(w[j + 1][0] - w[j][0]) / len, (w[j + 1][1] - w[j][1]) / len};
    const Vec2 a{w[j][0] + tangent[j] * d[0], w[j][1] + tangent[j] * d[1]};
    const Vec2 b{w[j + 1][0] - tangent[j + 1] * d[0], w[j + 1][1] - tangent[j + 1] * d[1]};
    if (len - tangent[j] - tangent[j + 1] > tiny)
      add_straight(path, a, b, shape.parts[j], l);
    if (j + 1 == m || tangent[j + 1] <= 0.0)
      continue;

    // Fillet at corner j+1, tangent to this segment at b and to the next one (the same fillet the
    // hexahedral mesh follows: detail::corner_fillet).
    const detail::CornerFillet fillet = detail::corner_fillet(shape, j + 1, cr);
    const Vec2& c = fillet.centre;
    const double turn_sign =
        (b[0] - c[0]) * (fillet.end[1] - c[1]) - (b[1] - c[1]) * (fillet.end[0] - c[0]) > 0.0
            ? 1.0
            : -1.0;
    const double start = std::atan2(b[1] - c[1], b[0] - c[0]);
    const double sweep = turn_sign * detail::turn_angle(shape, j + 1);
    const unsigned steps = arc_steps(cr, std::abs(sweep), l);
    path.points.push_back(b);  // exact tangent point rather than its round-off image on the arc
    path.parts.push_back(SurfacePart::fillet);
    for (unsigned i = 1; i < steps; ++i) {
      const double ang = start + sweep * static_cast<double>(i) / steps;
      path.points.push_back({c[0] + cr * std::cos(ang), c[1] + cr * std::sin(ang)});
      path.parts.push_back(SurfacePart::fillet);
    }
  }
  return path;
}

}  // namespace

const char* to_string(SurfacePart part) {
  switch (part) {
    case SurfacePart::plate:
      return "plate";
    case SurfacePart::leading_side:
      return "leading side";
    case SurfacePart::leading_chamfer:
      return "leading chamfer";
    case SurfacePart::top:
      return "top";
    case SurfacePart::trailing_chamfer:
      return "trailing chamfer";
    case SurfacePart::trailing_side:
      return "trailing side";
    case SurfacePart::fillet:
      return "fillet";
  }
  return "unknown";
}

ProfileOutline make_outline(const LinerProfile& p) {
  check_profile(p);
  const double r = p.liner_radius;
  const double l = p.max_segment_length;
  const unsigned n = p.lifter_count;
  const double phi0 = (180.0 + p.first_lifter_angle_deg) * kDeg;
  Walk walk;

  if (n == 0) {
    const unsigned m = arc_steps(r, 2.0 * kPi, l);
    for (unsigned j = 0; j < m; ++j) {
      const double a = phi0 + 2.0 * kPi * j / m;
      walk.add({r * std::cos(a), r * std::sin(a)}, SurfacePart::plate, 0);
    }
  } else {
    const LocalPath local = lifter_path(p);
    const double spacing = 2.0 * kPi / n;
    const double beta = 2.0 * std::asin(0.5 * p.lifter_base_width / r);  // base's chord angle
    const double plate_angle = spacing - beta;
    const unsigned plate_steps = arc_steps(r, plate_angle, l);
    for (unsigned k = 0; k < n; ++k) {
      const double phi = phi0 + spacing * k;
      const double cs = std::cos(phi), sn = std::sin(phi);
      for (std::size_t i = 0; i < local.points.size(); ++i) {
        // P = (R - v) e_r + u e_t with e_r = (cos, sin), e_t = (-sin, cos).
        const double u = local.points[i][0], radial = r - local.points[i][1];
        walk.add({radial * cs - u * sn, radial * sn + u * cs}, local.parts[i], static_cast<int>(k));
      }
      // The plate after lifter k, from its leading foot to the next lifter's trailing foot.
      for (unsigned j = 0; j < plate_steps; ++j) {
        const double a = phi + 0.5 * beta + plate_angle * j / plate_steps;
        walk.add({r * std::cos(a), r * std::sin(a)}, SurfacePart::plate, static_cast<int>(k));
      }
    }
  }

  ProfileOutline& out = walk.out;
  out.arclength.resize(out.points.size());
  double s = 0.0;
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    out.arclength[i] = s;
    const auto& a = out.points[i];
    const auto& b = out.points[(i + 1) % out.points.size()];
    s += std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  return out;
}

double perimeter(const ProfileOutline& o) {
  if (o.points.empty())
    return 0.0;
  const auto& a = o.points.back();
  const auto& b = o.points.front();
  return o.arclength.back() + std::hypot(b[0] - a[0], b[1] - a[1]);
}

OutlinePoint nearest_outline_point(const ProfileOutline& o, double x, double y) {
  const std::size_t n = o.points.size();
  double best = std::numeric_limits<double>::max(), s_best = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = o.points[i];
    const auto& b = o.points[(i + 1) % n];
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double len2 = ex * ex + ey * ey;
    const double t =
        len2 > 0 ? std::clamp(((x - a[0]) * ex + (y - a[1]) * ey) / len2, 0.0, 1.0) : 0.0;
    const double dx = a[0] + t * ex - x, dy = a[1] + t * ey - y;
    const double d2 = dx * dx + dy * dy;
    if (d2 < best) {
      best = d2;
      s_best = o.arclength[i] + t * std::sqrt(len2);
    }
  }
  return {std::sqrt(best), s_best};
}

}  // namespace tumbler::meshes
