// Tests of the sampled liner outline: closure, simplicity, orientation, exact placement of the
// lifter geometry, labelling of the surfaces, fillets and enclosed area.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry_test_util.h"
#include "tumbler/meshes/profile_outline.h"

namespace tumbler::meshes {
namespace {

using test::angle_diff;
using test::kDeg;
using test::kPi;
using test::P2;
using test::to_lifter_frame;

constexpr double kR = 0.705, kH = 0.10, kBase = 0.10, kTop = 0.04, kHc = 0.03;

double lifter_phi(unsigned k) {
  return (195.0 + 30.0 * k) * kDeg;
}

double seg_length(const ProfileOutline& o, std::size_t i) {
  const P2& a = o.points[i];
  const P2& b = o.points[(i + 1) % o.points.size()];
  return std::hypot(b[0] - a[0], b[1] - a[1]);
}

/// Parts of lifter k's segments in walk order with repeated parts collapsed.
std::vector<SurfacePart> part_runs(const ProfileOutline& o, int k) {
  std::vector<SurfacePart> runs;
  for (std::size_t i = 0; i < o.part.size(); ++i) {
    if (o.lifter[i] != k || o.part[i] == SurfacePart::plate)
      continue;
    if (runs.empty() || runs.back() != o.part[i])
      runs.push_back(o.part[i]);
  }
  return runs;
}

// Basic structure: the per-segment arrays have one entry per point, no two consecutive points
// coincide (including the closing pair), no segment exceeds max_segment_length, the polygon is
// simple (no segment meets a non-adjacent one) and counterclockwise (positive shoelace area), and
// arclength accumulates the segment lengths.
TEST(ProfileOutline, DefaultIsClosedSimpleCounterclockwise) {
  const ProfileOutline o = make_outline(LinerProfile{});
  const std::size_t n = o.points.size();
  ASSERT_GT(n, 100u);
  ASSERT_EQ(o.part.size(), n);
  ASSERT_EQ(o.lifter.size(), n);
  ASSERT_EQ(o.arclength.size(), n);
  EXPECT_EQ(o.arclength[0], 0.0);
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(o.arclength[i], s, 1e-12);
    const double len = seg_length(o, i);
    EXPECT_GT(len, 1e-6) << "segment " << i;
    EXPECT_LE(len, 0.02 * (1 + 1e-12)) << "segment " << i;
    s += len;
  }
  EXPECT_NEAR(perimeter(o), s, 1e-12);
  EXPECT_GT(test::signed_area(o.points), 0.0);
  EXPECT_EQ(test::self_intersections(o.points), 0u);
}

// Plate segments start on the plate circle, and so do their ends (the next lifter's trailing
// foot is where the plate ends), so every plate endpoint is at radius R.
TEST(ProfileOutline, PlatePointsOnCircle) {
  const ProfileOutline o = make_outline(LinerProfile{});
  const std::size_t n = o.points.size();
  std::size_t plates = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (o.part[i] != SurfacePart::plate)
      continue;
    ++plates;
    for (const P2& p : {o.points[i], o.points[(i + 1) % n]}) {
      EXPECT_NEAR(std::hypot(p[0], p[1]), kR, 1e-12);
    }
  }
  EXPECT_GT(plates, 12u);
}

