// A lifter's contact force split over its faces (lifter_sensors.h, lifter_face_shares): on the
// default profile's hex mesh every vertex of a lifter gives all of its impulse to its faces, a
// vertex inside a face to that face alone, one on an edge equally to the faces it joins; the
// leading face is the one ahead along the rotation; a mesh that names no parts is not split.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "tumbler/coupling/analysis/lifter_sensors.h"
#include "tumbler/meshes/liner_hex_mesh.h"
#include "tumbler/meshes/profile_outline.h"
#include "tumbler/structure/liner_mesh_topology.h"

namespace tumbler::coupling {
namespace {

using namespace analysis;

meshes::HexMesh coarse_liner(const meshes::LinerProfile& p) {
  meshes::HexMeshControls c;
  c.profile_element_size = 0.02;
  c.thickness_element_size = 0.02;
  c.axial_element_size = 0.05;
  c.z1 = 0.1;
  return meshes::make_liner_hex_mesh(p, c);
}

/// Lifter k's contact-surface vertices (those of its faces but the plate) and, per vertex, the
/// parts of the triangles it is on.
std::vector<std::uint32_t> lifter_vertices(const meshes::HexMesh& mesh,
                                           const structure::ContactSurface& s,
                                           unsigned k,
                                           std::vector<std::set<int>>& parts) {
  parts.assign(s.vertex_count(), {});
  for (std::size_t t = 0; t < s.triangles.size(); ++t) {
    const meshes::BoundaryFace& f = mesh.faces[s.triangle_face[t]];
    if (f.lifter == int(k) && f.part != int(meshes::SurfacePart::plate))
      for (std::uint32_t v : s.triangles[t])
        parts[v].insert(f.part);
  }
  std::vector<std::uint32_t> out;
  for (std::uint32_t v = 0; v < s.vertex_count(); ++v)
    if (!parts[v].empty())
      out.push_back(v);
  return out;
}

TEST(LifterFaces, EveryImpulseGoesToTheFacesItsVertexIsOn) {
  const meshes::LinerProfile p;
  const meshes::HexMesh mesh = coarse_liner(p);
  const structure::ContactSurface s = structure::contact_surface_of(mesh);
  for (unsigned k : {0u, 5u}) {
    const LifterFrame frame = lifter_frame(p, k);
    std::vector<std::set<int>> parts;
    const std::vector<std::uint32_t> vertices = lifter_vertices(mesh, s, k, parts);
    ASSERT_GT(vertices.size(), 20u);
    const auto share = lifter_face_shares(mesh, s, k, frame, vertices);
    ASSERT_EQ(share.size(), vertices.size());
    double across[kLifterFaces] = {0, 0, 0}, weight[kLifterFaces] = {0, 0, 0};
    int inside_top = 0;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const double sum = share[i][0] + share[i][1] + share[i][2];
      EXPECT_NEAR(sum, 1.0, 1e-15) << "vertex " << vertices[i];
      const std::set<int>& on = parts[vertices[i]];
      if (on == std::set<int>{int(meshes::SurfacePart::top)}) {
        EXPECT_EQ(share[i][std::size_t(LifterFace::top)], 1.0);
        ++inside_top;
      }
      const structure::Vector3& x = s.reference_position[vertices[i]];
      for (int f = 0; f < kLifterFaces; ++f) {
        across[f] += share[i][f] * (x[0] * frame.et[0] + x[1] * frame.et[1]);
        weight[f] += share[i][f];
      }
    }
    EXPECT_GT(inside_top, 0);
    std::printf("lifter %u: %zu vertices, %d inside the top; faces %.1f %.1f %.1f\n", k,
                vertices.size(), inside_top, weight[0], weight[1], weight[2]);
    for (int f = 0; f < kLifterFaces; ++f)
      ASSERT_GT(weight[f], 0.0) << lifter_face_name(LifterFace(f));
    // e_t points along the rotation: the leading face is ahead of the lifter's centre line, the
    // trailing face behind it.
    EXPECT_GT(across[int(LifterFace::leading)] / weight[int(LifterFace::leading)], 0.0);
    EXPECT_LT(across[int(LifterFace::trailing)] / weight[int(LifterFace::trailing)], 0.0);
  }
}

TEST(LifterFaces, AMeshThatNamesNoPartsIsNotSplit) {
  const meshes::LinerProfile p;
  meshes::HexMesh mesh = coarse_liner(p);
  const structure::ContactSurface s = structure::contact_surface_of(mesh);
  std::vector<std::set<int>> parts;
  const std::vector<std::uint32_t> vertices = lifter_vertices(mesh, s, 0, parts);
  for (meshes::BoundaryFace& f : mesh.faces)
    f.part = -1;
  EXPECT_TRUE(lifter_face_shares(mesh, s, 0, lifter_frame(p, 0), vertices).empty());
}

}  // namespace
}  // namespace tumbler::coupling
