// Tests of the generated wall meshes: the extruded liner and the end-wall discs.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

#include "geometry_test_util.h"
#include "tumbler/meshes/surface_mesh.h"

namespace tumbler::meshes {
namespace {

using test::kPi;
using Vec3 = std::array<double, 3>;

Vec3 normal_of(const SurfaceMesh& m, std::size_t t) {
  const Vec3& a = m.vertices[m.triangles[t][0]];
  const Vec3& b = m.vertices[m.triangles[t][1]];
  const Vec3& c = m.vertices[m.triangles[t][2]];
  const Vec3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const Vec3 e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
          e1[0] * e2[1] - e1[1] * e2[0]};
}

/// Directed edge -> how often it occurs, over all triangles.
std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed_edges(const SurfaceMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> e;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k)
      ++e[{t[k], t[(k + 1) % 3]}];
  }
  return e;
}

// Counts: the outline's n points are repeated on A + 1 rings (n (A + 1) vertices, shared between
// neighbouring segments) and each of the n segments gives a strip of 2A triangles, stored in
// segment order and tagged with the segment index.
TEST(ExtrudeOutline, Counts) {
  const ProfileOutline o = make_outline(LinerProfile{});
  const std::size_t n = o.points.size();
  const unsigned a = 3;
  const SurfaceMesh m = extrude_outline(o, -0.25, 0.25, a);
  EXPECT_EQ(m.vertex_count(), n * (a + 1));
  EXPECT_EQ(m.triangle_count(), 2 * a * n);
  ASSERT_EQ(m.triangle_tag.size(), m.triangle_count());
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    EXPECT_EQ(m.triangle_tag[t], static_cast<std::int32_t>(t / (2 * a)));
  }
  EXPECT_DOUBLE_EQ(m.vertices.front()[2], -0.25);
  EXPECT_DOUBLE_EQ(m.vertices.back()[2], 0.25);
}

// Watertight strip: every edge not on the two end rings is used by exactly two triangles, once in
// each direction (consistent orientation); end-ring edges are used once, n per ring.
TEST(ExtrudeOutline, WatertightAndConsistentlyOriented) {
  const ProfileOutline o = make_outline(LinerProfile{});
  const std::size_t n = o.points.size();
  const unsigned a = 4;
  const SurfaceMesh m = extrude_outline(o, 0.0, 0.5, a);
  const auto e = directed_edges(m);
  std::size_t boundary = 0;
  for (const auto& [edge, count] : e) {
    EXPECT_EQ(count, 1);
    if (e.count({edge.second, edge.first}) == 1)
      continue;  // interior: shared with its twin
    ++boundary;
    const bool on_end_ring =
        (edge.first < n && edge.second < n) || (edge.first >= a * n && edge.second >= a * n);
    EXPECT_TRUE(on_end_ring) << edge.first << "->" << edge.second;
  }
  EXPECT_EQ(boundary, 2 * n);
}

// Orientation: the outline is counterclockwise, so the charge is to the left of each segment
// direction s; every triangle's normal must have no z part and point to that left, e_z x s. For
// plate triangles that is toward the axis: normal . centroid < 0, and within the half-step angle
// (under 1 deg) of the inward radial direction.
TEST(ExtrudeOutline, NormalsPointIntoTheMill) {
  const ProfileOutline o = make_outline(LinerProfile{});
  const std::size_t n = o.points.size();
  const unsigned a = 2;
  const SurfaceMesh m = extrude_outline(o, 0.0, 0.5, a);
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::size_t i = t / (2 * a);
    const auto& p = o.points[i];
    const auto& q = o.points[(i + 1) % n];
    const double left[2] = {-(q[1] - p[1]), q[0] - p[0]};
    const Vec3 nv = normal_of(m, t);
    const double len = std::hypot(nv[0], nv[1], nv[2]);
    EXPECT_LT(std::abs(nv[2]), 1e-12 * len);
    EXPECT_GT(nv[0] * left[0] + nv[1] * left[1], 0.0) << "triangle " << t;
    if (o.part[i] == SurfacePart::plate) {
      const double cx = 0.5 * (p[0] + q[0]), cy = 0.5 * (p[1] + q[1]);
      const double cosine = -(nv[0] * cx + nv[1] * cy) / (len * std::hypot(cx, cy));
      EXPECT_GT(cosine, std::cos(1.0 * test::kDeg)) << "triangle " << t;
    }
  }
}

// The strip is made of rectangles: total area = perimeter x length, exactly up to round-off.
TEST(ExtrudeOutline, AreaIsPerimeterTimesLength) {
  const ProfileOutline o = make_outline(LinerProfile{});
  const SurfaceMesh m = extrude_outline(o, 0.1, 0.6, 5);
  double area = 0.0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    area += triangle_area(m, t);
  EXPECT_NEAR(area, perimeter(o) * 0.5, 1e-12 * area);
}