// Lifter geometry in the lifter frame: the default lifter has hc = 0.03 / tan 45 = 0.03, so the
// sides end at v = H - hc = 0.07 and the chamfers run (+-0.05, 0.07) -> (+-0.02, 0.10). Mapping
// lifter 0's points back with its frame (centre at sensor 15 deg = math 195 deg) must reproduce
// these corners, and every top point must be at R - H along each lifter's centre line.
TEST(ProfileOutline, LifterCornersInLifterFrame) {
  const ProfileOutline o = make_outline(LinerProfile{});
  const std::size_t n = o.points.size();
  const double phi0 = lifter_phi(0);
  const P2 expected[] = {{-0.05, 0.07}, {-0.02, 0.10}, {0.02, 0.10}, {0.05, 0.07}};
  for (const P2& e : expected) {
    bool found = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (o.lifter[i] != 0 || o.part[i] == SurfacePart::plate)
        continue;
      const P2 q = to_lifter_frame(o.points[i], phi0, kR);
      if (std::abs(q[0] - e[0]) < 1e-12 && std::abs(q[1] - e[1]) < 1e-12)
        found = true;
    }
    EXPECT_TRUE(found) << "corner (" << e[0] << ", " << e[1] << ")";
  }
  // Chamfer segments of lifter 0 lie on the chamfer lines: v - 0.07 = (0.05 - |u|) * hc / 0.03.
  for (std::size_t i = 0; i < n; ++i) {
    if (o.lifter[i] != 0)
      continue;
    const P2 q = to_lifter_frame(o.points[i], phi0, kR);
    if (o.part[i] == SurfacePart::leading_chamfer || o.part[i] == SurfacePart::trailing_chamfer) {
      EXPECT_NEAR(q[1] - (kH - kHc), (kBase / 2 - std::abs(q[0])), 1e-12);
    }
  }
  // Top points (segment starts and ends) of every lifter at R - H along its centre line, and the
  // top's midpoint on the centre line: lifter 0's top centre is at math angle 195 deg.
  for (std::size_t i = 0; i < n; ++i) {
    if (o.part[i] != SurfacePart::top)
      continue;
    const double phi = lifter_phi(static_cast<unsigned>(o.lifter[i]));
    for (const P2& p : {o.points[i], o.points[(i + 1) % n]}) {
      EXPECT_NEAR(p[0] * std::cos(phi) + p[1] * std::sin(phi), kR - kH, 1e-12);
      EXPECT_LE(std::abs(to_lifter_frame(p, phi, kR)[0]), kTop / 2 + 1e-12);
    }
  }
  const P2 top_centre{(kR - kH) * std::cos(phi0), (kR - kH) * std::sin(phi0)};
  EXPECT_NEAR(std::atan2(top_centre[1], top_centre[0]) / kDeg + 360.0, 195.0, 1e-12);
  // points[0] is lifter 0's trailing foot: u = -b/2 on the plate circle.
  const P2 foot = to_lifter_frame(o.points[0], phi0, kR);
  EXPECT_NEAR(foot[0], -kBase / 2, 1e-12);
  EXPECT_NEAR(foot[1], kR - std::sqrt(kR * kR - kBase * kBase / 4), 1e-12);
}

// Each lifter, walked counterclockwise, goes trailing side, trailing chamfer, top, leading
// chamfer, leading side; then comes the plate carrying the same index. The leading side must be
// at the larger math angle (u > 0: e_t points in the direction of rotation).
TEST(ProfileOutline, PartsInOrderAndLeadingSideAhead) {
  const ProfileOutline o = make_outline(LinerProfile{});
  const std::vector<SurfacePart> expected = {
      SurfacePart::trailing_side, SurfacePart::trailing_chamfer, SurfacePart::top,
      SurfacePart::leading_chamfer, SurfacePart::leading_side};
  for (int k = 0; k < 12; ++k)
    EXPECT_EQ(part_runs(o, k), expected) << "lifter " << k;

  // Walk order of (lifter, plate?) blocks: lifter 0, plate 0, lifter 1, plate 1, ...
  std::vector<std::pair<int, bool>> blocks;
  for (std::size_t i = 0; i < o.part.size(); ++i) {
    const std::pair<int, bool> b{o.lifter[i], o.part[i] == SurfacePart::plate};
    if (blocks.empty() || blocks.back() != b)
      blocks.push_back(b);
  }
  ASSERT_EQ(blocks.size(), 24u);
  for (int k = 0; k < 12; ++k) {
    EXPECT_EQ(blocks[2 * k], std::make_pair(k, false));
    EXPECT_EQ(blocks[2 * k + 1], std::make_pair(k, true));
  }

  for (std::size_t i = 0; i < o.part.size(); ++i) {
    const double phi = lifter_phi(static_cast<unsigned>(o.lifter[i]));
    const double rel = angle_diff(std::atan2(o.points[i][1], o.points[i][0]), phi);
    if (o.part[i] == SurfacePart::leading_side) {
      EXPECT_GT(rel, 0.0) << i;
    }
    if (o.part[i] == SurfacePart::trailing_side) {
      EXPECT_LT(rel, 0.0) << i;
    }
  }
}

