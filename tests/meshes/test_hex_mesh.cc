// Tests of the liner's hex volume mesh: exact volume, validity of every cell, watertight and
// conforming connectivity, placement and orientation of the boundary faces, surface parts and
// materials, refinement, the sensor points, control errors; and the quality measures and the VTU
// writer. The checks use their own geometry (a hex's faces and Jacobians, the lifter's exact
// area), not the library's, so that they check it against a second derivation.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "geometry_test_util.h"
#include "test_work_dir.h"
#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/meshes/hex_mesh_quality.h"
#include "tumbler/meshes/hex_mesh_vtu.h"
#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/meshes/profile_outline.h"

namespace tumbler::meshes {
namespace {

using test::cross;
using test::dot;
using test::kDeg;
using test::kPi;
using test::P2;
using test::sub;
using test::V3;
using Key = std::array<std::uint32_t, 4>;

constexpr double kR = 0.705, kT = 0.04, kH = 0.10, kBase = 0.10, kTop = 0.04, kL = 0.1;

double norm(const V3& a) {
  return std::sqrt(dot(a, a));
}

/// The four vertices of local face (axis a, side s) of a lexicographic hex: those whose bit a is
/// s, in the order of the two remaining bits.
Key local_face(const std::array<std::uint32_t, 8>& cell, int axis, int side) {
  Key k{};
  int n = 0;
  for (int v = 0; v < 8; ++v) {
    if (((v >> axis) & 1) == side)
      k[n++] = cell[v];
  }
  return k;
}

Key sorted(Key k) {
  std::sort(k.begin(), k.end());
  return k;
}

/// Sorted face key -> the cells having it.
std::map<Key, std::vector<std::size_t>> face_cells(const HexMesh& m) {
  std::map<Key, std::vector<std::size_t>> f;
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side)
        f[sorted(local_face(m.cells[c], axis, side))].push_back(c);
    }
  }
  return f;
}

/// det of the three edges leaving corner (i, j, k) along +i, +j, +k.
double corner_det(const HexMesh& m, std::size_t c, int corner, double* scaled = nullptr) {
  const int b[3] = {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1};
  V3 e[3];
  for (int a = 0; a < 3; ++a) {
    int lo = corner & ~(1 << a), hi = corner | (1 << a);
    e[a] = sub(m.vertices[m.cells[c][hi]], m.vertices[m.cells[c][lo]]);
  }
  (void)b;
  const double det = dot(cross(e[0], e[1]), e[2]);
  if (scaled != nullptr)
    *scaled = det / (norm(e[0]) * norm(e[1]) * norm(e[2]));
  return det;
}

V3 centroid(const HexMesh& m, const std::uint32_t* v, int n) {
  V3 c{0, 0, 0};
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d)
      c[d] += m.vertices[v[i]][d] / n;
  }
  return c;
}

V3 face_normal(const HexMesh& m, const BoundaryFace& f) {
  const V3& x0 = m.vertices[f.vertices[0]];
  return cross(sub(m.vertices[f.vertices[1]], x0), sub(m.vertices[f.vertices[2]], x0));
}

/// Volume of a cell that is a planar quad extruded along z: shoelace area of its bottom times
/// its height (the generated cells all are).
double prism_volume(const HexMesh& m, std::size_t c) {
  const auto& v = m.cells[c];
  std::vector<P2> q;
  for (int i : {0, 1, 3, 2})
    q.push_back({m.vertices[v[i]][0], m.vertices[v[i]][1]});
  return test::signed_area(q) * (m.vertices[v[4]][2] - m.vertices[v[0]][2]);
}

/// Face area (faces are planar parallelograms here: rectangles or flat quads).
double face_area(const HexMesh& m, const BoundaryFace& f) {
  const V3& a = m.vertices[f.vertices[0]];
  const V3& b = m.vertices[f.vertices[1]];
  const V3& c = m.vertices[f.vertices[2]];
  const V3& d = m.vertices[f.vertices[3]];
  // Two triangles (a, b, d) and (a, d, c).
  return 0.5 * norm(cross(sub(b, a), sub(d, a))) + 0.5 * norm(cross(sub(d, a), sub(c, a)));
}

double math_phi(const LinerProfile& p, int k) {
  return (180.0 + p.first_lifter_angle_deg) * kDeg + 2.0 * kPi / p.lifter_count * k;
}

/// Exact cross-section area of one lifter: the sharp polygon (trailing foot ... leading foot,
/// closed by the chord at the feet), plus the circular segment between that chord and the plate
/// arc, less r^2 (tan(theta / 2) - theta / 2) for each fillet of turn theta.
double lifter_area(const LinerProfile& p) {
  const double r = p.liner_radius, hb = p.lifter_base_width / 2, ht = p.lifter_top_width / 2;
  const double h = p.lifter_height;
  const double a = p.lifter_face_angle_deg * kDeg;
  const double hc = (hb - ht) / std::tan(a);
  const double v0 = r - std::sqrt(r * r - hb * hb);
  const std::vector<P2> poly = {{-hb, v0}, {-hb, h - hc}, {-ht, h},
                                {ht, h},   {hb, h - hc},  {hb, v0}};
  const double beta = 2 * std::asin(hb / r);
  // The corners run up the trailing side, over the top and down: clockwise in (u, v).
  double area = -test::signed_area(poly) + r * r * (beta - std::sin(beta)) / 2;
  const double cr = p.lifter_corner_radius;
  auto corner = [&](double theta) { return cr * cr * (std::tan(theta / 2) - theta / 2); };
  if (hc > 0)
    area -= 2 * (corner(a) + corner(kPi / 2 - a));
  else
    area -= 2 * corner(kPi / 2);
  return area;
}

/// Circular segment between a chord of length c and its arc of radius r.
double segment_area(double r, double c) {
  const double delta = 2 * std::asin(std::min(1.0, c / (2 * r)));
  return r * r * (delta - std::sin(delta)) / 2;
}

/// Length and height (z extent) of a boundary face that is an extruded edge.
std::pair<double, double> edge_and_height(const HexMesh& m, const BoundaryFace& f) {
  const V3& a = m.vertices[f.vertices[0]];
  const V3& b = m.vertices[f.vertices[1]];
  const V3& c = m.vertices[f.vertices[2]];
  return {std::hypot(b[0] - a[0], b[1] - a[1]), c[2] - a[2]};
}

/// The meshed volume predicted from the exact one and the chords the mesh uses: the bolted face's
/// chords cut off circular segments of radius R + t, the plate surface's chords in the gaps add
/// segments of radius R, fillet chords cut off segments of the fillet radius.
double predicted_volume(const LinerProfile& p, const HexMesh& m, double length) {
  const double r = p.liner_radius, ro = r + p.plate_thickness;
  double v = (kPi * (ro * ro - r * r) + p.lifter_count * lifter_area(p)) * length;
  for (const BoundaryFace& f : m.faces) {
    const auto [c, dz] = edge_and_height(m, f);
    if (f.boundary == LinerBoundary::bolted_face)
      v -= segment_area(ro, c) * dz;
    if (f.boundary == LinerBoundary::contact_surface && f.part == 0)
      v += segment_area(r, c) * dz;
    if (f.boundary == LinerBoundary::contact_surface &&
        f.part == static_cast<int>(SurfacePart::fillet))
      v -= segment_area(p.lifter_corner_radius, c) * dz;
  }
  return v;
}

