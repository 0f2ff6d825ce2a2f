/// @file cell_eigenvalue.cc
/// lambda_e by a dense symmetric eigenvalue solve (24 x 24, Eigen): at setup for every cell, and
/// for the strained cells when the margin at the current state is asked for.

#include "tumbler/structure/explicit/cell_eigenvalue.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "tumbler/structure/kernel/hex_cell_kernel.h"

namespace tumbler::structure {

double cell_largest_eigenvalue(const MaterialConstants& material,
                               bool mean_dilatation,
                               const double* inverse_jacobians,
                               const double* jxw,
                               const double* node_mass,
                               const double* ue) {
  using detail::kCellDofs;
  double fe[kCellDofs], Ke[kCellDofs * kCellDofs];
  if (detail::cell_stiffness(material, mean_dilatation, inverse_jacobians, jxw, ue, Ke, fe) >= 0)
    return std::numeric_limits<double>::infinity();
  // M_e^-1/2 K_e M_e^-1/2 with the lumped M_e: the same eigenvalues as M_e^-1 K_e, symmetric. The
  // hyperelastic tangent is symmetric; the average removes round-off.
  Eigen::Matrix<double, kCellDofs, kCellDofs> S;
  for (int i = 0; i < kCellDofs; ++i)
    for (int j = 0; j < kCellDofs; ++j)
      S(i, j) = 0.5 * (Ke[kCellDofs * i + j] + Ke[kCellDofs * j + i]) /
                std::sqrt(node_mass[i / 3] * node_mass[j / 3]);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, kCellDofs, kCellDofs>> eig(
      S, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().maxCoeff();
}

}  // namespace tumbler::structure