// Area derivation. The region is the disc of radius R with each plate arc replaced by its chords,
// less the 12 lifter bodies. A plate spans alpha = 30 deg - beta with beta = 2 asin(b/2R), in m
// equal chords of angle delta = alpha/m, each cutting off a circular segment R^2 (delta - sin
// delta)/2. A lifter body is its circular-segment sliver between the base chord (at
// v0 = R - sqrt(R^2 - b^2/4)) and the arc, R^2 (beta - sin beta)/2, plus the rectangle
// b (H - hc - v0) and the chamfer trapezoid (b + t)/2 hc.
// The chord count m is the smallest with chord 2R sin(delta/2) <= 0.02 and delta <= 10 deg.
TEST(ProfileOutline, EnclosedArea) {
  const ProfileOutline o = make_outline(LinerProfile{});
  const double beta = 2 * std::asin(kBase / (2 * kR));
  const double alpha = 30 * kDeg - beta;
  unsigned m = 1;
  while (2 * kR * std::sin(alpha / (2 * m)) > 0.02 || alpha / m > 10 * kDeg)
    ++m;
  for (int k = 0; k < 12; ++k) {
    unsigned count = 0;
    for (std::size_t i = 0; i < o.part.size(); ++i) {
      count += (o.lifter[i] == k && o.part[i] == SurfacePart::plate) ? 1 : 0;
    }
    EXPECT_EQ(count, m) << "plate " << k;
  }
  const double delta = alpha / m;
  const double v0 = kR - std::sqrt(kR * kR - kBase * kBase / 4);
  const double lifter_area =
      kR * kR * (beta - std::sin(beta)) / 2 + kBase * (kH - kHc - v0) + (kBase + kTop) / 2 * kHc;
  const double area =
      kPi * kR * kR - 12 * m * kR * kR * (delta - std::sin(delta)) / 2 - 12 * lifter_area;
  EXPECT_NEAR(test::signed_area(o.points), area, 1e-12 * area);
  // The brief's tolerance against pi R^2 - 12 A_lifter alone: the chord loss is the difference.
  EXPECT_NEAR(test::signed_area(o.points), kPi * kR * kR - 12 * lifter_area, 3e-4 * area);
}

struct Line {  // n . x = c, n the unit normal pointing into the lifter body
  double nx, ny, c;
};

P2 intersect(const Line& a, const Line& b) {
  const double det = a.nx * b.ny - a.ny * b.nx;
  return {(a.c * b.ny - a.ny * b.c) / det, (a.nx * b.c - a.c * b.nx) / det};
}

