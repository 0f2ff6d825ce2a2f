#pragma once
/// @file lifter_shape.h
/// Internal: the sharp-cornered lifter polygon in the lifter frame and the geometry of its corner
/// fillets. Shared by check_profile (which must know whether the fillets fit) and make_outline
/// (which samples them), so the two can never disagree.

#include <array>
#include <vector>

#include "tumbler/meshes/liner_profile.h"
#include "tumbler/meshes/profile_outline.h"

namespace tumbler::meshes::detail {

using Vec2 = std::array<double, 2>;

/// The lifter outline with sharp corners, in the lifter frame (u, v), from the foot of the
/// trailing side to the foot of the leading side. Segment i runs corners[i] -> corners[i+1].
struct LifterShape {
  std::vector<Vec2> corners;
  std::vector<SurfacePart> parts;
};

/// Radial rise of the plate circle at |u| = half_width: v = R - sqrt(R^2 - half_width^2).
double plate_rise(double radius, double half_width);

/// The sharp lifter polygon; assumes the basic parameters are valid (no checks).
LifterShape sharp_lifter_shape(const LinerProfile& profile);

/// Turning angle [rad] at interior corner i (1 <= i < corners.size() - 1).
double turn_angle(const LifterShape& shape, std::size_t i);

/// Largest corner radius whose fillets fit: each segment must hold the tangent lengths
/// r tan(turn/2) of the fillets at both its ends. Sets *limiting_segment to the segment that
/// limits it.
double max_corner_radius(const LifterShape& shape, std::size_t* limiting_segment);

}  // namespace tumbler::meshes::detail