double total_volume(const HexMesh& m) {
  double v = 0;
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    v += prism_volume(m, c);
  return v;
}

/// Structural checks that every mesh must pass: sizes, right-handed cells, watertight and
/// conforming, boundary faces outward and each on exactly one cell.
void expect_valid(const HexMesh& m) {
  ASSERT_EQ(m.cell_material.size(), m.cells.size());
  ASSERT_EQ(m.cell_lifter.size(), m.cells.size());
  for (const auto& cell : m.cells) {
    for (std::uint32_t v : cell)
      ASSERT_LT(v, m.vertices.size());
  }
  std::size_t bad = 0;
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    for (int k = 0; k < 8; ++k)
      bad += corner_det(m, c, k) > 0 ? 0 : 1;
  }
  EXPECT_EQ(bad, 0u) << "corners with a non-positive Jacobian";

  const auto fc = face_cells(m);
  std::map<Key, std::size_t> boundary;  // sorted key -> index in faces
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto [it, added] = boundary.emplace(sorted(m.faces[f].vertices), f);
    EXPECT_TRUE(added) << "face " << f << " repeats face " << it->second;
  }
  std::size_t open = 0, shared_by_more = 0, interior_in_faces = 0, not_a_face = 0;
  for (const auto& [key, cells] : fc) {
    if (cells.size() == 1 && boundary.count(key) == 0)
      ++open;
    if (cells.size() > 2)
      ++shared_by_more;
    if (cells.size() == 2 && boundary.count(key) != 0)
      ++interior_in_faces;
  }
  for (const auto& [key, f] : boundary)
    not_a_face += fc.count(key) == 0 ? 1 : 0;
  EXPECT_EQ(open, 0u) << "cell faces on no other cell that are missing from faces";
  EXPECT_EQ(shared_by_more, 0u) << "faces shared by more than two cells";
  EXPECT_EQ(interior_in_faces, 0u) << "interior faces listed as boundary faces";
  EXPECT_EQ(not_a_face, 0u) << "boundary faces that are no cell's face";

  // Outward: the face normal points away from the centroid of the cell that owns it.
  std::size_t inward = 0;
  for (const BoundaryFace& f : m.faces) {
    const auto it = fc.find(sorted(f.vertices));
    if (it == fc.end())
      continue;
    const std::size_t c = it->second.front();
    const V3 d = sub(centroid(m, f.vertices.data(), 4), centroid(m, m.cells[c].data(), 8));
    inward += dot(face_normal(m, f), d) > 0 ? 0 : 1;
  }
  EXPECT_EQ(inward, 0u) << "boundary faces whose normal points into the rubber";
}

HexMeshControls slice(double length) {
  HexMeshControls c;
  c.z1 = length;
  return c;
}

// The pilot-mill default (LinerProfile defaults, default controls, 0.1 m slice). Scheme counts:
// n_u = ceil(0.1 / 0.015) = 7 -> 8 (even); rows 5 up to the chamfer start (0.07 m) and 2 on the
// chamfer; n_t = ceil(0.04 / 0.015) = 3; the 21.87 deg gap (0.2691 m of arc) in chords <= 0.015 m
// takes 18; n_z = 8. Cells = 12 (8 * 7 + (8 + 18) * 3) * 8 = 12864 (the reference model had
// 11 620).
TEST(LinerHexMesh, PilotMillDefaultCounts) {
  const HexMesh m = make_liner_hex_mesh(LinerProfile{}, HexMeshControls{});
  const HexMeshQuality q = measure_quality(m);
  std::printf(
      "pilot-mill default hex mesh: %zu cells, %zu vertices, %zu boundary faces, min "
      "scaled Jacobian %.4f, max aspect ratio %.3f, edges %.4g..%.4g m, volume %.9g m^3\n",
      q.cells, q.vertices, q.boundary_faces, q.min_scaled_jacobian, q.max_aspect_ratio, q.min_edge,
      q.max_edge, q.volume);
  const double gap = (30 - 2 * std::asin(0.05 / kR) / kDeg) * kDeg;
  const int m_gap = static_cast<int>(std::ceil(gap / (2 * std::asin(0.0075 / kR))));
  EXPECT_EQ(m_gap, 18);
  EXPECT_EQ(m.cell_count(), 12u * (8 * 7 + (8 + m_gap) * 3) * 8);
  EXPECT_EQ(m.cell_count(), 12864u);
  // Nodes: 4 plate rings of 12 * 26 positions and 12 lifters of 9 * 7 nodes above their base,
  // on 9 layers.
  EXPECT_EQ(m.vertex_count(), (4u * 12 * 26 + 12 * 9 * 7) * 9);
  EXPECT_GT(m.cell_count(), 10000u);
  EXPECT_LT(m.cell_count(), 14000u);
  EXPECT_EQ(q.cells_by_material[0], 12u * 56 * 8);
  EXPECT_EQ(q.cells_by_material[1], 12u * 26 * 3 * 8);
  EXPECT_EQ(q.cells_by_material[2], 0u);
  EXPECT_EQ(q.faces_by_boundary[0], 12u * 26 * 8);
  EXPECT_EQ(q.faces_by_boundary[2], 12u * 26 * 3 + 12 * 56);
  EXPECT_EQ(q.faces_by_boundary[3], q.faces_by_boundary[2]);
  EXPECT_NEAR(q.volume, total_volume(m), 1e-12);
}

// Total volume: the plate annulus pi ((R + t)^2 - R^2) L plus 12 lifters (the region between the
// lifter outline and the plate arc). Sharp corners are exact; the only difference is the chords of
// the arcs: per bolted-face chord of angle delta the mesh misses (R + t)^2 (delta - sin delta) / 2
// per unit length, per plate-surface chord in the gaps it adds R^2 (delta - sin delta) / 2. With
// delta <= 0.015 / 0.705 rad that is at most pi (R + t)^2 delta^2 / 6 ~ 1.3e-4 m^2 against
// 0.29 m^2, i.e. below 5e-4 relative. The prediction with those segments must hold to round-off.
TEST(LinerHexMesh, VolumeExactUpToChords) {
  const LinerProfile p;
  const HexMesh m = make_liner_hex_mesh(p, HexMeshControls{});
  const double exact = (kPi * ((kR + kT) * (kR + kT) - kR * kR) + 12 * lifter_area(p)) * kL;
  const double v = total_volume(m);
  EXPECT_NEAR(v / exact, 1.0, 1e-3);
  const double delta = 0.015 / kR * (kR + kT) / kR;  // largest bolted chord angle, generously
  const double bound = kPi * (kR + kT) * (kR + kT) * delta * delta / 6 * kL;
  EXPECT_LT(std::abs(v - exact), bound);
  EXPECT_LT(std::abs(v - exact) / exact, 5e-4);
  EXPECT_NEAR(v, predicted_volume(p, m, kL), 1e-12 * exact);
  EXPECT_NEAR(measure_quality(m).volume, v, 1e-12 * exact);
}

