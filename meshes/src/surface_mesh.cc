#include "tumbler/meshes/surface_mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tumbler/meshes/angle_convention.h"

namespace tumbler::meshes {
namespace {

constexpr double kMaxArcStep = 10.0 * kPi / 180.0;

void check_tags(const SurfaceMesh& m, const char* which) {
  if (m.triangle_tag.size() != m.triangles.size()) {
    throw std::invalid_argument(std::string("SurfaceMesh::append: ") + which + " mesh has " +
                                std::to_string(m.triangles.size()) + " triangles but " +
                                std::to_string(m.triangle_tag.size()) + " tags");
  }
}

std::uint32_t index32(std::size_t i) {
  if (i > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("surface mesh vertex index does not fit 32 bits");
  }
  return static_cast<std::uint32_t>(i);
}

/// Vertices on a ring: chords no longer than max_chord, at least min_count of them.
unsigned ring_count(double radius, double max_chord, double max_step, unsigned min_count) {
  const double step = std::min(max_step, 2.0 * std::asin(std::min(1.0, 0.5 * max_chord / radius)));
  auto n = static_cast<unsigned>(std::ceil(2.0 * kPi / step));
  n = std::max(n, min_count);
  while (2.0 * radius * std::sin(kPi / n) > max_chord)
    ++n;
  return n;
}

}  // namespace

void SurfaceMesh::append(const SurfaceMesh& other) {
  check_tags(*this, "target");
  check_tags(other, "appended");
  const std::uint32_t offset = index32(vertices.size());
  index32(vertices.size() + other.vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles)
    triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  triangle_tag.insert(triangle_tag.end(), other.triangle_tag.begin(), other.triangle_tag.end());
}

SurfaceMesh extrude_outline(const ProfileOutline& outline,
                            double z0,
                            double z1,
                            unsigned axial_divisions) {
  const std::size_t n = outline.points.size();
  if (!(z1 > z0))
    throw std::invalid_argument("extrude_outline: z1 must be greater than z0");
  if (axial_divisions == 0)
    throw std::invalid_argument("extrude_outline: axial_divisions must be >= 1");
  if (n < 3)
    throw std::invalid_argument("extrude_outline: the outline needs at least 3 points");
  const unsigned a = axial_divisions;
  index32(n * (a + 1));

  SurfaceMesh m;
  m.vertices.reserve(n * (a + 1));
  for (unsigned j = 0; j <= a; ++j) {
    // The last ring at exactly z1 rather than at z0 plus accumulated round-off.
    const double z = j == a ? z1 : z0 + (z1 - z0) * j / a;
    for (const auto& p : outline.points)
      m.vertices.push_back({p[0], p[1], z});
  }
  m.triangles.reserve(2 * n * a);
  m.triangle_tag.reserve(2 * n * a);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t i1 = (i + 1) % n;
    for (unsigned j = 0; j < a; ++j) {
      const std::uint32_t p0 = index32(j * n + i), p1 = index32(j * n + i1);
      const std::uint32_t q0 = index32((j + 1) * n + i), q1 = index32((j + 1) * n + i1);
      // With s the segment direction, (p0, q0, q1) has normal e_z x s (the left of s): into the
      // mill for a counterclockwise outline. (p0, p1, q1) would face out.
      m.triangles.push_back({p0, q0, q1});
      m.triangles.push_back({p0, q1, p1});
      m.triangle_tag.push_back(static_cast<std::int32_t>(i));
      m.triangle_tag.push_back(static_cast<std::int32_t>(i));
    }
  }
  return m;
}

SurfaceMesh end_wall_disc(double radius,
                          double z,
                          bool normal_towards_plus_z,
                          double max_segment_length) {
  if (!(radius > 0.0 && std::isfinite(radius))) {
    throw std::invalid_argument("end_wall_disc: radius must be positive and finite");
  }
  if (!(max_segment_length > 0.0 && std::isfinite(max_segment_length))) {
    throw std::invalid_argument("end_wall_disc: max_segment_length must be positive and finite");
  }
  const double rings_real = std::ceil(radius / max_segment_length);
  if (rings_real > 1e5)
    throw std::invalid_argument("end_wall_disc: max_segment_length is too small");
  const auto rings = static_cast<unsigned>(rings_real);

  SurfaceMesh m;
  m.vertices.push_back({0.0, 0.0, z});
  std::size_t inner_first = 0;
  unsigned inner_count = 1;
  for (unsigned k = 1; k <= rings; ++k) {
    const double rk = k == rings ? radius : radius * k / rings;
    // The outer ring is the disc's boundary and also keeps to the 10 deg rule; inner rings only
    // need their chords short.
    const unsigned count = k == rings ? ring_count(rk, max_segment_length, kMaxArcStep, 6)
                                      : ring_count(rk, max_segment_length, kPi, 6);
    const std::size_t first = m.vertices.size();
    for (unsigned i = 0; i < count; ++i) {
      const double ang = 2.0 * kPi * i / count;
      m.vertices.push_back({rk * std::cos(ang), rk * std::sin(ang), z});
    }
    index32(m.vertices.size());
    auto tri = [&](std::size_t a, std::size_t b, std::size_t c) {
      // Built counterclockwise seen from +z; swapped for a normal along -z.
      if (normal_towards_plus_z) {
        m.triangles.push_back({index32(a), index32(b), index32(c)});
      } else {
        m.triangles.push_back({index32(a), index32(c), index32(b)});
      }
      m.triangle_tag.push_back(static_cast<std::int32_t>(k));
    };
    if (inner_count == 1) {
      for (unsigned j = 0; j < count; ++j)
        tri(inner_first, first + j, first + (j + 1) % count);
    } else {
      // Zip the two rings together in order of angle: each step advances along whichever ring's
      // next vertex comes first, giving inner_count + count triangles that tile the annulus.
      unsigned i = 0, j = 0;
      while (i < inner_count || j < count) {
        const double next_outer = static_cast<double>(j + 1) / count;
        const double next_inner = static_cast<double>(i + 1) / inner_count;
        const std::size_t in = inner_first + i % inner_count, out = first + j % count;
        if (j < count && (i == inner_count || next_outer <= next_inner)) {
          tri(in, out, first + (j + 1) % count);
          ++j;
        } else {
          tri(in, out, inner_first + (i + 1) % inner_count);
          ++i;
        }
      }
    }
    inner_first = first;
    inner_count = count;
  }
  return m;
}

double triangle_area(const SurfaceMesh& mesh, std::size_t t) {
  if (t >= mesh.triangles.size())
    throw std::out_of_range("triangle_area: triangle index out of range");
  const auto& tr = mesh.triangles[t];
  const auto& a = mesh.vertices.at(tr[0]);
  const auto& b = mesh.vertices.at(tr[1]);
  const auto& c = mesh.vertices.at(tr[2]);
  const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double cx = e1[1] * e2[2] - e1[2] * e2[1];
  const double cy = e1[2] * e2[0] - e1[0] * e2[2];
  const double cz = e1[0] * e2[1] - e1[1] * e2[0];
  return 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
}

}  // namespace tumbler::meshes
