#include "tumbler/meshes/liner_hex_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "lifter_shape.h"
#include "tumbler/meshes/angle_convention.h"
#include "tumbler/meshes/profile_outline.h"

namespace tumbler::meshes {
namespace {

using detail::HalfOutlinePiece;
using detail::Vec2;

constexpr double kDeg = kPi / 180.0;
// Largest angular step of the plate nodes, as in make_outline, so coarse meshes stay round.
constexpr double kMaxArcStep = 10.0 * kDeg;
// More cells than this is taken for a unit mistake rather than an intended mesh.
constexpr double kMaxCells = 5e8;
// Fillets may round the chamfer-top corners only as long as this fraction of the top stays flat;
// a narrower flat top makes the lifter's top row of cells degenerate into wedges.
constexpr double kMinFlatTopFraction = 0.1;

std::string num(double x) {
  std::ostringstream s;
  s << std::setprecision(6) << x;
  return s.str();
}

[[noreturn]] void fail(const char* parameter, const std::string& message) {
  throw MeshError(parameter, message);
}

/// Number of equal steps of at most `size` over `length`, at least 1. The quotient is shrunk by a
/// relative 1e-12 first, so that a length that is a whole number of sizes up to round-off (0.1 m
/// in 0.0125 m layers) does not get an extra step.
unsigned steps(double length, double size) {
  const double n = std::ceil(length / size * (1.0 - 1e-12));
  return static_cast<unsigned>(std::max(1.0, n));
}

/// Steps of an arc of the given radius and angle: chords at most max_chord, at most kMaxArcStep.
unsigned arc_steps(double radius, double angle, double max_chord) {
  const double chord_step = 2.0 * std::asin(std::min(1.0, 0.5 * max_chord / radius));
  unsigned m = steps(angle, std::min(kMaxArcStep, chord_step));
  while (2.0 * radius * std::sin(0.5 * angle / m) > max_chord * (1.0 + 1e-12))
    ++m;
  return m;
}

/// Math angle [rad] of lifter k's centre line (the same expression as make_outline's).
double lifter_phi(const LinerProfile& p, unsigned k) {
  const double phi0 = (180.0 + p.first_lifter_angle_deg) * kDeg;
  return p.lifter_count > 0 ? phi0 + 2.0 * kPi / p.lifter_count * k : phi0;
}

/// The leading-side counterpart of a trailing part.
SurfacePart mirror(SurfacePart part) {
  switch (part) {
    case SurfacePart::trailing_side:
      return SurfacePart::leading_side;
    case SurfacePart::trailing_chamfer:
      return SurfacePart::leading_chamfer;
    default:
      return part;
  }
}

/// The upper end of the lifter's straight parallel side, or -1 when fillets leave none.
double parallel_side_top(const std::vector<HalfOutlinePiece>& pieces) {
  if (pieces.empty() || pieces[0].arc || pieces[0].part != SurfacePart::trailing_side)
    return -1.0;
  return pieces[0].b[1];
}

/// The trailing part of the outline piece that holds height v (the side below the first piece).
SurfacePart part_at(const std::vector<HalfOutlinePiece>& pieces, double v) {
  for (const HalfOutlinePiece& piece : pieces) {
    if (piece.b[1] > piece.a[1] && v <= piece.b[1])
      return piece.part;
  }
  return SurfacePart::top;
}

/// The lifter's grid in its own frame, the same for every lifter.
struct LifterGrid {
  std::vector<double> s;           ///< n_u + 1 column parameters, antisymmetric, s[n_u / 2] == 0
  std::vector<double> v;           ///< n_v + 1 row heights on the centre line, v[0] = 0, v[n_v] = H
  std::size_t first_kink_row = 0;  ///< rows below it are blended onto the plate circle
  std::vector<SurfacePart> side_part;  ///< trailing part of row interval j
  std::size_t steel_i0 = 0, steel_i1 = 0, steel_j0 = 0, steel_j1 = 0;  ///< steel cell ranges
  std::vector<Vec2> nodes;  ///< (u, v) of node (i, j) at j * (n_u + 1) + i
  std::size_t n_u() const { return s.size() - 1; }
  std::size_t n_v() const { return v.size() - 1; }
  const Vec2& node(std::size_t i, std::size_t j) const { return nodes[j * (n_u() + 1) + i]; }
};

/// Column parameters: equally spaced, or with the insert's sides s = +-insert_width / base as
/// column lines. Built as the left half and its mirror image, so u = 0 is exactly a column.
std::vector<double> column_parameters(const LinerProfile& p, const HexMeshControls& c) {
  const double size = c.profile_element_size;
  std::vector<double> left;  // s from -1 up to, not including, 0
  if (c.steel == LifterSteel::insert) {
    const double a = c.insert_width / p.lifter_base_width;
    const unsigned side = steps(0.5 * (p.lifter_base_width - c.insert_width), size);
    const unsigned mid_half = std::max(1u, (steps(c.insert_width, size) + 1) / 2);
    for (unsigned i = 0; i < side; ++i)
      left.push_back(-1.0 + (1.0 - a) * i / side);
    for (unsigned i = 0; i < mid_half; ++i)
      left.push_back(-a * (1.0 - static_cast<double>(i) / mid_half));
  } else {
    const unsigned half = std::max(1u, (steps(p.lifter_base_width, size) + 1) / 2);
    for (unsigned i = 0; i < half; ++i)
      left.push_back(-1.0 + static_cast<double>(i) / half);
  }
  std::vector<double> s = left;
  s.push_back(0.0);
  for (auto it = left.rbegin(); it != left.rend(); ++it)
    s.push_back(-*it);
  return s;
}

LifterGrid make_lifter_grid(const LinerProfile& p, const HexMeshControls& c) {
  const std::vector<HalfOutlinePiece> pieces = detail::trailing_half_outline(p);
  const double h = p.lifter_height;
  const double tol = 1e-12 * (p.lifter_base_width + h);
  LifterGrid g;
  g.s = column_parameters(p, c);

  // Kinks: the upper end of every rising piece of the outline (so also H), then the steel's
  // boundaries. A steel kink within round-off of a geometric one takes the geometric value, so the
  // outline stays exact.
  std::vector<double> kinks;
  for (const HalfOutlinePiece& piece : pieces) {
    if (piece.b[1] > piece.a[1])
      kinks.push_back(piece.b[1]);
  }
  kinks.push_back(h);
  std::vector<double> steel;
  if (c.steel == LifterSteel::insert)
    steel = {c.insert_bottom, c.insert_top};
  else if (c.steel == LifterSteel::cap)
    steel = {h - c.cap_thickness};
  for (double v : steel) {
    const bool known =
        std::any_of(kinks.begin(), kinks.end(), [&](double k) { return std::abs(k - v) <= tol; });
    if (!known)
      kinks.push_back(v);
  }
  std::sort(kinks.begin(), kinks.end());
  kinks.erase(std::unique(kinks.begin(), kinks.end(),
                          [&](double a, double b) { return std::abs(a - b) <= tol; }),
              kinks.end());

  g.v.push_back(0.0);
  std::vector<std::size_t> kink_row;
  for (double k : kinks) {
    const double lo = g.v.back();
    unsigned m = steps(k - lo, c.profile_element_size);
    if (k > pieces.front().b[1] && part_at(pieces, 0.5 * (lo + k)) == SurfacePart::fillet) {
      // On a fillet the rows are also close enough for the arc's chords to be at most the element
      // size, as on the plates; the rows stay equally spaced in v, which keeps them at the
      // steepest angle to a fillet that turns toward the flat top.
      auto longest_chord = [&](unsigned steps_v) {
        double longest = 0.0;
        for (unsigned q = 0; q < steps_v; ++q) {
          const double va = lo + (k - lo) * q / steps_v, vb = lo + (k - lo) * (q + 1) / steps_v;
          longest = std::max(longest, std::hypot(detail::lifter_half_width(pieces, vb) -
                                                     detail::lifter_half_width(pieces, va),
                                                 vb - va));
        }
        return longest;
      };
      while (longest_chord(m) > c.profile_element_size * (1.0 + 1e-12))
        ++m;
    }
    for (unsigned q = 1; q < m; ++q)
      g.v.push_back(lo + (k - lo) * q / m);
    g.v.push_back(k);
    kink_row.push_back(g.v.size() - 1);
  }
  g.first_kink_row = kink_row.front();
  const double v_kink = g.v[g.first_kink_row];

  for (std::size_t j = 0; j + 1 < g.v.size(); ++j)
    g.side_part.push_back(part_at(pieces, 0.5 * (g.v[j] + g.v[j + 1])));

  auto row_of = [&](double v) {
    std::size_t best = 0;
    for (std::size_t j = 0; j < g.v.size(); ++j) {
      if (std::abs(g.v[j] - v) < std::abs(g.v[best] - v))
        best = j;
    }
    return best;
  };
  const std::size_t n_u = g.n_u();
  if (c.steel == LifterSteel::insert) {
    // The insert's columns are the middle block, after column_parameters' side columns.
    g.steel_i0 = steps(0.5 * (p.lifter_base_width - c.insert_width), c.profile_element_size);
    g.steel_i1 = n_u - g.steel_i0;
    g.steel_j0 = row_of(c.insert_bottom);
    g.steel_j1 = row_of(c.insert_top);
  } else if (c.steel == LifterSteel::cap) {
    g.steel_i0 = 0;
    g.steel_i1 = n_u;
    g.steel_j0 = row_of(h - c.cap_thickness);
    g.steel_j1 = g.n_v();
  }

  g.nodes.resize((n_u + 1) * g.v.size());
  for (std::size_t j = 0; j < g.v.size(); ++j) {
    const double umax = detail::lifter_half_width(pieces, g.v[j]);
    for (std::size_t i = 0; i <= n_u; ++i) {
      const double u = g.s[i] * umax;
      double v = g.v[j];
      if (j < g.first_kink_row) {
        // Below the lowest kink the side is parallel (umax = base / 2): blend the rows from the
        // plate circle (row 0) to the straight kink row.
        v += detail::plate_rise(p.liner_radius, u) * (1.0 - g.v[j] / v_kink);
      }
      g.nodes[j * (n_u + 1) + i] = {u, v};
    }
  }
  return g;
}

/// A boundary edge of the cross-section, oriented with the rubber on its left, so that its
/// extrusion (a, b, a', b') has an outward normal.
struct Edge {
  std::uint32_t a, b;
  LinerBoundary boundary;
  std::int8_t part;
  std::int32_t lifter;
};

/// The cross-section: a 2D quad mesh in the shell frame, quads in lexicographic order with a
/// positive orientation (counterclockwise seen from +z).
struct Section {
  std::vector<Vec2> nodes;
  std::vector<std::array<std::uint32_t, 4>> quads;
  std::vector<LinerMaterial> material;
  std::vector<std::int32_t> lifter;
  std::vector<Edge> bolted, contact;
};

Section make_section(const LinerProfile& p, const HexMeshControls& c) {
  const double r = p.liner_radius;
  const double t = p.plate_thickness;
  const unsigned n = p.lifter_count;
  const unsigned n_t = steps(t, c.thickness_element_size);
  Section sec;

  // Angular positions of the plate's radial node lines, and the lifter each segment after one
  // belongs to.
  std::vector<double> theta;
  std::vector<std::int32_t> segment_lifter;
  LifterGrid g;
  std::size_t block = 0;  // positions per lifter
  if (n == 0) {
    const unsigned m = arc_steps(r, 2.0 * kPi, c.profile_element_size);  // >= 36
    for (unsigned q = 0; q < m; ++q) {
      theta.push_back(lifter_phi(p, 0) + 2.0 * kPi * q / m);
      segment_lifter.push_back(0);
    }
  } else {
    g = make_lifter_grid(p, c);
    const double half_beta = std::asin(0.5 * p.lifter_base_width / r);
    const double gap_angle = 2.0 * kPi / n - 2.0 * half_beta;
    const unsigned m = arc_steps(r, gap_angle, c.profile_element_size);
    block = g.n_u() + m;
    for (unsigned k = 0; k < n; ++k) {
      const double phi = lifter_phi(p, k);
      for (std::size_t i = 0; i <= g.n_u(); ++i) {
        theta.push_back(phi + std::asin(g.node(i, 0)[0] / r));
        segment_lifter.push_back(static_cast<std::int32_t>(k));
      }
      const double a = phi + half_beta;
      for (unsigned q = 1; q < m; ++q) {
        theta.push_back(a + gap_angle * q / m);
        segment_lifter.push_back(static_cast<std::int32_t>(k));
      }
    }
  }
  const std::size_t np = theta.size();

  // Plate nodes: layer l (0 = surface, n_t = bolted face) at angular position q.
  for (unsigned l = 0; l <= n_t; ++l) {
    const double rl = l == n_t ? r + t : r + t * l / n_t;
    for (std::size_t q = 0; q < np; ++q)
      sec.nodes.push_back({rl * std::cos(theta[q]), rl * std::sin(theta[q])});
  }
  auto plate_node = [&](std::size_t l, std::size_t q) {
    return static_cast<std::uint32_t>(l * np + q % np);
  };
  for (std::size_t q = 0; q < np; ++q) {
    for (unsigned l = 0; l < n_t; ++l) {
      // i radially outward, j counterclockwise: e_r x e_theta = +z.
      sec.quads.push_back(
          {plate_node(l, q), plate_node(l + 1, q), plate_node(l, q + 1), plate_node(l + 1, q + 1)});
      sec.material.push_back(LinerMaterial::plate);
      sec.lifter.push_back(segment_lifter[q]);
    }
    sec.bolted.push_back(
        {plate_node(n_t, q), plate_node(n_t, q + 1), LinerBoundary::bolted_face, -1, -1});
  }

  auto plate_contact = [&](std::size_t q) {
    // Clockwise along the surface: the plate is on the left.
    sec.contact.push_back({plate_node(0, q + 1), plate_node(0, q), LinerBoundary::contact_surface,
                           static_cast<std::int8_t>(SurfacePart::plate), segment_lifter[q]});
  };
  if (n == 0) {
    for (std::size_t q = 0; q < np; ++q)
      plate_contact(q);
    return sec;
  }

  const std::size_t n_u = g.n_u(), n_v = g.n_v();
  for (unsigned k = 0; k < n; ++k) {
    const double phi = lifter_phi(p, k);
    const double cs = std::cos(phi), sn = std::sin(phi);
    const auto base = static_cast<std::uint32_t>(sec.nodes.size());
    for (std::size_t j = 1; j <= n_v; ++j) {
      for (std::size_t i = 0; i <= n_u; ++i) {
        // P = (R - v) e_r + u e_t with e_r = (cos, sin), e_t = (-sin, cos).
        const Vec2& uv = g.node(i, j);
        const double radial = r - uv[1];
        sec.nodes.push_back({radial * cs - uv[0] * sn, radial * sn + uv[0] * cs});
      }
    }
    auto id = [&](std::size_t i, std::size_t j) {
      return j == 0 ? plate_node(0, k * block + i)
                    : static_cast<std::uint32_t>(base + (j - 1) * (n_u + 1) + i);
    };
    const auto lk = static_cast<std::int32_t>(k);
    for (std::size_t j = 0; j < n_v; ++j) {
      for (std::size_t i = 0; i < n_u; ++i) {
        // (u, v) -> (x, y) preserves orientation, so i along u and j along v is counterclockwise.
        sec.quads.push_back({id(i, j), id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)});
        const bool steel = i >= g.steel_i0 && i < g.steel_i1 && j >= g.steel_j0 && j < g.steel_j1;
        sec.material.push_back(steel ? LinerMaterial::steel : LinerMaterial::lifter);
        sec.lifter.push_back(lk);
      }
    }
    // Contact faces in the outline's walk order: trailing side up, top, leading side down, plate.
    auto add = [&](std::uint32_t a, std::uint32_t b, SurfacePart part) {
      sec.contact.push_back(
          {a, b, LinerBoundary::contact_surface, static_cast<std::int8_t>(part), lk});
    };
    for (std::size_t j = 0; j < n_v; ++j)
      add(id(0, j + 1), id(0, j), g.side_part[j]);  // rubber at larger u: walk down
    for (std::size_t i = 0; i < n_u; ++i)
      add(id(i + 1, n_v), id(i, n_v), SurfacePart::top);  // rubber below: walk toward -u
    for (std::size_t j = n_v; j-- > 0;)
      add(id(n_u, j), id(n_u, j + 1), mirror(g.side_part[j]));  // rubber at smaller u: walk up
    for (std::size_t q = k * block + n_u; q < (k + 1) * block; ++q)
      plate_contact(q);
  }
  return sec;
}

}  // namespace

