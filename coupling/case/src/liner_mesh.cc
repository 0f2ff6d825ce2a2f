#include "tumbler/coupling/case/liner_mesh.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "tumbler/coupling/case/case_error.h"
#include "tumbler/coupling/case/case_value_text.h"
#include "tumbler/meshes/gmsh_io.h"
#include "tumbler/meshes/hex_mesh_quality.h"
#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/meshes/profile_outline.h"

namespace tumbler::coupling::cases {

meshes::HexMesh build_liner_mesh(const Case& c) {
  if (!c.structure.gmsh_file.empty())
    return meshes::read_gmsh(c.structure.gmsh_file);
  return meshes::make_liner_hex_mesh(c.mill.profile, c.structure.mesh);
}

meshes::SurfaceMesh rigid_liner_wall(const Case& c) {
  const meshes::HexMesh mesh = build_liner_mesh(c);
  meshes::SurfaceMesh s = meshes::boundary_surface(mesh, meshes::LinerBoundary::contact_surface);
  check_surface_matches_charge_wall(s, c);
  return s;
}

void check_surface_matches_charge_wall(const meshes::SurfaceMesh& s, const Case& c) {
  using detail::str;
  const std::string parameter =
      c.structure.gmsh_file.empty() ? "Liner mesh/Profile element size" : "Liner mesh/Gmsh file";
  const meshes::ProfileOutline o = meshes::make_outline(c.mill.profile);
  // The outline's chords and the mesh's chords both sample the same arcs; allow their sagitta.
  const double tol = std::max(2e-3, 0.05 * c.mill.profile.max_segment_length) +
                     0.02 * c.structure.mesh.profile_element_size;
  double z_lo = std::numeric_limits<double>::max(), z_hi = -z_lo;
  for (const auto& x : s.vertices) {
    z_lo = std::min(z_lo, x[2]);
    z_hi = std::max(z_hi, x[2]);
    const double best = meshes::nearest_outline_point(o, x[0], x[1]).distance;
    if (best > tol)
      throw CaseError(
          parameter,
          fmt::format("the liner's contact surface is not the charge's wall: its vertex ({:.4f}, "
                      "{:.4f}, {:.4f}) m is {:.4f} m from the Liner profile's outline "
                      "(allowed {:.4f} m); the mesh and the Liner subsection must describe "
                      "the same liner",
                      x[0], x[1], x[2], best, tol));
  }
  const double L = c.mill.slice_length, ztol = 1e-6 + 1e-6 * L;
  if (std::abs(z_lo) > ztol || std::abs(z_hi - L) > ztol)
    throw CaseError(
        c.structure.gmsh_file.empty() ? "Liner mesh/Full length" : "Liner mesh/Gmsh file",
        fmt::format(
            "the liner's contact surface spans z = [{}, {}] m but the charge fills the Mill's "
            "Length [0, {}] m; both must be the same slice",
            str(z_lo), str(z_hi), str(L)));
}

}  // namespace tumbler::coupling::cases
