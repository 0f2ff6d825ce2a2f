#pragma once
/// @file liner_wear_map.h
/// Where each triangle of the liner's contact surface sits on the profile, so that wear and
/// contact stress can be drawn along it (plate, trailing face, top, leading face) the way mill
/// DEM studies show them.

#include <array>
#include <cstdint>
#include <vector>

#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/meshes/liner_profile.h"
#include "tumbler/meshes/profile_outline.h"
#include "tumbler/meshes/surface_mesh.h"

namespace tumbler::coupling::analysis {

struct SurfaceTriangleMap {
  std::vector<std::array<double, 3>> centroid;  ///< reference configuration, shell frame [m]
  std::vector<double> area;                     ///< [m^2]
  std::vector<int> part;                        ///< meshes::SurfacePart of the face, -1 unknown
  std::vector<int> lifter;                      ///< the lifter whose pitch holds the centroid
  /// Arc length along the profile outline, in the direction of rotation, from the middle of the
  /// plate before `lifter`: plate, trailing face (facing back), top, leading face, plate [m]. One
  /// pitch, the same for every lifter.
  std::vector<double> pitch_coordinate;
  double pitch_length = 0;  ///< outline perimeter / lifter count [m]
};

/// Maps the triangles of a contact surface whose triangle_tag is the face index in `mesh`. The
/// centroid is projected on the profile's outline (nearest segment in the cross-section).
SurfaceTriangleMap map_surface_triangles(const meshes::SurfaceMesh& surface,
                                         const meshes::HexMesh& mesh,
                                         const meshes::LinerProfile& profile);

}  // namespace tumbler::coupling::analysis