TEST(ExtrudeOutline, RejectsBadArguments) {
  const ProfileOutline o = make_outline(LinerProfile{});
  EXPECT_THROW(extrude_outline(o, 1.0, 1.0, 2), std::invalid_argument);
  EXPECT_THROW(extrude_outline(o, 1.0, 0.0, 2), std::invalid_argument);
  EXPECT_THROW(extrude_outline(o, 0.0, 1.0, 0), std::invalid_argument);
  EXPECT_THROW(extrude_outline(ProfileOutline{}, 0.0, 1.0, 1), std::invalid_argument);
}

// Disc derivation. The rings tile the outer polygon, an N-gon inscribed in the circle of radius
// r, whose area is A_N = N r^2 sin(2 pi / N) / 2. The triangles must sum to A_N, and
// pi r^2 - A_N = N r^2 (theta - sin theta) / 2 with theta = 2 pi / N, which is positive and at most
// N r^2 theta^3 / 12 = 2 pi^3 r^2 / (3 N^2) since theta - sin theta <= theta^3 / 6.
// N is read off the mesh as the number of boundary edges; its vertices must lie at radius r, its
// chords be <= max_segment_length, and for the liner's r = 0.705 + 0.04 the polygon's inradius
// r cos(pi / N) must still exceed R = 0.705 so the disc covers the lifters.
TEST(EndWallDisc, AreaBoundaryAndNormals) {
  const double r = 0.745, l = 0.02;
  for (bool plus : {true, false}) {
    SCOPED_TRACE(plus ? "+z" : "-z");
    const SurfaceMesh m = end_wall_disc(r, 0.3, plus, l);
    double area = 0.0;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const double at = triangle_area(m, t);
      EXPECT_GT(at, 1e-8);
      area += at;
      const Vec3 nv = normal_of(m, t);
      EXPECT_GT(plus ? nv[2] : -nv[2], 0.0) << "triangle " << t;
      EXPECT_LT(std::hypot(nv[0], nv[1]), 1e-12 * std::abs(nv[2]));
    }
    for (const auto& v : m.vertices)
      EXPECT_EQ(v[2], 0.3);
    ASSERT_EQ(m.triangle_tag.size(), m.triangle_count());

    const auto e = directed_edges(m);
    std::size_t boundary = 0;
    for (const auto& [edge, count] : e) {
      EXPECT_EQ(count, 1);
      if (e.count({edge.second, edge.first}) == 1)
        continue;
      ++boundary;
      const auto& p = m.vertices[edge.first];
      const auto& q = m.vertices[edge.second];
      EXPECT_NEAR(std::hypot(p[0], p[1]), r, 1e-12);
      EXPECT_LE(std::hypot(q[0] - p[0], q[1] - p[1]), l * (1 + 1e-12));
    }
    const double nb = static_cast<double>(boundary);
    const double polygon = nb * r * r * std::sin(2 * kPi / nb) / 2;
    EXPECT_NEAR(area, polygon, 1e-12 * polygon);
    EXPECT_GT(kPi * r * r - area, 0.0);
    EXPECT_LE(kPi * r * r - area, 2 * kPi * kPi * kPi * r * r / (3 * nb * nb));
    EXPECT_GT(r * std::cos(kPi / nb), 0.705);
  }
}

// A disc smaller than one segment is a single fan, and the outer ring still keeps to 10 deg per
// chord: 36 triangles of total area 36 r^2 sin(10 deg) / 2.
TEST(EndWallDisc, SmallDiscIsAFan) {
  const SurfaceMesh m = end_wall_disc(0.01, 0.0, true, 0.02);
  EXPECT_EQ(m.vertex_count(), 37u);
  EXPECT_EQ(m.triangle_count(), 36u);
  double area = 0.0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    area += triangle_area(m, t);
  EXPECT_NEAR(area, 36 * 1e-4 * std::sin(10 * test::kDeg) / 2, 1e-16);
  EXPECT_THROW(end_wall_disc(0.0, 0.0, true, 0.02), std::invalid_argument);
  EXPECT_THROW(end_wall_disc(1.0, 0.0, true, -1.0), std::invalid_argument);
}

// append concatenates: the second mesh's indices are offset by the first's vertex count and the
// tags travel with their triangles.
TEST(SurfaceMesh, Append) {
  SurfaceMesh a;
  a.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  a.triangles = {{0, 1, 2}};
  a.triangle_tag = {7};
  SurfaceMesh b = a;
  b.triangle_tag = {9};
  a.append(b);
  ASSERT_EQ(a.vertex_count(), 6u);
  ASSERT_EQ(a.triangle_count(), 2u);
  EXPECT_EQ(a.triangles[1], (std::array<std::uint32_t, 3>{3, 4, 5}));
  EXPECT_EQ(a.triangle_tag, (std::vector<std::int32_t>{7, 9}));
  EXPECT_DOUBLE_EQ(triangle_area(a, 1), 0.5);
  EXPECT_THROW(triangle_area(a, 2), std::out_of_range);
  b.triangle_tag.clear();
  EXPECT_THROW(a.append(b), std::invalid_argument);
}

}  // namespace
}  // namespace tumbler::meshes