// The same with fillets: their nodes lie on the arcs, so the mesh misses exactly the circular
// segments outside its fillet chords.
TEST(LinerHexMesh, VolumeWithFillets) {
  for (double cr : {0.005, 0.01, 0.02}) {
    SCOPED_TRACE(cr);
    LinerProfile p;
    p.lifter_corner_radius = cr;
    const HexMesh m = make_liner_hex_mesh(p, HexMeshControls{});
    const double exact = (kPi * ((kR + kT) * (kR + kT) - kR * kR) + 12 * lifter_area(p)) * kL;
    const double v = total_volume(m);
    EXPECT_NEAR(v / exact, 1.0, 1e-3);
    EXPECT_NEAR(v, predicted_volume(p, m, kL), 1e-12 * exact);
  }
}

// Every cell right-handed at all 8 corners, scaled Jacobian above 0.2 for the default (it is
// sin 45 deg: the chamfer meets the rows at 45 deg); boundary faces watertight and outward.
TEST(LinerHexMesh, DefaultIsValidAndWellShaped) {
  const HexMesh m = make_liner_hex_mesh(LinerProfile{}, HexMeshControls{});
  expect_valid(m);
  double min_scaled = 1;
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    for (int k = 0; k < 8; ++k) {
      double s;
      corner_det(m, c, k, &s);
      min_scaled = std::min(min_scaled, s);
    }
  }
  EXPECT_GT(min_scaled, 0.2);
  EXPECT_NEAR(min_scaled, std::sqrt(0.5), 1e-9);
  const HexMeshQuality q = measure_quality(m);
  EXPECT_NEAR(q.min_scaled_jacobian, min_scaled, 1e-12);
  EXPECT_GT(q.min_jacobian, 0);
  EXPECT_LT(q.max_aspect_ratio, 6);
}

// Consistent line orientation (what deal.II's GridTools::consistently_order_cells establishes):
// each cell edge runs from the vertex with bit a = 0 to the one with bit a = 1 along its axis a;
// every cell sharing an edge must run it the same way. So the Triangulation can be built from
// the cells as they are, with or without fillets and steel, and for a plain liner.
TEST(LinerHexMesh, LinesConsistentlyOriented) {
  for (int variant = 0; variant < 3; ++variant) {
    LinerProfile p;
    HexMeshControls c = slice(0.025);
    if (variant == 1) {
      p.lifter_corner_radius = 0.01;
      c.steel = LifterSteel::insert;
    }
    if (variant == 2)
      p.lifter_count = 0;
    const HexMesh m = make_liner_hex_mesh(p, c);
    std::map<std::pair<std::uint32_t, std::uint32_t>, bool> direction;  // (min, max) -> min first
    std::size_t disagree = 0;
    for (const auto& cell : m.cells) {
      for (int v = 0; v < 8; ++v) {
        for (int a = 0; a < 3; ++a) {
          if ((v >> a) & 1)
            continue;
          const std::uint32_t from = cell[v], to = cell[v | (1 << a)];
          const auto key = std::minmax(from, to);
          const auto [it, added] = direction.emplace(key, from < to);
          disagree += !added && it->second != (from < to) ? 1 : 0;
        }
      }
    }
    EXPECT_EQ(disagree, 0u) << "variant " << variant;
  }
}

// No two vertices closer than 1e-9 m (a grid of 1e-6 m buckets finds all close pairs).
TEST(LinerHexMesh, NoDuplicateVertices) {
  for (double cr : {0.0, 0.01}) {
    LinerProfile p;
    p.lifter_corner_radius = cr;
    HexMeshControls c;
    c.steel = LifterSteel::insert;
    const HexMesh m = make_liner_hex_mesh(p, c);
    std::map<std::array<long long, 3>, std::vector<std::size_t>> buckets;
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
      std::array<long long, 3> b;
      for (int d = 0; d < 3; ++d)
        b[d] = std::llround(std::floor(m.vertices[i][d] * 1e6));
      buckets[b].push_back(i);
    }
    std::size_t close = 0;
    for (const auto& [b, list] : buckets) {
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const auto it = buckets.find({b[0] + dx, b[1] + dy, b[2] + dz});
            if (it == buckets.end())
              continue;
            for (std::size_t i : list) {
              for (std::size_t j : it->second) {
                if (i < j && norm(sub(m.vertices[i], m.vertices[j])) < 1e-9)
                  ++close;
              }
            }
          }
        }
      }
    }
    EXPECT_EQ(close, 0u) << "corner radius " << cr;
  }
}

// Bolted faces at R + t (all four vertices), axial faces at z0 and z1 with normals -z and +z,
// contact faces nowhere near either.
TEST(LinerHexMesh, BoltedAndAxialFacesInPlace) {
  HexMeshControls c;
  c.z0 = -0.3;
  c.z1 = 0.2;
  const HexMesh m = make_liner_hex_mesh(LinerProfile{}, c);
  std::array<std::size_t, 5> count{};
  for (const BoundaryFace& f : m.faces) {
    ++count[static_cast<int>(f.boundary)];
    const V3 n = face_normal(m, f);
    for (std::uint32_t v : f.vertices) {
      const V3& x = m.vertices[v];
      const double r = std::hypot(x[0], x[1]);
      switch (f.boundary) {
        case LinerBoundary::bolted_face:
          EXPECT_NEAR(r, kR + kT, 1e-12);
          break;
        case LinerBoundary::axial_front:
          EXPECT_EQ(x[2], -0.3);
          break;
        case LinerBoundary::axial_back:
          EXPECT_EQ(x[2], 0.2);
          break;
        case LinerBoundary::contact_surface:
          EXPECT_LE(r, kR + 1e-12);
          break;
      }
    }
    if (f.boundary == LinerBoundary::axial_front) {
      EXPECT_LT(n[2], 0);
    }
    if (f.boundary == LinerBoundary::axial_back) {
      EXPECT_GT(n[2], 0);
    }
    if (f.boundary == LinerBoundary::bolted_face) {
      EXPECT_GT(n[0] * m.vertices[f.vertices[0]][0] + n[1] * m.vertices[f.vertices[0]][1], 0);
      EXPECT_EQ(f.part, -1);
      EXPECT_EQ(f.lifter, -1);
    }
  }
  // Axial faces: one per cross-section quad; 40 layers of 0.0125 m.
  EXPECT_EQ(count[3], m.cell_count() / 40);
  EXPECT_EQ(count[4], count[3]);
  // Faces come grouped by boundary id in increasing order.
  for (std::size_t f = 1; f < m.faces.size(); ++f)
    EXPECT_LE(m.faces[f - 1].boundary, m.faces[f].boundary);
}