void check_controls(const LinerProfile& p, const HexMeshControls& c) {
  check_profile(p);
  auto positive = [](const char* name, double x, const char* meaning) {
    if (!(x > 0.0 && std::isfinite(x))) {
      fail(name,
           std::string(name) + " = " + num(x) + " m must be positive and finite: it is " + meaning);
    }
  };
  positive("Profile element size", c.profile_element_size,
           "the target edge length along the profile (around the plates, across and up the "
           "lifters)");
  positive("Thickness element size", c.thickness_element_size,
           "the target edge length through the plate thickness");
  positive("Axial element size", c.axial_element_size, "the target edge length along the axis");
  if (!(std::isfinite(c.z0) && std::isfinite(c.z1) && c.z1 > c.z0)) {
    fail("Length", "Length = " + num(c.z1 - c.z0) + " m (from z0 = " + num(c.z0) + " m to z1 = " +
                       num(c.z1) + " m) must be positive and finite: the mesh spans z0 < z < z1");
  }
  if (c.steel != LifterSteel::none && c.steel != LifterSteel::insert &&
      c.steel != LifterSteel::cap) {
    fail("Steel", "Steel = " + std::to_string(static_cast<int>(c.steel)) +
                      " is not one of none, insert, cap");
  }
  const unsigned n = p.lifter_count;
  if (n == 0 && c.steel != LifterSteel::none) {
    fail("Steel", std::string("Steel = ") + (c.steel == LifterSteel::insert ? "insert" : "cap") +
                      " needs lifters, but the lifter count is 0 (a plain liner); use none");
  }

  double n_u = 0.0, n_v = 0.0;
  if (n > 0) {
    const double h = p.lifter_height;
    const double b = p.lifter_base_width;
    const double rise = detail::plate_rise(p.liner_radius, 0.5 * b);
    const std::vector<HalfOutlinePiece> pieces = detail::trailing_half_outline(p);
    const detail::LifterShape shape = detail::sharp_lifter_shape(p);
    const std::size_t top_corner = shape.corners.size() / 2 - 1;
    const double cr = p.lifter_corner_radius;
    const double side_top = parallel_side_top(pieces);
    if (!(side_top > rise)) {
      const double side = shape.corners[1][1] - shape.corners[0][1];
      fail("Lifter corner radius",
           "Lifter corner radius = " + num(cr) +
               " m leaves no straight part of the lifter's sides: the fillets reach down to the "
               "plate, and the hex mesh needs a parallel side to grid the lifter's base; the "
               "corner radius must be less than " +
               num(side / std::tan(0.5 * detail::turn_angle(shape, 1))) + " m");
    }
    const double half_top = 0.5 * p.lifter_top_width;
    if (cr > 0.0 && detail::lifter_half_width(pieces, h) < kMinFlatTopFraction * half_top) {
      const double tan_half = std::tan(0.5 * detail::turn_angle(shape, top_corner));
      fail("Lifter corner radius",
           "Lifter corner radius = " + num(cr) + " m leaves a flat top only " +
               num(2.0 * detail::lifter_half_width(pieces, h)) +
               " m wide: the hex mesh needs at least " + num(100 * kMinFlatTopFraction) +
               "% of the top width flat, or its top row of cells degenerates; the corner radius "
               "must be at most " +
               num((1.0 - kMinFlatTopFraction) * half_top / tan_half) + " m");
    }

    if (c.steel == LifterSteel::insert) {
      const double w = c.insert_width;
      if (!(w > 0.0 && w < b)) {
        fail("Insert width", "Insert width = " + num(w) +
                                 " m must be greater than 0 and less than the lifter base width (" +
                                 num(b) + " m): the insert lies inside the lifter");
      }
      if (!(c.insert_bottom > rise && c.insert_bottom < side_top)) {
        fail("Insert bottom",
             "Insert bottom = " + num(c.insert_bottom) + " m must be greater than " + num(rise) +
                 " m (the plate's rise under the lifter's sides, so the insert is above the plate) "
                 "and less than " +
                 num(side_top) +
                 " m (the top of the lifter's parallel sides, so it is inside the lifter)");
      }
      if (!(c.insert_top > c.insert_bottom && c.insert_top <= side_top)) {
        fail("Insert top", "Insert top = " + num(c.insert_top) + " m must be greater than " +
                               "Insert bottom (" + num(c.insert_bottom) + " m) and at most " +
                               num(side_top) +
                               " m, the top of the lifter's parallel sides: the insert must lie "
                               "in the parallel-sided part of the lifter");
      }
    } else if (c.steel == LifterSteel::cap) {
      const double tc = c.cap_thickness;
      if (!(tc > 0.0 && tc < h - rise)) {
        fail("Cap thickness",
             "Cap thickness = " + num(tc) + " m must be greater than 0 and less than " +
                 num(h - rise) +
                 " m (the lifter height less the plate's rise under its sides): the cap is the "
                 "top of the lifter and must leave rubber between it and the plate");
      }
    }
    n_u = b / c.profile_element_size + 3.0;
    n_v = h / c.profile_element_size + 8.0;
  }

  // Size estimate before any allocation: ceil() adds at most one per interval.
  const double circumference = 2.0 * kPi * p.liner_radius;
  const double positions =
      circumference / c.profile_element_size + 2.0 * kPi / kMaxArcStep + n * (n_u + 1.0);
  const double n_t = p.plate_thickness / c.thickness_element_size + 1.0;
  const double n_z = (c.z1 - c.z0) / c.axial_element_size + 1.0;
  const double cells = (positions * n_t + n * n_u * n_v) * n_z;
  if (!(cells <= kMaxCells)) {
    const char* name = "Profile element size";
    double size = c.profile_element_size;
    if (n_z >= positions && n_z >= n_t) {
      name = "Axial element size";
      size = c.axial_element_size;
    } else if (n_t >= positions) {
      name = "Thickness element size";
      size = c.thickness_element_size;
    }
    fail(name, std::string(name) + " = " + num(size) + " m would give about " + num(cells) +
                   " cells (" + num(positions) + " around, " + num(n_t) + " through the plate, " +
                   num(n_z) + " along the axis); more than " + num(kMaxCells) +
                   " is refused as a likely unit mistake");
  }
}

