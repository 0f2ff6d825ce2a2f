#pragma once
/// @file liner_mesh_topology.h
/// What both liner models (the deal.II model and the explicit liner) read off the hex mesh in the
/// same way: the checked options and held components, the contact surface's triangles, and the
/// periodic slice's vertex twins. Plain C++.

#include <array>
#include <cstdint>
#include <vector>

#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/structure/liner_types.h"

namespace tumbler::structure {

/// Throws std::invalid_argument naming the Structure/ parameter, its value and the allowed range.
void check_structure_options(const StructureOptions& options);

/// The components held at zero: the options' own conditions, or when there are none the defaults
/// (the bolted face fully; for plane strain u_z on both axial faces).
std::vector<DirichletCondition> held_components(const StructureOptions& options);

/// The contact surface: the mesh's contact faces, each as two triangles (lexicographic quad
/// 0 1 2 3 is the cycle 0 1 3 2; both keep the outward normal) over surface vertices numbered in
/// the order first seen. dof is left empty: each model numbers its own DoFs.
ContactSurface contact_surface_of(const meshes::HexMesh& mesh);

/// A periodic slice's ties: for every vertex of the axial back face, its twin on the front face at
/// the same (x, y) (within 1e-9 of the mesh's radial extent), as {front, back}, in the order of the
/// back vertices. Throws std::invalid_argument (naming Structure/Axial constraint) when a back
/// vertex has no twin, two share one, or the faces' vertex counts differ.
std::vector<std::array<std::uint32_t, 2>> periodic_vertex_twins(const meshes::HexMesh& mesh);

}  // namespace tumbler::structure