double point_segment_distance(const P2& p, const P2& a, const P2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double s =
      std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(p[0] - a[0] - s * dx, p[1] - a[1] - s * dy);
}

double distance_to_outline(const ProfileOutline& o, const P2& p) {
  double best = 1e300;
  const std::size_t n = o.points.size();
  for (std::size_t i = 0; i < n; ++i)
    best = std::min(best, point_segment_distance(p, o.points[i], o.points[(i + 1) % n]));
  return best;
}

// Contact vertices lie on the outline of make_outline: exactly (1e-12) on lifter sides, chamfers
// and tops; on plates and fillets within the sagitta of the outline's own chords (at most
// max_segment_length long): r - sqrt(r^2 - l^2 / 4).
TEST(LinerHexMesh, ContactVerticesOnOutline) {
  for (double cr : {0.0, 0.01}) {
    SCOPED_TRACE(cr);
    LinerProfile p;
    p.lifter_corner_radius = cr;
    const ProfileOutline o = make_outline(p);
    const HexMesh m = make_liner_hex_mesh(p, slice(0.0125));
    const double l = p.max_segment_length;
    const double plate_sag = kR - std::sqrt(kR * kR - l * l / 4);
    const double fillet_sag = cr > 0 ? cr - std::sqrt(cr * cr - std::min(cr * cr, l * l / 4)) : 0;
    std::size_t checked = 0;
    for (const BoundaryFace& f : m.faces) {
      if (f.boundary != LinerBoundary::contact_surface)
        continue;
      for (std::uint32_t v : f.vertices) {
        const P2 x{m.vertices[v][0], m.vertices[v][1]};
        const double d = distance_to_outline(o, x);
        if (f.part == static_cast<int>(SurfacePart::plate)) {
          EXPECT_NEAR(std::hypot(x[0], x[1]), kR, 1e-12);
          EXPECT_LE(d, plate_sag * (1 + 1e-9));
        } else if (f.part == static_cast<int>(SurfacePart::fillet)) {
          EXPECT_LE(d, fillet_sag * (1 + 1e-9) + 1e-12);
        } else {
          // A vertex shared with a fillet face may be a fillet's tangent point: still exact.
          EXPECT_LT(d, 1e-12) << "part " << int(f.part);
        }
        ++checked;
      }
    }
    EXPECT_GT(checked, 1000u);
  }
}

// Contact area = outline perimeter times length, up to the chords: the straight pieces of both
// are exact, so lifting every plate chord of either to its arc (2 R asin(c / 2R)) must give the
// same true perimeter; and the plain areas agree within the chord error of both samplings.
TEST(LinerHexMesh, ContactAreaMatchesPerimeter) {
  const LinerProfile p;
  const ProfileOutline o = make_outline(p);
  const HexMesh m = make_liner_hex_mesh(p, HexMeshControls{});
  double area = 0, true_mesh = 0;
  for (const BoundaryFace& f : m.faces) {
    if (f.boundary != LinerBoundary::contact_surface)
      continue;
    const auto [c, dz] = edge_and_height(m, f);
    area += face_area(m, f);
    EXPECT_NEAR(face_area(m, f), c * dz, 1e-15);
    true_mesh += (f.part == 0 ? 2 * kR * std::asin(c / (2 * kR)) : c) * dz / kL;
  }
  double true_outline = 0, chord_error = 0;
  for (std::size_t i = 0; i < o.points.size(); ++i) {
    const P2& a = o.points[i];
    const P2& b = o.points[(i + 1) % o.points.size()];
    const double c = std::hypot(b[0] - a[0], b[1] - a[1]);
    const double arc = o.part[i] == SurfacePart::plate ? 2 * kR * std::asin(c / (2 * kR)) : c;
    true_outline += arc;
    chord_error += arc - c;
  }
  EXPECT_NEAR(true_mesh, true_outline, 1e-12 * true_outline);
  // Mesh chords (<= 0.015 m) lose less than the outline's (<= 0.02 m).
  EXPECT_LT(std::abs(area / kL - perimeter(o)), chord_error);
  EXPECT_NEAR(area / kL / perimeter(o), 1.0, 1e-4);
}

/// Winding number of the closed polygon around p (non-zero: inside).
int winding(const std::vector<P2>& poly, const P2& p) {
  int w = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const P2& a = poly[i];
    const P2& b = poly[(i + 1) % poly.size()];
    const double o = test::orient(a, b, p);
    if (a[1] <= p[1] && b[1] > p[1] && o > 0)
      ++w;
    if (a[1] > p[1] && b[1] <= p[1] && o < 0)
      --w;
  }
  return w;
}

