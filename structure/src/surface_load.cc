#include "tumbler/structure/surface_load.h"

#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace tumbler::structure {

std::vector<double> traction_forces(const meshes::HexMesh& mesh,
                                    const ContactSurface& surface,
                                    const std::function<bool(const meshes::BoundaryFace&)>& select,
                                    const TractionField& traction) {
  std::unordered_map<std::uint32_t, std::size_t> surface_index;
  for (std::size_t i = 0; i < surface.mesh_vertex.size(); ++i)
    surface_index[surface.mesh_vertex[i]] = i;
  std::vector<double> forces(3 * surface.vertex_count(), 0.0);
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  for (const auto& face : mesh.faces) {
    if (face.boundary != meshes::LinerBoundary::contact_surface || !select(face))
      continue;
    Vector3 x[4];
    std::size_t s[4];
    for (int k = 0; k < 4; ++k) {
      x[k] = mesh.vertices[face.vertices[k]];
      const auto it = surface_index.find(face.vertices[k]);
      if (it == surface_index.end())
        throw std::invalid_argument(
            "traction_forces: a contact face vertex is not on the model's surface");
      s[k] = it->second;
    }
    for (int qi = 0; qi < 2; ++qi)
      for (int qj = 0; qj < 2; ++qj) {
        const double a = g[qi], b = g[qj];
        const double N[4] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
        // Tangents dX/da, dX/db of the bilinear map; their cross product is n dA / (da db).
        Vector3 ta{}, tb{}, X{};
        for (int d = 0; d < 3; ++d) {
          ta[d] = (1 - b) * (x[1][d] - x[0][d]) + b * (x[3][d] - x[2][d]);
          tb[d] = (1 - a) * (x[2][d] - x[0][d]) + a * (x[3][d] - x[1][d]);
          X[d] = N[0] * x[0][d] + N[1] * x[1][d] + N[2] * x[2][d] + N[3] * x[3][d];
        }
        const Vector3 cr{ta[1] * tb[2] - ta[2] * tb[1], ta[2] * tb[0] - ta[0] * tb[2],
                         ta[0] * tb[1] - ta[1] * tb[0]};
        const double area = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
        if (!(area > 0))
          continue;
        const Vector3 n{cr[0] / area, cr[1] / area, cr[2] / area};
        const Vector3 t = traction(X, n);
        const double w = 0.25 * area;
        for (int k = 0; k < 4; ++k)
          for (int d = 0; d < 3; ++d)
            forces[3 * s[k] + d] += w * N[k] * t[d];
      }
  }
  return forces;
}

Vector3 total_force(const std::vector<double>& forces) {
  Vector3 t{0, 0, 0};
  for (std::size_t i = 0; i < forces.size(); ++i)
    t[i % 3] += forces[i];
  return t;
}

}  // namespace tumbler::structure
