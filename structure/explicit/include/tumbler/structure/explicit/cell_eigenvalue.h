#pragma once
/// @file cell_eigenvalue.h
/// The cell's share of Irons' bound on the explicit step (explicit_stability.h).

#include "tumbler/structure/hyperelastic_material.h"

namespace tumbler::structure {

/// lambda_e, the largest eigenvalue of M_e^-1 K_e(ue) of one cell: the lumped masses node_mass
/// (8) and the exact tangent at its nodal displacements ue (24), from its reference geometry
/// (Jinv, jxw: hex_cell_kernel.h). Infinity when a Gauss point has det F <= 0.
double cell_largest_eigenvalue(const MaterialConstants& material,
                               bool mean_dilatation,
                               const double* inverse_jacobians,
                               const double* jxw,
                               const double* node_mass,
                               const double* ue);

}  // namespace tumbler::structure