// boundary_surface of the contact surface: two triangles per face tagged with the face index,
// normals into the mill: a step of 1 mm along the normal from each triangle's centroid lands in
// the charge region (inside the outline polygon), and on the plates the normal points toward the
// axis. The bolted surface's normals point away from the axis.
TEST(LinerHexMesh, ContactNormalsPointIntoMill) {
  const LinerProfile p;
  const ProfileOutline o = make_outline(p);
  const HexMesh m = make_liner_hex_mesh(p, slice(0.025));
  const SurfaceMesh s = boundary_surface(m, LinerBoundary::contact_surface);
  std::size_t contact = 0;
  for (const BoundaryFace& f : m.faces)
    contact += f.boundary == LinerBoundary::contact_surface ? 1 : 0;
  ASSERT_EQ(s.triangle_count(), 2 * contact);
  ASSERT_EQ(s.triangle_tag.size(), s.triangle_count());
  std::size_t outside = 0, plate_out = 0;
  for (std::size_t t = 0; t < s.triangle_count(); ++t) {
    const auto& tri = s.triangles[t];
    const V3 &a = s.vertices[tri[0]], &b = s.vertices[tri[1]], &c = s.vertices[tri[2]];
    V3 n = cross(sub(b, a), sub(c, a));
    const double len = norm(n);
    ASSERT_GT(len, 0);
    for (double& x : n)
      x /= len;
    EXPECT_NEAR(n[2], 0, 1e-12);
    const P2 g{(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3};
    if (winding(o.points, {g[0] + 1e-3 * n[0], g[1] + 1e-3 * n[1]}) == 0)
      ++outside;
    const BoundaryFace& f = m.faces.at(static_cast<std::size_t>(s.triangle_tag[t]));
    EXPECT_EQ(f.boundary, LinerBoundary::contact_surface);
    if (f.part == 0 && n[0] * g[0] + n[1] * g[1] >= 0)
      ++plate_out;
  }
  EXPECT_EQ(outside, 0u);
  EXPECT_EQ(plate_out, 0u);
  const SurfaceMesh bolted = boundary_surface(m, LinerBoundary::bolted_face);
  for (std::size_t t = 0; t < bolted.triangle_count(); ++t) {
    const auto& tri = bolted.triangles[t];
    const V3& a = bolted.vertices[tri[0]];
    const V3 n = cross(sub(bolted.vertices[tri[1]], a), sub(bolted.vertices[tri[2]], a));
    EXPECT_GT(n[0] * a[0] + n[1] * a[1], 0);
  }
  // Only the vertices the faces use: the contact surface has 2 layers of outline points.
  std::set<std::uint32_t> used;
  for (const BoundaryFace& f : m.faces) {
    if (f.boundary == LinerBoundary::contact_surface)
      used.insert(f.vertices.begin(), f.vertices.end());
  }
  EXPECT_EQ(s.vertex_count(), used.size());
}

// Parts: every lifter has faces on its trailing side, trailing chamfer, top, leading chamfer and
// leading side, each where that part is (lifter frame: sides at |u| = b/2 below the chamfer
// start, chamfers on the 45 deg lines, top at v = H, leading at u > 0); plate faces carry the
// index of the lifter before them and lie on the circle between that lifter and the next.
TEST(LinerHexMesh, ContactFacePartsAndLifters) {
  const LinerProfile p;
  const HexMesh m = make_liner_hex_mesh(p, slice(0.0125));
  std::map<std::pair<int, int>, int> count;  // (lifter, part) -> faces
  for (const BoundaryFace& f : m.faces) {
    if (f.boundary != LinerBoundary::contact_surface)
      continue;
    ASSERT_GE(f.lifter, 0);
    ASSERT_LT(f.lifter, 12);
    ++count[{f.lifter, f.part}];
    const double phi = math_phi(p, f.lifter);
    for (std::uint32_t v : f.vertices) {
      const P2 q = test::to_lifter_frame({m.vertices[v][0], m.vertices[v][1]}, phi, kR);
      const double u = q[0], h = q[1];
      switch (static_cast<SurfacePart>(f.part)) {
        case SurfacePart::leading_side:
        case SurfacePart::trailing_side:
          EXPECT_NEAR(std::abs(u), kBase / 2, 1e-12);
          EXPECT_LE(h, 0.07 + 1e-12);
          EXPECT_EQ(u > 0, f.part == static_cast<int>(SurfacePart::leading_side));
          break;
        case SurfacePart::leading_chamfer:
        case SurfacePart::trailing_chamfer:
          EXPECT_NEAR(h - 0.07, kBase / 2 - std::abs(u), 1e-12);
          EXPECT_GE(h, 0.07 - 1e-12);
          EXPECT_EQ(u > 0, f.part == static_cast<int>(SurfacePart::leading_chamfer));
          break;
        case SurfacePart::top:
          EXPECT_NEAR(h, kH, 1e-12);
          EXPECT_LE(std::abs(u), kTop / 2 + 1e-12);
          break;
        case SurfacePart::plate: {
          const double rel = test::angle_diff(std::atan2(m.vertices[v][1], m.vertices[v][0]), phi);
          EXPECT_GE(rel, std::asin(0.05 / kR) - 1e-12);
          EXPECT_LE(rel, 30 * kDeg - std::asin(0.05 / kR) + 1e-12);
          break;
        }
        default:
          ADD_FAILURE() << "unexpected part " << int(f.part);
      }
    }
  }
  for (int k = 0; k < 12; ++k) {
    // One layer: 5 side rows, 2 chamfer rows, 8 top columns, 18 plate chords.
    EXPECT_EQ((count[{k, int(SurfacePart::trailing_side)}]), 5);
    EXPECT_EQ((count[{k, int(SurfacePart::leading_side)}]), 5);
    EXPECT_EQ((count[{k, int(SurfacePart::trailing_chamfer)}]), 2);
    EXPECT_EQ((count[{k, int(SurfacePart::leading_chamfer)}]), 2);
    EXPECT_EQ((count[{k, int(SurfacePart::top)}]), 8);
    EXPECT_EQ((count[{k, int(SurfacePart::plate)}]), 18);
  }
}

// Fillets: faces on the arcs are tagged fillet, and a lifter then has fillet faces on both sides.
TEST(LinerHexMesh, FilletFacesTagged) {
  LinerProfile p;
  p.lifter_corner_radius = 0.01;
  const HexMesh m = make_liner_hex_mesh(p, slice(0.0125));
  std::map<int, int> fillets;
  for (const BoundaryFace& f : m.faces) {
    if (f.part != static_cast<int>(SurfacePart::fillet))
      continue;
    ++fillets[f.lifter];
    const double phi = math_phi(p, f.lifter);
    for (std::uint32_t v : f.vertices) {
      const P2 q = test::to_lifter_frame({m.vertices[v][0], m.vertices[v][1]}, phi, kR);
      // Between the side-chamfer tangent point and the top.
      EXPECT_GT(q[1], 0.07 - 0.01 * std::tan(22.5 * kDeg) - 1e-12);
      EXPECT_LE(q[1], kH + 1e-12);
    }
  }
  ASSERT_EQ(fillets.size(), 12u);
  for (const auto& [k, n] : fillets)
    EXPECT_GE(n, 4) << k;  // two corners a side
}

// Materials and lifter indices without steel: lifter cells lie above the plate circle (all
// vertices at radius <= R), plate cells in the annulus; cell_lifter of a lifter cell is the lifter
// whose centre line is nearest, of a plate cell the lifter at or before it.
TEST(LinerHexMesh, MaterialsWithoutSteel) {
  const LinerProfile p;
  const HexMesh m = make_liner_hex_mesh(p, slice(0.0125));
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    const LinerMaterial mat = m.cell_material[c];
    ASSERT_NE(mat, LinerMaterial::steel);
    const V3 g = centroid(m, m.cells[c].data(), 8);
    const double r = std::hypot(g[0], g[1]);
    const double rel = test::angle_diff(std::atan2(g[1], g[0]), math_phi(p, m.cell_lifter[c]));
    if (mat == LinerMaterial::lifter) {
      EXPECT_LT(r, kR);
      EXPECT_LT(std::abs(rel), 5 * kDeg);
    } else {
      EXPECT_GT(r, kR);
      EXPECT_LT(r, kR + kT);
      EXPECT_GT(rel, -std::asin(0.05 / kR));
      EXPECT_LT(rel, 30 * kDeg);
    }
  }
}

// Insert: steel volume = insert_width * (top - bottom) * L per lifter, exactly (its cells are
// rectangles with the insert's sides as grid lines), and all steel lies inside the insert.
TEST(LinerHexMesh, InsertSteelVolume) {
  const LinerProfile p;
  HexMeshControls c;
  c.steel = LifterSteel::insert;
  c.insert_width = 0.05;
  c.insert_bottom = 0.012;
  c.insert_top = 0.062;
  const HexMesh m = make_liner_hex_mesh(p, c);
  expect_valid(m);
  std::vector<double> steel(12, 0.0);
  for (std::size_t i = 0; i < m.cells.size(); ++i) {
    if (m.cell_material[i] != LinerMaterial::steel)
      continue;
    steel.at(m.cell_lifter[i]) += prism_volume(m, i);
    for (std::uint32_t v : m.cells[i]) {
      const P2 q = test::to_lifter_frame({m.vertices[v][0], m.vertices[v][1]},
                                         math_phi(p, m.cell_lifter[i]), kR);
      EXPECT_LE(std::abs(q[0]), 0.025 + 1e-12);
      EXPECT_GE(q[1], 0.012 - 1e-12);
      EXPECT_LE(q[1], 0.062 + 1e-12);
    }
  }
  const double expected = 0.05 * (0.062 - 0.012) * kL;
  for (double s : steel)
    EXPECT_NEAR(s, expected, 1e-12 * expected);
  // The rubber keeps the whole volume less the steel.
  EXPECT_NEAR(total_volume(m), predicted_volume(p, m, kL), 1e-12 * total_volume(m));
}

