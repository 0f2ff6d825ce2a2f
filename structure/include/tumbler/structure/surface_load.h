#pragma once
/// @file surface_load.h
/// Nodal forces on the contact surface from distributed loads given on the reference surface:
/// f_a = integral over the chosen faces of N_a t dA (bilinear face shape functions, 2x2 Gauss
/// points), the consistent nodal forces of a dead traction t. A pressure p is the traction -p n
/// with n the outward normal of the rubber.

#include <functional>
#include <vector>

#include "tumbler/meshes/hex_mesh.h"
#include "tumbler/structure/liner_model.h"

namespace tumbler::structure {

/// Traction at a reference point X of a face with outward unit normal n [Pa].
using TractionField = std::function<Vector3(const Vector3& X, const Vector3& n)>;

/// 3 values per surface vertex of `surface`; faces that are not contact faces, or that `select`
/// rejects, carry no load. The outward normal is (x1 - x0) x (x2 - x0) of the face's lexicographic
/// vertex order, normalised (the HexMesh convention).
std::vector<double> traction_forces(const meshes::HexMesh& mesh,
                                    const ContactSurface& surface,
                                    const std::function<bool(const meshes::BoundaryFace&)>& select,
                                    const TractionField& traction);

/// Total force of a nodal force array (3 per vertex) [N].
Vector3 total_force(const std::vector<double>& forces);

}  // namespace tumbler::structure