HexMesh make_liner_hex_mesh(const LinerProfile& p, const HexMeshControls& c) {
  check_profile(p);
  check_controls(p, c);
  const Section sec = make_section(p, c);
  const unsigned n_z = steps(c.z1 - c.z0, c.axial_element_size);
  const auto n2 = static_cast<std::uint32_t>(sec.nodes.size());
  const std::size_t nq = sec.quads.size();

  HexMesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(n2) * (n_z + 1));
  for (unsigned layer = 0; layer <= n_z; ++layer) {
    const double z = layer == n_z ? c.z1 : c.z0 + (c.z1 - c.z0) * layer / n_z;
    for (const Vec2& xy : sec.nodes)
      mesh.vertices.push_back({xy[0], xy[1], z});
  }
  mesh.cells.reserve(nq * n_z);
  for (unsigned layer = 0; layer < n_z; ++layer) {
    const std::uint32_t lo = layer * n2, hi = (layer + 1) * n2;
    for (std::size_t q = 0; q < nq; ++q) {
      const auto& a = sec.quads[q];
      // k along +z on top of a counterclockwise quad: right-handed.
      mesh.cells.push_back(
          {a[0] + lo, a[1] + lo, a[2] + lo, a[3] + lo, a[0] + hi, a[1] + hi, a[2] + hi, a[3] + hi});
      mesh.cell_material.push_back(sec.material[q]);
      mesh.cell_lifter.push_back(sec.lifter[q]);
    }
  }

  mesh.faces.reserve((sec.bolted.size() + sec.contact.size()) * n_z + 2 * nq);
  for (const std::vector<Edge>* edges : {&sec.bolted, &sec.contact}) {
    for (const Edge& e : *edges) {
      for (unsigned layer = 0; layer < n_z; ++layer) {
        const std::uint32_t lo = layer * n2, hi = (layer + 1) * n2;
        // (b - a) x z is the edge's right-hand normal: out of the rubber, which is on its left.
        mesh.faces.push_back(
            {{e.a + lo, e.b + lo, e.a + hi, e.b + hi}, e.boundary, e.part, e.lifter});
      }
    }
  }
  for (const auto& a : sec.quads) {
    // The section's counterclockwise quad faces +z; transposed it faces -z, out of the front.
    mesh.faces.push_back({{a[0], a[2], a[1], a[3]}, LinerBoundary::axial_front, -1, -1});
  }
  const std::uint32_t top = n_z * n2;
  for (const auto& a : sec.quads) {
    mesh.faces.push_back(
        {{a[0] + top, a[1] + top, a[2] + top, a[3] + top}, LinerBoundary::axial_back, -1, -1});
  }
  return mesh;
}

std::array<std::array<double, 3>, 2> lifter_tip_and_base(const LinerProfile& p,
                                                         unsigned k,
                                                         double z) {
  check_profile(p);
  if (k >= p.lifter_count) {
    throw std::out_of_range("lifter_tip_and_base: lifter " + std::to_string(k) +
                            " does not exist; the liner has " + std::to_string(p.lifter_count) +
                            " lifters");
  }
  // The same expressions as the mesh's nodes at u = 0, so the points are its vertices bit for bit.
  const double phi = lifter_phi(p, k);
  const double cs = std::cos(phi), sn = std::sin(phi);
  const double tip = p.liner_radius - p.lifter_height;
  return {{{tip * cs - 0.0 * sn, tip * sn + 0.0 * cs, z},
           {p.liner_radius * std::cos(phi + std::asin(0.0 / p.liner_radius)),
            p.liner_radius * std::sin(phi + std::asin(0.0 / p.liner_radius)), z}}};
}

}  // namespace tumbler::meshes