// Cap: steel is the top of the lifter, v >= H - t. Its cross-section, for t <= hc inside the
// chamfers, is the trapezoid t (top + t tan a) (the width grows by 2 tan a per unit depth,
// tan a = (b - top) / 2 / hc = 1 here); for t > hc it adds the parallel part b (t - hc).
TEST(LinerHexMesh, CapSteelVolume) {
  const LinerProfile p;
  for (double t : {0.01, 0.03, 0.05}) {
    SCOPED_TRACE(t);
    HexMeshControls c;
    c.steel = LifterSteel::cap;
    c.cap_thickness = t;
    const HexMesh m = make_liner_hex_mesh(p, c);
    expect_valid(m);
    double steel = 0;
    std::size_t steel_top_faces = 0;
    for (std::size_t i = 0; i < m.cells.size(); ++i) {
      if (m.cell_material[i] == LinerMaterial::steel)
        steel += prism_volume(m, i);
    }
    const double hc = 0.03, tan_a = 1.0;
    const double area =
        t <= hc ? t * (kTop + t * tan_a) : hc * (kTop + hc * tan_a) + kBase * (t - hc);
    EXPECT_NEAR(steel, 12 * area * kL, 1e-12 * area);
    // The cap is exposed: the top faces belong to steel cells.
    const auto fc = face_cells(m);
    for (const BoundaryFace& f : m.faces) {
      if (f.part == static_cast<int>(SurfacePart::top)) {
        const std::size_t cell = fc.at(sorted(f.vertices)).front();
        steel_top_faces += m.cell_material[cell] == LinerMaterial::steel ? 1 : 0;
      }
    }
    EXPECT_EQ(steel_top_faces, 12u * 8 * 8);
  }
}

// Halving all element sizes multiplies the cell count by about 8 (7.4 here: ceil() rounds the
// coarse counts up more).
TEST(LinerHexMesh, RefinementMultipliesCellsByEight) {
  const LinerProfile p;
  HexMeshControls c;
  const std::size_t coarse = make_liner_hex_mesh(p, c).cell_count();
  c.profile_element_size /= 2;
  c.thickness_element_size /= 2;
  c.axial_element_size /= 2;
  const HexMesh fine = make_liner_hex_mesh(p, c);
  const double ratio = static_cast<double>(fine.cell_count()) / coarse;
  EXPECT_GT(ratio, 6.5);
  EXPECT_LT(ratio, 9.5);
  EXPECT_NEAR(total_volume(fine), predicted_volume(p, fine, kL), 1e-12);
  EXPECT_GT(measure_quality(fine).min_scaled_jacobian, 0.2);
}

// The sensor points: the tip of lifter k is a mesh vertex on a top face of lifter k (u = 0 is a
// column line), the base a vertex on the plate surface at radius R on lifter k's centre line,
// shared by lifter k's cells; on every layer.
TEST(LinerHexMesh, TipAndBaseAreMeshVertices) {
  for (auto steel : {LifterSteel::none, LifterSteel::insert}) {
    const LinerProfile p;
    HexMeshControls c;
    c.steel = steel;
    const HexMesh m = make_liner_hex_mesh(p, c);
    std::map<V3, std::uint32_t> index;
    for (std::uint32_t v = 0; v < m.vertices.size(); ++v)
      index[m.vertices[v]] = v;
    std::set<std::uint32_t> top_vertices;
    for (const BoundaryFace& f : m.faces) {
      if (f.part == static_cast<int>(SurfacePart::top))
        top_vertices.insert(f.vertices.begin(), f.vertices.end());
    }
    for (unsigned k = 0; k < 12; ++k) {
      for (double z : {0.0, 0.05, 0.1}) {
        const auto tb = lifter_tip_and_base(p, k, z);
        const double phi = math_phi(p, static_cast<int>(k));
        EXPECT_NEAR(tb[0][0], (kR - kH) * std::cos(phi), 1e-15);
        EXPECT_NEAR(tb[0][1], (kR - kH) * std::sin(phi), 1e-15);
        EXPECT_NEAR(tb[1][0], kR * std::cos(phi), 1e-15);
        EXPECT_NEAR(tb[1][1], kR * std::sin(phi), 1e-15);
        const auto tip = index.find(tb[0]);
        const auto base = index.find(tb[1]);
        ASSERT_NE(tip, index.end()) << "lifter " << k << " z " << z;
        ASSERT_NE(base, index.end()) << "lifter " << k << " z " << z;
        EXPECT_EQ(top_vertices.count(tip->second), 1u);
        bool base_in_lifter = false;
        for (std::size_t i = 0; i < m.cells.size(); ++i) {
          if (m.cell_lifter[i] == static_cast<int>(k) && m.cell_material[i] != LinerMaterial::plate)
            base_in_lifter = base_in_lifter ||
                             std::count(m.cells[i].begin(), m.cells[i].end(), base->second) > 0;
        }
        EXPECT_TRUE(base_in_lifter);
      }
    }
  }
  EXPECT_THROW(lifter_tip_and_base(LinerProfile{}, 12, 0.0), std::out_of_range);
}

// A plain liner (no lifters) is the annulus alone: plate cells only, the whole circumference
// contact surface of plate faces, volume exact up to the chords.
TEST(LinerHexMesh, PlainLiner) {
  LinerProfile p;
  p.lifter_count = 0;
  const HexMesh m = make_liner_hex_mesh(p, HexMeshControls{});
  expect_valid(m);
  for (LinerMaterial mat : m.cell_material)
    EXPECT_EQ(mat, LinerMaterial::plate);
  for (std::int32_t k : m.cell_lifter)
    EXPECT_EQ(k, 0);
  double area = 0;
  for (const BoundaryFace& f : m.faces) {
    if (f.boundary == LinerBoundary::contact_surface) {
      EXPECT_EQ(f.part, static_cast<int>(SurfacePart::plate));
      area += face_area(m, f);
    }
  }
  EXPECT_NEAR(area / (2 * kPi * kR * kL), 1.0, 1e-4);
  EXPECT_NEAR(total_volume(m), predicted_volume(p, m, kL), 1e-12);
  EXPECT_NEAR(total_volume(m) / (kPi * ((kR + kT) * (kR + kT) - kR * kR) * kL), 1.0, 1e-3);
  EXPECT_THROW(lifter_tip_and_base(p, 0, 0.0), std::out_of_range);
}

