#include "tumbler/meshes/liner_profile.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>

#include "lifter_shape.h"
#include "tumbler/meshes/angle_convention.h"

namespace tumbler::meshes {
namespace {

constexpr double kDeg = kPi / 180.0;
// A segment length this small against the mill is taken for a unit mistake rather than honoured
// with an outline that would exhaust memory.
constexpr double kMaxSegments = 1e7;

std::string num(double x) {
  std::ostringstream s;
  s << std::setprecision(6) << x;
  return s.str();
}

[[noreturn]] void fail(const char* parameter, const std::string& message) {
  throw ProfileError(parameter, message);
}

void check_lifters(const LinerProfile& p) {
  const double r = p.liner_radius;
  const double h = p.lifter_height;
  const double b = p.lifter_base_width;
  const double t = p.lifter_top_width;
  const double a = p.lifter_face_angle_deg;
  const unsigned n = p.lifter_count;

  if (!(h > 0.0 && h < 0.5 * r)) {
    fail("Lifter height", "Lifter height = " + num(h) +
                              " m must be greater than 0 and less than half the liner radius (" +
                              num(0.5 * r) +
                              " m): it is measured from the plate to the lifter top, and a lifter "
                              "reaching further toward the axis is not a liner");
  }
  if (!(b > 0.0 && b < 2.0 * r)) {
    fail("Lifter base width", "Lifter base width = " + num(b) +
                                  " m must be greater than 0 and less than the liner diameter (" +
                                  num(2.0 * r) + " m)");
  }
  // Lifters must not overlap where they sit on the plate. Each base spans the chord angle
  // beta = 2 asin(b / 2R) of the plate circle.
  const double beta = 2.0 * std::asin(0.5 * b / r);
  if (!(n * beta < 2.0 * kPi)) {
    fail("Lifter base width",
         "Lifter base width = " + num(b) + " m makes the " + std::to_string(n) +
             " lifters overlap: the lifters' bases take " + num(n * beta / kDeg) +
             " deg of the 360 deg circumference; the base width must be less than " +
             num(2.0 * r * std::sin(kPi / n)) + " m");
  }

  if (!(t > 0.0 && t <= b)) {
    fail("Lifter top width", "Lifter top width = " + num(t) +
                                 " m must be greater than 0 and at most the lifter base width (" +
                                 num(b) + " m): the chamfers narrow the lifter toward its top");
  }
  if (!(a > 0.0 && a < 90.0)) {
    fail("Lifter face angle", "Lifter face angle = " + num(a) +
                                  " deg must be strictly between 0 and 90 deg: it is the angle of "
                                  "the chamfers from the lifter's centre line");
  }
  const double hc = chamfer_height(p);
  const double rise = detail::plate_rise(r, 0.5 * b);
  if (!(hc < h - rise)) {
    const double min_angle = std::atan(0.5 * (b - t) / (h - rise)) / kDeg;
    fail("Lifter face angle",
         "Lifter face angle = " + num(a) + " deg gives a chamfer height hc = " + num(hc) +
             " m, which leaves no side below the chamfers: hc must be less than the lifter height "
             "H = " +
             num(h) + " m less the plate's rise of " + num(rise) +
             " m at the lifter's sides, so the face angle must exceed " + num(min_angle) + " deg");
  }

  // Higher up they must not touch either: each side is parallel to its own centre line, so the
  // facing sides of neighbours converge toward the axis. A lifter body is convex and its
  // neighbour is its mirror image about the radial line halfway between them, so the two are
  // apart exactly when the body stays within half the spacing of its centre line.
  const detail::LifterShape shape = detail::sharp_lifter_shape(p);
  double half_extent = 0.0;
  for (const auto& c : shape.corners) {
    half_extent = std::max(half_extent, std::atan2(std::abs(c[0]), r - c[1]));
  }
  if (n >= 2 && !(half_extent < kPi / n)) {
    const unsigned fits = static_cast<unsigned>(std::ceil(kPi / half_extent)) - 1;
    fail("Lifter count",
         "Lifter count = " + std::to_string(n) + " places the lifters " + num(360.0 / n) +
             " deg apart, but each lifter spans " + num(2.0 * half_extent / kDeg) +
             " deg at its widest (the upper ends of its sides, which converge toward the "
             "neighbours' sides): adjacent lifters would touch; at most " +
             std::to_string(fits) + " lifters of this shape fit");
  }

  const double cr = p.lifter_corner_radius;
  if (!(cr >= 0.0 && std::isfinite(cr))) {
    fail("Lifter corner radius", "Lifter corner radius = " + num(cr) +
                                     " m must be 0 (sharp corners) or a positive fillet radius");
  }
  std::size_t seg = 0;
  const double max_cr = detail::max_corner_radius(shape, &seg);
  if (cr > max_cr) {
    const double len = std::hypot(shape.corners[seg + 1][0] - shape.corners[seg][0],
                                  shape.corners[seg + 1][1] - shape.corners[seg][1]);
    fail("Lifter corner radius",
         "Lifter corner radius = " + num(cr) + " m does not fit on the lifter's " +
             to_string(shape.parts[seg]) + " (" + num(len) +
             " m long): the fillets at its ends "
             "would need " +
             num(len * cr / max_cr) + " m of it; the corner radius must be at most " + num(max_cr) +
             " m");
  }
}

}  // namespace

double chamfer_height(const LinerProfile& p) {
  return 0.5 * (p.lifter_base_width - p.lifter_top_width) /
         std::tan(p.lifter_face_angle_deg * kDeg);
}

double lifter_centre_sensor_angle_deg(const LinerProfile& p, unsigned k) {
  return p.first_lifter_angle_deg + 360.0 * k / std::max(1u, p.lifter_count);
}

double lifter_centre_math_angle_rad(const LinerProfile& p, unsigned k) {
  return (180.0 + lifter_centre_sensor_angle_deg(p, k)) * kPi / 180.0;
}

void check_profile(const LinerProfile& p) {
  const double r = p.liner_radius;
  if (!(r > 0.0 && std::isfinite(r))) {
    fail("Liner radius", "Liner radius = " + num(r) +
                             " m must be positive and finite: it is the radius of the exposed "
                             "plate surface (half the mill's internal diameter)");
  }
  if (!(p.plate_thickness > 0.0 && std::isfinite(p.plate_thickness))) {
    fail("Plate thickness", "Plate thickness = " + num(p.plate_thickness) +
                                " m must be positive and finite: the plates' bolted face, where "
                                "the shell is, lies at liner radius + plate thickness");
  }
  if (!std::isfinite(p.first_lifter_angle_deg)) {
    fail("First lifter angle",
         "First lifter angle = " + num(p.first_lifter_angle_deg) + " deg must be finite");
  }
  const double l = p.max_segment_length;
  if (!(l > 0.0 && std::isfinite(l))) {
    fail("Maximum segment length",
         "Maximum segment length = " + num(l) +
             " m must be positive and finite: it is the longest straight segment of the outline");
  }
  if (p.lifter_count > 0)
    check_lifters(p);

  // Perimeter bound: the circle plus, per lifter, two sides, two chamfers and a top.
  const double perimeter_bound =
      2.0 * kPi * r + p.lifter_count * (2.0 * p.lifter_height + 2.0 * p.lifter_base_width);
  if (perimeter_bound / l > kMaxSegments) {
    fail("Maximum segment length", "Maximum segment length = " + num(l) +
                                       " m would split the outline into about " +
                                       num(perimeter_bound / l) + " segments; more than " +
                                       num(kMaxSegments) + " is refused as a likely unit mistake");
  }
}

double min_gap_between_lifters(const LinerProfile& p) {
  check_profile(p);
  if (p.lifter_count < 2)
    return std::numeric_limits<double>::infinity();
  const double r = p.liner_radius;
  const double beta = 2.0 * std::asin(0.5 * p.lifter_base_width / r);
  return 2.0 * r * std::sin(0.5 * (2.0 * kPi / p.lifter_count - beta));
}

}  // namespace tumbler::meshes
