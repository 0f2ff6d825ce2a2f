#pragma once
/// @file liner_mesh.h
/// The liner of a case as meshes: the hexahedral volume mesh of the rubber (generated from the
/// Liner profile and Liner mesh controls, or read from Liner mesh/Gmsh file) and its contact
/// surface, which is the charge's wall in a rigid run and the start of it in a coupled one.

#include "tumbler/coupling/case/case_parameters.h"
#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/meshes/surface_mesh.h"

namespace tumbler::coupling::cases {

/// The liner's hex mesh of the case: from Liner mesh/Gmsh file, or generated.
meshes::HexMesh build_liner_mesh(const Case& c);

/// The rigid-liner wall of a case: the contact surface of the liner's hex mesh, undeformed (the
/// same surface a deformable run starts from). triangle_tag is the face index in the mesh.
meshes::SurfaceMesh rigid_liner_wall(const Case& c);

/// The contact surface must be the charge's wall: on the Liner profile's outline and spanning the
/// slice the charge fills. Throws CaseError naming the mesh's parameter otherwise (a .msh of
/// another liner, or of another length).
void check_surface_matches_charge_wall(const meshes::SurfaceMesh& surface, const Case& c);

}  // namespace tumbler::coupling::cases