// Top as wide as the base (no chamfer): a rectangular lifter, with and without fillets.
TEST(LinerHexMesh, RectangularLifter) {
  for (double cr : {0.0, 0.02}) {
    SCOPED_TRACE(cr);
    LinerProfile p;
    p.lifter_top_width = p.lifter_base_width;
    p.lifter_corner_radius = cr;
    const HexMesh m = make_liner_hex_mesh(p, slice(0.025));
    expect_valid(m);
    for (const BoundaryFace& f : m.faces) {
      EXPECT_NE(f.part, static_cast<int>(SurfacePart::leading_chamfer));
      EXPECT_NE(f.part, static_cast<int>(SurfacePart::trailing_chamfer));
    }
    EXPECT_NEAR(total_volume(m), predicted_volume(p, m, 0.025), 1e-12);
    EXPECT_GT(measure_quality(m).min_scaled_jacobian, 0.2);
  }
}

// Whatever the profile and controls (lifter counts, shapes, fillets, steel, coarse and fine
// sizes), an accepted combination gives a valid mesh with the predicted volume.
TEST(LinerHexMesh, ParameterSweepStaysValid) {
  int meshed = 0;
  for (unsigned n : {1u, 3u, 12u, 24u}) {
    for (double face : {20.0, 45.0, 70.0}) {
      for (double cr : {0.0, 0.008}) {
        for (double size : {0.01, 0.05}) {
          for (LifterSteel steel : {LifterSteel::none, LifterSteel::insert, LifterSteel::cap}) {
            LinerProfile p;
            p.lifter_count = n;
            p.lifter_face_angle_deg = face;
            p.lifter_corner_radius = cr;
            HexMeshControls c = slice(0.02);
            c.profile_element_size = size;
            c.steel = steel;
            c.insert_top = 0.04;
            try {
              check_controls(p, c);
            } catch (const std::invalid_argument&) {
              continue;
            }
            SCOPED_TRACE(testing::Message() << "n " << n << " face " << face << " r " << cr
                                            << " size " << size << " steel " << int(steel));
            const HexMesh m = make_liner_hex_mesh(p, c);
            expect_valid(m);
            const double v = total_volume(m);
            EXPECT_NEAR(v, predicted_volume(p, m, 0.02), 1e-11 * v);
            ++meshed;
          }
        }
      }
    }
  }
  EXPECT_GT(meshed, 80);
}

/// The MeshError of make_liner_hex_mesh (parameter and message), or empty strings.
std::pair<std::string, std::string> mesh_error(const LinerProfile& p, const HexMeshControls& c) {
  try {
    make_liner_hex_mesh(p, c);
  } catch (const MeshError& e) {
    return {e.parameter(), e.what()};
  }
  return {};
}

// Bad controls: each names its parameter (the case-file entry) and says the allowed range.
TEST(LinerHexMesh, ControlErrors) {
  const LinerProfile p;
  struct Case {
    const char* name;
    void (*edit)(HexMeshControls&, LinerProfile&);
    const char* parameter;
    const char* range;  // text the message must contain
  };
  const Case cases[] = {
      {"zero profile size", [](HexMeshControls& c, LinerProfile&) { c.profile_element_size = 0; },
       "Profile element size", "must be positive"},
      {"negative profile size",
       [](HexMeshControls& c, LinerProfile&) { c.profile_element_size = -0.01; },
       "Profile element size", "must be positive"},
      {"NaN thickness size",
       [](HexMeshControls& c, LinerProfile&) { c.thickness_element_size = std::nan(""); },
       "Thickness element size", "must be positive"},
      {"zero axial size", [](HexMeshControls& c, LinerProfile&) { c.axial_element_size = 0; },
       "Axial element size", "must be positive"},
      {"z1 == z0", [](HexMeshControls& c, LinerProfile&) { c.z1 = c.z0; }, "Length",
       "must be positive"},
      {"z1 < z0", [](HexMeshControls& c, LinerProfile&) { c.z1 = -1; }, "Length", "z0 < z < z1"},
      {"bad steel",
       [](HexMeshControls& c, LinerProfile&) { c.steel = static_cast<LifterSteel>(7); }, "Steel",
       "none, insert, cap"},
      {"steel on a plain liner",
       [](HexMeshControls& c, LinerProfile& q) {
         c.steel = LifterSteel::cap;
         q.lifter_count = 0;
       },
       "Steel", "needs lifters"},
      {"insert as wide as the lifter",
       [](HexMeshControls& c, LinerProfile&) {
         c.steel = LifterSteel::insert;
         c.insert_width = 0.1;
       },
       "Insert width", "less than the lifter base width (0.1 m)"},
      {"insert of no width",
       [](HexMeshControls& c, LinerProfile&) {
         c.steel = LifterSteel::insert;
         c.insert_width = 0;
       },
       "Insert width", "greater than 0"},
      {"insert into the plate",
       [](HexMeshControls& c, LinerProfile&) {
         c.steel = LifterSteel::insert;
         c.insert_bottom = 0;
       },
       "Insert bottom", "greater than 0.00177"},
      {"insert above the sides",
       [](HexMeshControls& c, LinerProfile&) {
         c.steel = LifterSteel::insert;
         c.insert_bottom = 0.08;
         c.insert_top = 0.09;
       },
       "Insert bottom", "less than 0.07"},
      {"insert into the chamfer",
       [](HexMeshControls& c, LinerProfile&) {
         c.steel = LifterSteel::insert;
         c.insert_top = 0.08;
       },
       "Insert top", "at most 0.07"},
      {"insert upside down",
       [](HexMeshControls& c, LinerProfile&) {
         c.steel = LifterSteel::insert;
         c.insert_bottom = 0.05;
         c.insert_top = 0.03;
       },
       "Insert top", "greater than Insert bottom (0.05 m)"},
      {"cap as thick as the lifter",
       [](HexMeshControls& c, LinerProfile&) {
         c.steel = LifterSteel::cap;
         c.cap_thickness = 0.1;
       },
       "Cap thickness", "less than 0.0982"},
      {"cap of no thickness",
       [](HexMeshControls& c, LinerProfile&) {
         c.steel = LifterSteel::cap;
         c.cap_thickness = 0;
       },
       "Cap thickness", "greater than 0"},
      {"fillets eating the top",
       [](HexMeshControls&, LinerProfile& q) { q.lifter_corner_radius = 0.045; },
       "Lifter corner radius", "at most 0.0434"},
      {"absurdly fine profile",
       [](HexMeshControls& c, LinerProfile&) { c.profile_element_size = 1e-5; },
       "Profile element size", "likely unit mistake"},
      {"absurdly fine axial",
       [](HexMeshControls& c, LinerProfile&) { c.axial_element_size = 1e-9; }, "Axial element size",
       "likely unit mistake"},
  };
  for (const Case& k : cases) {
    HexMeshControls c;
    LinerProfile q = p;
    k.edit(c, q);
    const auto [parameter, message] = mesh_error(q, c);
    EXPECT_EQ(parameter, k.parameter) << k.name << ": " << message;
    EXPECT_NE(message.find(k.range), std::string::npos) << k.name << ": " << message;
    EXPECT_NE(message.find(k.parameter), std::string::npos) << k.name << ": " << message;
    EXPECT_THROW(check_controls(q, c), MeshError) << k.name;
  }
  // The steel's controls are not checked when there is no steel.
  HexMeshControls c;
  c.insert_width = -1;
  c.cap_thickness = -1;
  EXPECT_NO_THROW(check_controls(p, c));
  // A bad profile is the profile's error.
  LinerProfile bad;
  bad.liner_radius = -1;
  EXPECT_THROW(make_liner_hex_mesh(bad, HexMeshControls{}), ProfileError);
  EXPECT_THROW(check_controls(bad, HexMeshControls{}), ProfileError);
}

