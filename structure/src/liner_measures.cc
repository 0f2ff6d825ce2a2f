// What both liner models share of their measures: the lifter sensor's definition and its nodes,
// the probe cell's search and the gauge direction (liner_measures.h).

#include "tumbler/structure/liner_measures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/structure/kernel/hex_cell_kernel.h"
#include "tumbler/structure/liner_measure_steps.h"

namespace tumbler::structure {

namespace {

/// "The cell holds the point" within this much of the unit cell.
constexpr double kInsideTolerance = 1e-9;

std::string point_text(const Vector3& p) {
  std::ostringstream s;
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

}  // namespace

LifterSensorDefinition lifter_sensor_definition(const meshes::LinerProfile& profile,
                                                unsigned k,
                                                double z,
                                                double section_depth) {
  meshes::check_profile(profile);
  if (k >= profile.lifter_count)
    throw std::invalid_argument("Sensors/Lifter: lifter " + std::to_string(k) +
                                " does not exist; the liner has " +
                                std::to_string(profile.lifter_count) + " lifters (0 to " +
                                std::to_string(static_cast<int>(profile.lifter_count) - 1) + ")");
  if (!(section_depth >= 0.0 && section_depth <= profile.plate_thickness))
    throw std::invalid_argument(
        "Sensors/Section depth: " + std::to_string(section_depth) +
        " m is not in [0, plate thickness = " + std::to_string(profile.plate_thickness) + "] m");
  LifterSensorDefinition d;
  d.lifter = k;
  const auto points = meshes::lifter_tip_and_base(profile, k, z);
  d.tip = points[0];
  d.base = points[1];
  d.lifter_angle = meshes::lifter_centre_math_angle_rad(profile, k);
  d.tangential = {-std::sin(d.lifter_angle), std::cos(d.lifter_angle), 0.0};
  d.radial_inward = {-std::cos(d.lifter_angle), -std::sin(d.lifter_angle), 0.0};
  d.section_radius = profile.liner_radius + section_depth;
  d.footprint_half_angle = std::asin(0.5 * profile.lifter_base_width / profile.liner_radius);
  return d;
}

LifterSensorNodes lifter_sensor_nodes(const LifterSensorDefinition& def,
                                      const std::vector<Vector3>& vertices,
                                      const std::vector<std::uint32_t>& cell_vertices,
                                      const std::vector<Vector3>& cell_center,
                                      double cell_size) {
  LifterSensorNodes out;
  const std::uint32_t vertex_count = std::uint32_t(vertices.size());
  auto nearest = [&](const Vector3& p, const char* what) {
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t at = 0;
    for (std::uint32_t i = 0; i < vertex_count; ++i) {
      const Vector3& x = vertices[i];
      const double d = std::hypot(x[0] - p[0], x[1] - p[1], x[2] - p[2]);
      if (d < best) {
        best = d;
        at = i;
      }
    }
    if (best > 2.0 * cell_size) {
      std::ostringstream msg;
      msg << "Sensors/Lifter: lifter sensor " << def.lifter << ": the " << what << " point ("
          << p[0] << ", " << p[1] << ", " << p[2] << ") m is " << best
          << " m from the nearest mesh vertex, more than two cell sizes (" << 2.0 * cell_size
          << " m): it is not in the rubber";
      throw std::invalid_argument(msg.str());
    }
    return at;
  };
  out.tip_vertex = nearest(def.tip, "tip");
  // The base node in the tip node's axial layer, so both come from the same cross-section.
  out.base_vertex = nearest(Vector3{def.base[0], def.base[1], vertices[out.tip_vertex][2]}, "base");

  // Section: the node layer closest to the section radius under the lifter's footprint.
  auto radius = [](const Vector3& x) { return std::hypot(x[0], x[1]); };
  auto in_footprint = [&](const Vector3& x) {
    double da = std::atan2(x[1], x[0]) - def.lifter_angle;
    da = std::remainder(da, 2.0 * M_PI);
    return std::abs(da) <= def.footprint_half_angle * (1.0 + 1e-9) + 1e-12;
  };
  double layer = std::numeric_limits<double>::infinity(), gap = layer;
  for (const Vector3& x : vertices) {
    if (!in_footprint(x))
      continue;
    const double g = std::abs(radius(x) - def.section_radius);
    if (g < gap) {
      gap = g;
      layer = radius(x);
    }
  }
  const double tol = 1e-6 * std::max(1.0, std::abs(layer));
  std::vector<char> on_section(vertex_count, 0);
  for (std::uint32_t i = 0; i < vertex_count; ++i)
    if (in_footprint(vertices[i]) && std::abs(radius(vertices[i]) - layer) <= tol) {
      on_section[i] = 1;
      out.section_vertices.push_back(i);
    }
  if (out.section_vertices.empty())
    throw std::invalid_argument("Sensors/Section depth: lifter sensor " +
                                std::to_string(def.lifter) +
                                ": the section behind the lifter catches no mesh node");
  for (std::size_t c = 0; c < cell_center.size(); ++c) {
    bool inside = true, touches = false;
    for (int a = 0; a < detail::kNodes; ++a) {
      const std::uint32_t v = cell_vertices[c * detail::kNodes + std::size_t(a)];
      if (radius(vertices[v]) > layer + tol)
        inside = false;
      if (on_section[v])
        touches = true;
    }
    // Only cells behind the lifter: a plate cell beside the footprint that touches its edge node
    // carries force sideways through the plate, not through the section.
    if (inside && touches && in_footprint(cell_center[c]))
      out.inside_cells.push_back(std::uint32_t(c));
  }
  return out;
}

bool locate_in_hex(const double x[8][3], const Vector3& p, double xi[3]) {
  // A trilinear cell lies in the bounding box of its vertices (each point is a convex combination
  // of the corners), so the box rules out most cells before Newton's method.
  double low[3], high[3];
  for (int d = 0; d < 3; ++d) {
    low[d] = high[d] = x[0][d];
    for (int a = 1; a < detail::kNodes; ++a) {
      low[d] = std::min(low[d], x[a][d]);
      high[d] = std::max(high[d], x[a][d]);
    }
  }
  for (int d = 0; d < 3; ++d) {
    const double slack = kInsideTolerance * (high[d] - low[d]);
    if (p[std::size_t(d)] < low[d] - slack || p[std::size_t(d)] > high[d] + slack)
      return false;
  }
  double s[3] = {0.5, 0.5, 0.5};
  bool converged = false;
  for (int iteration = 0; iteration < 30 && !converged; ++iteration) {
    double r[3] = {-p[0], -p[1], -p[2]};
    for (int a = 0; a < detail::kNodes; ++a) {
      const double n = detail::shape_value(a, s);
      for (int d = 0; d < 3; ++d)
        r[d] += n * x[a][d];
    }
    const Mat3 J = detail::reference_jacobian(x, s);
    const double det = determinant(J);
    if (!(det > 0.0))
      return false;
    const Mat3 Jinv = inverse(J, det);
    double step = 0.0;
    for (int k = 0; k < 3; ++k) {
      double dk = 0.0;
      for (int d = 0; d < 3; ++d)
        dk += Jinv.m[3 * k + d] * r[d];
      s[k] -= dk;
      step = std::max(step, std::abs(dk));
    }
    // A point far outside can send the iterate away: it is not in this cell.
    if (!(std::abs(s[0]) < 10 && std::abs(s[1]) < 10 && std::abs(s[2]) < 10))
      return false;
    converged = step < 1e-13;
  }
  if (!converged)
    return false;
  for (int d = 0; d < 3; ++d) {
    if (s[d] < -kInsideTolerance || s[d] > 1.0 + kInsideTolerance)
      return false;
    xi[d] = std::clamp(s[d], 0.0, 1.0);
  }
  return true;
}

Vector3 probe_direction(const PointProbeDefinition& def) {
  const Vector3& d = def.direction;
  const double length = std::hypot(d[0], d[1], d[2]);
  if (!(length > 0.0) || !std::isfinite(length))
    throw std::invalid_argument("point probe at " + point_text(def.point) +
                                " m: the gauge direction " + point_text(d) +
                                " is zero or not finite");
  return {d[0] / length, d[1] / length, d[2] / length};
}

double largest_green_strain(const Mat3* F) {
  double e = 0.0;
  for (int q = 0; q < detail::kQuadPoints; ++q)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double c = 0.0;
        for (int k = 0; k < 3; ++k)
          c += F[q].m[3 * k + i] * F[q].m[3 * k + j];
        e = std::max(e, std::abs(0.5 * (c - (i == j ? 1.0 : 0.0))));
      }
  return e;
}

void set_section_force(const LifterSensorDefinition& def,
                       const LifterSensorNodes& nodes,
                       const double force[3],
                       LifterSensorReading& r) {
  r.section_force = {force[0], force[1], force[2]};
  r.section_tangential = r.section_radial = 0.0;
  for (unsigned d = 0; d < 3; ++d) {
    r.section_tangential += force[d] * def.tangential[d];
    r.section_radial += force[d] * def.radial_inward[d];
  }
  r.section_nodes = nodes.section_vertices.size();
}

}  // namespace tumbler::structure
