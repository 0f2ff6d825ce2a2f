#include "tumbler/coupling/analysis/liner_wear_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tumbler/meshes/profile_outline.h"

namespace tumbler::coupling::analysis {
namespace {

/// Arc length of the middle of the plate before each lifter: halfway between the end of the
/// previous lifter's segments and the start of this one's.
std::vector<double> mid_plate_before_lifters(const meshes::ProfileOutline& o,
                                             unsigned lifters,
                                             double perimeter) {
  std::vector<double> start(lifters, std::numeric_limits<double>::max()), end(lifters, -1.0);
  const std::size_t n = o.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (o.part[i] == meshes::SurfacePart::plate || o.lifter[i] < 0)
      continue;
    const unsigned k = unsigned(o.lifter[i]);
    const double s0 = o.arclength[i];
    const double s1 = i + 1 < n ? o.arclength[i + 1] : perimeter;
    start[k] = std::min(start[k], s0);
    end[k] = std::max(end[k], s1);
  }
  std::vector<double> mid(lifters);
  for (unsigned k = 0; k < lifters; ++k) {
    const unsigned prev = (k + lifters - 1) % lifters;
    double gap = start[k] - end[prev];
    if (gap < 0)
      gap += perimeter;
    mid[k] = std::fmod(end[prev] + 0.5 * gap, perimeter);
  }
  return mid;
}

}  // namespace

SurfaceTriangleMap map_surface_triangles(const meshes::SurfaceMesh& surface,
                                         const meshes::HexMesh& mesh,
                                         const meshes::LinerProfile& profile) {
  SurfaceTriangleMap m;
  const meshes::ProfileOutline outline = meshes::make_outline(profile);
  const double perimeter = meshes::perimeter(outline);
  const unsigned lifters = std::max(1u, profile.lifter_count);
  m.pitch_length = perimeter / lifters;
  const std::vector<double> mid = profile.lifter_count > 0
                                      ? mid_plate_before_lifters(outline, lifters, perimeter)
                                      : std::vector<double>{0.0};
  for (std::size_t t = 0; t < surface.triangle_count(); ++t) {
    const auto& tri = surface.triangles[t];
    std::array<double, 3> c{0, 0, 0};
    for (int v = 0; v < 3; ++v)
      for (int d = 0; d < 3; ++d)
        c[d] += surface.vertices[tri[v]][d] / 3.0;
    m.centroid.push_back(c);
    m.area.push_back(meshes::triangle_area(surface, t));
    const std::int32_t face = surface.triangle_tag[t];
    m.part.push_back(face >= 0 && std::size_t(face) < mesh.faces.size() ? mesh.faces[face].part
                                                                        : -1);
    // The pitch holding the centroid: the last mid-plate point at or before its arc length.
    const double s = meshes::nearest_outline_point(outline, c[0], c[1]).arclength;
    unsigned k_best = 0;
    double along_best = std::numeric_limits<double>::max();
    for (unsigned k = 0; k < mid.size(); ++k) {
      double along = s - mid[k];
      if (along < 0)
        along += perimeter;
      if (along < along_best) {
        along_best = along;
        k_best = k;
      }
    }
    m.lifter.push_back(int(k_best));
    m.pitch_coordinate.push_back(along_best);
  }
  return m;
}

}  // namespace tumbler::coupling::analysis