TEST(HexMesh, Names) {
  EXPECT_STREQ(to_string(LinerBoundary::bolted_face), "bolted face");
  EXPECT_STREQ(to_string(LinerBoundary::contact_surface), "contact surface");
  EXPECT_STREQ(to_string(LinerBoundary::axial_front), "axial front");
  EXPECT_STREQ(to_string(LinerBoundary::axial_back), "axial back");
  EXPECT_STREQ(to_string(LinerMaterial::lifter), "lifter");
  EXPECT_STREQ(to_string(LinerMaterial::plate), "plate");
  EXPECT_STREQ(to_string(LinerMaterial::steel), "steel");
}

/// A one-cell mesh of the unit cube, its vertices mapped by f.
template <class F>
HexMesh one_cell(F f) {
  HexMesh m;
  for (int v = 0; v < 8; ++v)
    m.vertices.push_back(f(V3{double(v & 1), double((v >> 1) & 1), double((v >> 2) & 1)}));
  m.cells.push_back({0, 1, 2, 3, 4, 5, 6, 7});
  m.cell_material.push_back(LinerMaterial::plate);
  m.cell_lifter.push_back(-1);
  return m;
}

TEST(HexMeshQuality, UnitCube) {
  const HexMeshQuality q = measure_quality(one_cell([](V3 x) { return x; }));
  EXPECT_EQ(q.cells, 1u);
  EXPECT_EQ(q.vertices, 8u);
  EXPECT_EQ(q.cells_by_material[1], 1u);
  EXPECT_DOUBLE_EQ(q.min_jacobian, 1.0);
  EXPECT_DOUBLE_EQ(q.min_scaled_jacobian, 1.0);
  EXPECT_DOUBLE_EQ(q.max_aspect_ratio, 1.0);
  EXPECT_DOUBLE_EQ(q.min_edge, 1.0);
  EXPECT_DOUBLE_EQ(q.max_edge, 1.0);
  EXPECT_NEAR(q.volume, 1.0, 1e-15);
}

// Shear x += 0.5 z: the k edges lean by atan 0.5, so the scaled Jacobian is 1 / sqrt(1.25) and
// the aspect ratio sqrt(1.25); the volume stays 1. A box 2 x 1 x 0.5 has aspect 4, volume 1.
// A trapezoidal (non-parallelogram) cell gets the exact trilinear volume.
TEST(HexMeshQuality, ShearedAndStretched) {
  HexMeshQuality q = measure_quality(one_cell([](V3 x) {
    return V3{x[0] + 0.5 * x[2], x[1], x[2]};
  }));
  EXPECT_NEAR(q.min_scaled_jacobian, 1 / std::sqrt(1.25), 1e-15);
  EXPECT_LT(q.min_scaled_jacobian, 1.0);
  EXPECT_NEAR(q.max_aspect_ratio, std::sqrt(1.25), 1e-15);
  EXPECT_NEAR(q.volume, 1.0, 1e-15);
  q = measure_quality(one_cell([](V3 x) { return V3{2 * x[0], x[1], 0.5 * x[2]}; }));
  EXPECT_NEAR(q.max_aspect_ratio, 4.0, 1e-15);
  EXPECT_NEAR(q.volume, 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(q.min_scaled_jacobian, 1.0);
  // x scaled by (1 + y) (1 + z): volume = int (1 + y)(1 + z) = 2.25.
  q = measure_quality(one_cell([](V3 x) {
    return V3{x[0] * (1 + x[1]) * (1 + x[2]), x[1], x[2]};
  }));
  EXPECT_NEAR(q.volume, 2.25, 1e-14);
  // Inverted (mirrored) cell: negative Jacobian.
  q = measure_quality(one_cell([](V3 x) { return V3{-x[0], x[1], x[2]}; }));
  EXPECT_LT(q.min_jacobian, 0);
  EXPECT_LT(q.min_scaled_jacobian, 0);
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The value of attribute `name="..."` at its first occurrence.
long long attribute(const std::string& text, const std::string& name) {
  const std::size_t at = text.find(name + "=\"");
  if (at == std::string::npos)
    return -1;
  return std::stoll(text.substr(at + name.size() + 2));
}

TEST(HexMeshVtu, CountsAndNoPartialFile) {
  const HexMesh m = make_liner_hex_mesh(LinerProfile{}, slice(0.025));
  const std::string path = tumbler::test::test_file("liner.vtu");
  std::remove(path.c_str());
  write_hex_mesh_vtu(m, path);
  const std::string text = read_text(path);
  EXPECT_EQ(attribute(text, "NumberOfCells"), static_cast<long long>(m.cell_count()));
  EXPECT_EQ(attribute(text, "NumberOfPoints"), static_cast<long long>(m.vertex_count()));
  EXPECT_NE(text.find("Name=\"material\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"lifter\""), std::string::npos);
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
  EXPECT_FALSE(std::ifstream(path + ".partial").good());

  // The first cell's connectivity is its lexicographic vertices in VTK order (2 <-> 3, 6 <-> 7).
  const std::size_t conn = text.find("Name=\"connectivity\"");
  std::istringstream in(text.substr(text.find('\n', conn) + 1));
  std::array<std::uint32_t, 8> first;
  for (auto& v : first)
    in >> v;
  const auto& c = m.cells[0];
  EXPECT_EQ(first, (std::array<std::uint32_t, 8>{c[0], c[1], c[3], c[2], c[4], c[5], c[7], c[6]}));

  const std::string faces = tumbler::test::test_file("liner_boundary.vtu");
  write_boundary_vtu(m, faces);
  const std::string ftext = read_text(faces);
  EXPECT_EQ(attribute(ftext, "NumberOfCells"), static_cast<long long>(m.faces.size()));
  for (const char* name : {"boundary", "part", "lifter"})
    EXPECT_NE(ftext.find("Name=\"" + std::string(name) + "\""), std::string::npos) << name;
  EXPECT_FALSE(std::ifstream(faces + ".partial").good());

  EXPECT_THROW(write_hex_mesh_vtu(m, "/nonexistent-dir/x.vtu"), std::runtime_error);
}

}  // namespace
}  // namespace tumbler::meshes
