#pragma once
/// @file lifter_shape.h
/// Internal: the sharp-cornered lifter polygon in the lifter frame and the geometry of its corner
/// fillets. Shared by check_profile (which must know whether the fillets fit), make_outline
/// (which samples them) and make_liner_hex_mesh (which grids the lifter body inside them), so they
/// can never disagree.

#include <array>
#include <cstddef>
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

/// A corner fillet of radius r at interior corner `corner` of a LifterShape: the arc about
/// `centre` from the tangent point `start` on the incoming segment to `end` on the outgoing one.
/// Its tangent length (corner to either tangent point) is r tan(turn / 2).
struct CornerFillet {
  std::size_t corner = 0;
  Vec2 centre{};
  Vec2 start{}, end{};
  double radius = 0.0;
};

/// The fillet of radius r > 0 at interior corner i (1 <= i < corners.size() - 1). The centre lies
/// on the side the outline turns to, at distance r from both segments.
CornerFillet corner_fillet(const LifterShape& shape, std::size_t i, double radius);

/// One piece of the trailing half (u <= 0) of the filleted lifter outline: a straight segment or
/// a fillet arc from a to b, walked from the foot of the trailing side up to the centre of the top
/// (0, H). The leading half is its mirror image u -> -u. `part` is the trailing part for straight
/// pieces and SurfacePart::fillet for arcs.
struct HalfOutlinePiece {
  SurfacePart part = SurfacePart::trailing_side;
  Vec2 a{}, b{};
  bool arc = false;
  CornerFillet fillet{};  ///< the arc, when arc is true
};

/// The trailing half outline of the lifter with its convex corners rounded by
/// lifter_corner_radius: side, [fillet,] [chamfer, [fillet,]] top up to u = 0. Straight pieces
/// that the fillets use up entirely are left out. Assumes a valid profile (no checks).
std::vector<HalfOutlinePiece> trailing_half_outline(const LinerProfile& profile);

/// The lifter's half width |u| at height v in the lifter frame, from the pieces of
/// trailing_half_outline: constant base / 2 below the first piece (down to v = 0 on the centre
/// line), then the sides, fillets and chamfers; at v >= H the half width of the flat top.
double lifter_half_width(const std::vector<HalfOutlinePiece>& pieces, double v);

}  // namespace tumbler::meshes::detail
