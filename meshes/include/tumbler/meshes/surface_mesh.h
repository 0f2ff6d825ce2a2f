#pragma once
/// @file surface_mesh.h
/// Triangulated wall surfaces: the extruded liner, the end walls, and STL input/output for
/// surfaces that come from CAD. These are what the charge solver collides particles with.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tumbler/meshes/profile_outline.h"

namespace tumbler::meshes {

/// An indexed triangle mesh. Invariant: triangle_tag has one entry per triangle.
struct SurfaceMesh {
  std::vector<std::array<double, 3>> vertices;
  /// Vertex indices. For the generated walls, counterclockwise seen from the mill's inside, so
  /// the normal (e1 x e2 of the edges in vertex order) points toward the charge.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// Free per-triangle tag that travels with the triangle (extruded liner: outline segment index;
  /// end wall: ring index; STL: solid index in the file).
  std::vector<std::int32_t> triangle_tag;

  /// Appends another mesh; its vertex indices are offset by this mesh's vertex count. Vertices
  /// are not merged. Throws std::invalid_argument if either mesh breaks the tag invariant, and
  /// std::length_error if the vertex count would not fit 32-bit indices.
  void append(const SurfaceMesh& other);
  std::size_t vertex_count() const { return vertices.size(); }
  std::size_t triangle_count() const { return triangles.size(); }
};

/// Extrudes a closed outline along z from z0 to z1 (z1 > z0) in axial_divisions (>= 1) equal
/// layers. Vertex (ring j, outline point i) has index j * n + i, so neighbouring segments share
/// vertices and the strip is watertight around the circumference (open at both ends). Segment i
/// gives 2 * axial_divisions triangles, stored consecutively: triangles
/// [2 A i, 2 A (i + 1)) with A = axial_divisions, all tagged i. With the outline counterclockwise,
/// the normals point to the left of each segment, i.e. into the mill. Throws
/// std::invalid_argument for z1 <= z0, axial_divisions == 0 or fewer than 3 outline points.
SurfaceMesh extrude_outline(const ProfileOutline& outline,
                            double z0,
                            double z1,
                            unsigned axial_divisions);

/// A flat disc at height z closing a mill end, triangulated in concentric rings (no slivers at the
/// centre). The outer ring is a polygon inscribed in the circle of the given radius, with chords no
/// longer than max_segment_length and at most 10 deg per chord; its edge midpoints lie at
/// radius cos(pi / N) * radius for N outer vertices. Pass liner_radius + plate_thickness so that
/// the disc covers the plates and lifters. Radial spacing of the rings is at most
/// max_segment_length. Triangles are tagged with their ring (1 = the centre fan). The normals
/// point along +z when normal_towards_plus_z, else along -z. Throws std::invalid_argument for a
/// radius or segment length that is not positive and finite.
SurfaceMesh end_wall_disc(double radius,
                          double z,
                          bool normal_towards_plus_z,
                          double max_segment_length);

/// Reads an ASCII or binary STL file. A file whose size equals 84 + 50 * (facet count in the
/// header) is binary even when its header begins with "solid" (many exporters write that);
/// otherwise a file that begins with "solid" and holds no NUL byte is ASCII, and anything else
/// is a binary file (truncated if shorter than its header announces; padding after the announced
/// facets is ignored). Corners closer than 1e-9 times the bounding
/// box diagonal become one vertex. Triangles are tagged with their solid's index in an ASCII file
/// (0 for binary files). Throws std::runtime_error naming the file and the problem: missing or
/// unreadable, truncated, malformed, no facets, non-finite coordinates, or a degenerate facet
/// (two corners merged, or collinear corners).
SurfaceMesh read_stl(const std::string& path);

/// Writes an ASCII STL with facet normals and round-trip exact coordinates (17 significant
/// digits). Throws std::runtime_error if the file cannot be written.
void write_stl_ascii(const SurfaceMesh& mesh, const std::string& path);

/// Area of triangle t. Throws std::out_of_range for a bad index.
double triangle_area(const SurfaceMesh& mesh, std::size_t t);

}  // namespace tumbler::meshes