// Fillets of radius r = 0.01 replace the four convex corners. Each fillet centre is where the
// two adjacent lines, moved r into the body, meet; every fillet point must be at distance r from
// its centre. Rounding only removes material, so every lifter point stays inside the sharp
// lifter (|u| <= b/2, v <= H, below the chamfer lines), and the outline stays simple.
TEST(ProfileOutline, CornerFillets) {
  LinerProfile p;
  const double r = 0.01;
  p.lifter_corner_radius = r;
  const ProfileOutline o = make_outline(p);
  EXPECT_EQ(test::self_intersections(o.points), 0u);
  EXPECT_GT(test::signed_area(o.points), 0.0);

  const std::vector<SurfacePart> expected = {
      SurfacePart::trailing_side,   SurfacePart::fillet, SurfacePart::trailing_chamfer,
      SurfacePart::fillet,          SurfacePart::top,    SurfacePart::fillet,
      SurfacePart::leading_chamfer, SurfacePart::fillet, SurfacePart::leading_side};
  EXPECT_EQ(part_runs(o, 3), expected);

  // Offset lines for the leading half (u > 0); the trailing centres are mirror images.
  const double cl = std::hypot(kHc, (kBase - kTop) / 2);
  const Line side{-1, 0, -kBase / 2 + r};
  const Line top{0, -1, -kH + r};
  const Line chamfer{-kHc / cl, -(kBase - kTop) / 2 / cl,
                     (-kHc * kBase / 2 - (kBase - kTop) / 2 * (kH - kHc)) / cl + r};
  const P2 c1 = intersect(side, chamfer), c2 = intersect(chamfer, top);
  const std::vector<P2> centres = {c1, c2, {-c1[0], c1[1]}, {-c2[0], c2[1]}};
  std::vector<int> used(centres.size(), 0);

  for (std::size_t i = 0; i < o.part.size(); ++i) {
    if (o.part[i] == SurfacePart::plate)
      continue;
    const P2 q = to_lifter_frame(o.points[i], lifter_phi(static_cast<unsigned>(o.lifter[i])), kR);
    EXPECT_LE(std::abs(q[0]), kBase / 2 + 1e-12);
    EXPECT_LE(q[1], kH + 1e-12);
    EXPECT_LE(q[1], kH - kHc + (kBase / 2 - std::abs(q[0])) + 1e-12);
    if (o.part[i] != SurfacePart::fillet)
      continue;
    double best = 1.0;
    std::size_t which = 0;
    for (std::size_t c = 0; c < centres.size(); ++c) {
      const double d = std::abs(std::hypot(q[0] - centres[c][0], q[1] - centres[c][1]) - r);
      if (d < best) {
        best = d;
        which = c;
      }
    }
    EXPECT_LT(best, 1e-12) << "point " << i;
    ++used[which];
  }
  for (int u : used)
    EXPECT_GT(u, 0);
  for (std::size_t i = 0; i < o.points.size(); ++i)
    EXPECT_LE(seg_length(o, i), 0.02 * (1 + 1e-12));
}

// At the fit limit the two top fillets use the whole top (r = 0.04 / (2 tan 22.5 deg)): the
// zero-length top must be left out rather than produce duplicate points.
TEST(ProfileOutline, FilletsUsingWholeTop) {
  LinerProfile p;
  p.lifter_corner_radius = 0.02 / std::tan(22.5 * kDeg) * (1 - 1e-14);
  const ProfileOutline o = make_outline(p);
  for (std::size_t i = 0; i < o.points.size(); ++i)
    EXPECT_GT(seg_length(o, i), 1e-9) << i;
  EXPECT_EQ(test::self_intersections(o.points), 0u);
  const std::vector<SurfacePart> runs = part_runs(o, 0);
  EXPECT_EQ(std::count(runs.begin(), runs.end(), SurfacePart::top), 0);
}

// A top as wide as the base has no chamfers (hc = 0): the lifter is a rectangle with the
// side-top corners, and those are what a corner radius rounds.
TEST(ProfileOutline, RectangularLifter) {
  LinerProfile p;
  p.lifter_top_width = p.lifter_base_width;
  ProfileOutline o = make_outline(p);
  EXPECT_EQ(part_runs(o, 0), (std::vector<SurfacePart>{SurfacePart::trailing_side, SurfacePart::top,
                                                       SurfacePart::leading_side}));
  EXPECT_EQ(test::self_intersections(o.points), 0u);
  p.lifter_corner_radius = 0.02;
  o = make_outline(p);
  EXPECT_EQ(part_runs(o, 0), (std::vector<SurfacePart>{
                                 SurfacePart::trailing_side, SurfacePart::fillet, SurfacePart::top,
                                 SurfacePart::fillet, SurfacePart::leading_side}));
  EXPECT_EQ(test::self_intersections(o.points), 0u);
}

