// The options' checks, held components, contact surface and periodic twins of liner_mesh_topology.h.

#include "tumbler/structure/liner_mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>

namespace tumbler::structure {

void check_structure_options(const StructureOptions& o) {
  auto fail = [](const std::string& parameter, const std::string& what) {
    throw std::invalid_argument("Structure/" + parameter + ": " + what);
  };
  if (!(o.time_step_safety > 0.0 && o.time_step_safety <= 1.0))
    fail("Time step safety", "must lie in (0, 1], got " + std::to_string(o.time_step_safety));
  if (!(o.rayleigh_alpha >= 0.0) || !std::isfinite(o.rayleigh_alpha))
    fail("Rayleigh alpha", "must be >= 0 [1/s], got " + std::to_string(o.rayleigh_alpha));
  if (!(o.rayleigh_beta >= 0.0) || !std::isfinite(o.rayleigh_beta))
    fail("Rayleigh beta", "must be >= 0 [s], got " + std::to_string(o.rayleigh_beta));
  if (!(o.newton_tolerance > 0.0 && o.newton_tolerance < 1.0))
    fail("Newton tolerance", "must lie in (0, 1), got " + std::to_string(o.newton_tolerance));
  if (o.newton_max_iterations == 0)
    fail("Newton iterations", "must be at least 1");
  const ShellOptions& sh = o.shell;
  if (sh.model == ShellModel::rigid)
    return;
  auto shell_fail = [](const std::string& parameter, const std::string& what, double got) {
    std::ostringstream msg;
    msg << "Shell/" << parameter << ": " << what << ", got " << got;
    throw std::invalid_argument(msg.str());
  };
  auto positive = [&](const char* parameter, double x, const char* unit) {
    if (!(x > 0.0) || !std::isfinite(x))
      shell_fail(parameter, std::string("must be > 0 ") + unit, x);
  };
  positive("Thickness", sh.thickness, "[m]");
  positive("Young's modulus", sh.youngs_modulus, "[Pa]");
  positive("Density", sh.density, "[kg/m^3]");
  positive("Length between heads", sh.length_between_heads, "[m]");
  if (!(sh.poisson_ratio > -1.0 && sh.poisson_ratio < 0.5))
    shell_fail("Poisson's ratio", "must lie in (-1, 0.5)", sh.poisson_ratio);
  if (!(sh.damping_ratio >= 0.0 && sh.damping_ratio < 1.0))
    shell_fail("Damping ratio", "must lie in [0, 1) (underdamped modes)", sh.damping_ratio);
  if (!(sh.slice_position > 0.0 && sh.slice_position < 1.0))
    shell_fail("Slice position", "must lie in (0, 1) (a fraction of the length between the heads)",
               sh.slice_position);
  if (!o.dirichlet.empty())
    throw std::invalid_argument(
        "Shell/Model: ring holds the bolted face itself; it does not take the liner's own "
        "Dirichlet conditions");
}

std::vector<DirichletCondition> held_components(const StructureOptions& options) {
  if (!options.dirichlet.empty())
    return options.dirichlet;
  std::vector<DirichletCondition> held{{meshes::LinerBoundary::bolted_face, 7u}};
  if (options.axial == AxialConstraint::plane_strain) {
    held.push_back({meshes::LinerBoundary::axial_front, 4u});
    held.push_back({meshes::LinerBoundary::axial_back, 4u});
  }
  return held;
}

ContactSurface contact_surface_of(const meshes::HexMesh& mesh) {
  ContactSurface surface;
  std::vector<std::int64_t> surface_index(mesh.vertices.size(), -1);
  for (std::uint32_t fi = 0; fi < mesh.faces.size(); ++fi) {
    const auto& face = mesh.faces[fi];
    if (face.boundary != meshes::LinerBoundary::contact_surface)
      continue;
    std::uint32_t s[4];
    for (int k = 0; k < 4; ++k) {
      const auto vtx = face.vertices[k];
      if (surface_index[vtx] < 0) {
        surface_index[vtx] = static_cast<std::int64_t>(surface.mesh_vertex.size());
        surface.mesh_vertex.push_back(vtx);
        surface.reference_position.push_back(mesh.vertices[vtx]);
      }
      s[k] = static_cast<std::uint32_t>(surface_index[vtx]);
    }
    // Lexicographic quad 0 1 2 3 is the cycle 0 1 3 2; both triangles keep the outward normal.
    surface.triangles.push_back({s[0], s[1], s[3]});
    surface.triangles.push_back({s[0], s[3], s[2]});
    surface.triangle_face.push_back(fi);
    surface.triangle_face.push_back(fi);
  }
  return surface;
}

std::vector<std::array<std::uint32_t, 2>> periodic_vertex_twins(const meshes::HexMesh& mesh) {
  const std::size_t n = mesh.vertices.size();
  std::vector<std::uint8_t> side(n, 0);  // 1 front, 2 back
  for (const auto& face : mesh.faces)
    for (std::uint32_t vtx : face.vertices) {
      if (face.boundary == meshes::LinerBoundary::axial_front)
        side[vtx] |= 1u;
      else if (face.boundary == meshes::LinerBoundary::axial_back)
        side[vtx] |= 2u;
    }
  // The front vertices by (x, y) in bins of a tolerance, so that each back vertex finds its twin
  // among the few in its own and the neighbouring bins.
  double extent = 0.0;
  for (const auto& x : mesh.vertices)
    extent = std::max({extent, std::abs(x[0]), std::abs(x[1])});
  const double tol = 1e-9 * std::max(extent, 1e-3), bin = 1e3 * tol;
  auto key = [&](double x, double y) {
    return std::make_pair(static_cast<long long>(std::floor(x / bin)),
                          static_cast<long long>(std::floor(y / bin)));
  };
  std::map<std::pair<long long, long long>, std::vector<std::uint32_t>> front;
  std::size_t front_count = 0, back_count = 0;
  for (std::uint32_t vtx = 0; vtx < n; ++vtx)
    if (side[vtx] == 1u) {
      front[key(mesh.vertices[vtx][0], mesh.vertices[vtx][1])].push_back(vtx);
      ++front_count;
    }
  std::vector<std::uint8_t> taken(n, 0);
  std::vector<std::array<std::uint32_t, 2>> twins;
  for (std::uint32_t vtx = 0; vtx < n; ++vtx) {
    if (side[vtx] != 2u)
      continue;
    ++back_count;
    const auto& X = mesh.vertices[vtx];
    const auto k = key(X[0], X[1]);
    long twin = -1;
    for (long long i = -1; i <= 1 && twin < 0; ++i)
      for (long long j = -1; j <= 1 && twin < 0; ++j) {
        const auto it = front.find({k.first + i, k.second + j});
        if (it == front.end())
          continue;
        for (std::uint32_t f : it->second)
          if (std::hypot(mesh.vertices[f][0] - X[0], mesh.vertices[f][1] - X[1]) <= tol)
            twin = long(f);
      }
    if (twin < 0) {
      std::ostringstream msg;
      msg << "Structure/Axial constraint = periodic: the liner mesh's back face has a node at ("
          << X[0] << ", " << X[1] << ", " << X[2]
          << ") m with no node of the front face at the same (x, y); a periodic slice needs "
             "axial faces that match node for node (an extruded mesh)";
      throw std::invalid_argument(msg.str());
    }
    if (taken[std::size_t(twin)])
      throw std::invalid_argument(
          "Structure/Axial constraint = periodic: two nodes of the liner mesh's back face share "
          "one (x, y) of the front face; the axial faces must match node for node");
    taken[std::size_t(twin)] = 1;
    twins.push_back({std::uint32_t(twin), vtx});
  }
  if (front_count != back_count || front_count == 0) {
    std::ostringstream msg;
    msg << "Structure/Axial constraint = periodic: the liner mesh's front face has " << front_count
        << " nodes and its back face " << back_count
        << "; a periodic slice needs axial faces that match node for node (an extruded mesh)";
    throw std::invalid_argument(msg.str());
  }
  return twins;
}

}  // namespace tumbler::structure
