#pragma once
/// @file profile_outline.h
/// The liner cross-section as a closed polygon: the boundary of the region the charge can occupy,
/// with every segment labelled by the surface it samples (plate, lifter side, ...) and the lifter
/// or plate it belongs to, so that wall contacts and loads can be attributed to surfaces.

#include <array>
#include <vector>

#include "tumbler/meshes/liner_profile.h"

namespace tumbler::meshes {

/// The surface a segment samples. "Leading" is the face that meets the charge first as the mill
/// turns counterclockwise: the face at the larger math angle (u > 0 in the lifter frame).
enum class SurfacePart : int {
  plate = 0,
  leading_side,
  leading_chamfer,
  top,
  trailing_chamfer,
  trailing_side,
  fillet
};

/// Lower-case name of a part ("leading chamfer"), for messages and output files.
const char* to_string(SurfacePart part);

/// A closed polygon in the shell frame (x, y), counterclockwise about the axis (math angle
/// increasing), so the charge side is to the left of every segment.
///
/// points[0] is the foot of lifter 0's trailing side (where it meets the plate circle); the walk
/// then goes over lifter 0 (trailing side, [fillet,] trailing chamfer, [fillet,] top, [fillet,]
/// leading chamfer, [fillet,] leading side), the plate after lifter 0, lifter 1, and so on, and
/// closes back to points[0]. When the top width equals the base width there are no chamfers.
/// For a plain liner (no lifters) points[0] is on the circle at the sensor angle
/// first_lifter_angle_deg. No two consecutive points coincide.
struct ProfileOutline {
  std::vector<std::array<double, 2>> points;
  std::vector<SurfacePart> part;  ///< part of segment i (points[i] -> points[(i+1) % n])
  std::vector<int> lifter;        ///< lifter k for lifter segments; k for the plate after lifter k
  std::vector<double> arclength;  ///< arclength at points[i] measured from points[0] along the walk
};

/// Samples the profile. Plates are arcs of the circle R split into equal chords no longer than
/// max_segment_length and subtending at most 10 deg (so that the sagitta stays small even for a
/// coarse segment length); straight lifter segments are split into equal parts no longer than
/// max_segment_length; fillets are sampled with chords no longer than max_segment_length and
/// angular steps of at most 10 deg. Calls check_profile first.
ProfileOutline make_outline(const LinerProfile& profile);

/// The point of a profile outline nearest to (x, y) in the cross-section.
struct OutlinePoint {
  double distance = 0;   ///< from (x, y) [m]
  double arclength = 0;  ///< along the outline from its first point [m]
};
OutlinePoint nearest_outline_point(const ProfileOutline& outline, double x, double y);

/// Total length of the closed outline, including the closing segment.
double perimeter(const ProfileOutline& outline);

}  // namespace tumbler::meshes