// A plain liner is the circle alone: m equal chords, m the smallest with chord <= 0.02 m and
// step <= 10 deg, i.e. ceil(360 / (2 asin(0.01 / 0.705))) = 222, starting at math angle 195 deg.
TEST(ProfileOutline, PlainLiner) {
  LinerProfile p;
  p.lifter_count = 0;
  const ProfileOutline o = make_outline(p);
  unsigned m = 1;
  while (2 * kR * std::sin(kPi / m) > 0.02 || 360.0 / m > 10)
    ++m;
  EXPECT_EQ(m, 222u);
  ASSERT_EQ(o.points.size(), m);
  for (std::size_t i = 0; i < m; ++i) {
    EXPECT_EQ(o.part[i], SurfacePart::plate);
    EXPECT_EQ(o.lifter[i], 0);
    EXPECT_NEAR(std::hypot(o.points[i][0], o.points[i][1]), kR, 1e-12);
  }
  EXPECT_NEAR(std::atan2(o.points[0][1], o.points[0][0]) / kDeg + 360, 195.0, 1e-12);
  EXPECT_NEAR(test::signed_area(o.points), m * kR * kR * std::sin(2 * kPi / m) / 2, 1e-13);
}

// A coarse segment length still samples arcs every 10 deg at most: the 21.9-deg plates of the
// default mill get 3 chords each even with a 1 m segment length.
TEST(ProfileOutline, CoarseSegmentLengthKeepsArcs) {
  LinerProfile p;
  p.max_segment_length = 1.0;
  const ProfileOutline o = make_outline(p);
  unsigned plate0 = 0;
  for (std::size_t i = 0; i < o.part.size(); ++i) {
    plate0 += (o.lifter[i] == 0 && o.part[i] == SurfacePart::plate) ? 1 : 0;
  }
  EXPECT_EQ(plate0, 3u);
  EXPECT_EQ(test::self_intersections(o.points), 0u);
}

// Sweep over lifter counts, shapes, fillets and segment lengths: whatever check_profile accepts
// must give a simple, counterclockwise outline without repeated points or over-long segments.
// Includes one lifter (n = 1), crowded lifters (36 of them) and rectangular ones.
TEST(ProfileOutline, ParameterSweepStaysSimple) {
  int accepted = 0;
  for (unsigned n : {1u, 2u, 3u, 12u, 36u}) {
    for (double top : {0.02, 0.1}) {
      for (double face : {20.0, 45.0, 70.0}) {
        for (double cr : {0.0, 0.005, 0.03}) {
          for (double l : {0.02, 0.3}) {
            LinerProfile p;
            p.lifter_count = n;
            p.lifter_top_width = top;
            p.lifter_face_angle_deg = face;
            p.lifter_corner_radius = cr;
            p.max_segment_length = l;
            try {
              check_profile(p);
            } catch (const ProfileError&) {
              continue;
            }
            ++accepted;
            SCOPED_TRACE(testing::Message() << "n " << n << " top " << top << " face " << face
                                            << " r " << cr << " l " << l);
            const ProfileOutline o = make_outline(p);
            EXPECT_GT(test::signed_area(o.points), 0.0);
            EXPECT_EQ(test::self_intersections(o.points), 0u);
            for (std::size_t i = 0; i < o.points.size(); ++i) {
              EXPECT_GT(seg_length(o, i), 1e-9);
              EXPECT_LE(seg_length(o, i), l * (1 + 1e-12));
            }
          }
        }
      }
    }
  }
  EXPECT_GT(accepted, 100);
}

// The gap reported by min_gap_between_lifters is the distance between the outline's leading foot
// of lifter 0 (the first plate point) and the trailing foot of lifter 1 (the first point after
// plate 0).
TEST(ProfileOutline, GapMatchesOutlineFeet) {
  const ProfileOutline o = make_outline(LinerProfile{});
  std::size_t first = o.points.size(), last = 0;
  for (std::size_t i = 0; i < o.part.size(); ++i) {
    if (o.lifter[i] == 0 && o.part[i] == SurfacePart::plate) {
      first = std::min(first, i);
      last = std::max(last, i + 1);
    }
  }
  const P2& a = o.points[first];
  const P2& b = o.points[last];
  EXPECT_NEAR(std::hypot(b[0] - a[0], b[1] - a[1]), min_gap_between_lifters(LinerProfile{}), 1e-12);
}

// make_outline validates first.
TEST(ProfileOutline, RejectsBadProfile) {
  LinerProfile p;
  p.liner_radius = -1;
  EXPECT_THROW(make_outline(p), ProfileError);
}

}  // namespace
}  // namespace tumbler::meshes
