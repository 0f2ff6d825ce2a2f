// The hexahedron's laws Gauss point by Gauss point (hex_cell_kernel.h), as the CUDA backend runs
// them with a thread per point: each point's and each node's piece is the cell-wide function's
// value bit for bit, and the decomposition with the cell's sums over its points taken in the
// device's butterfly order is the cell's force to round-off, elastic and in dual numbers.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "tumbler/structure/dual_number.h"
#include "tumbler/structure/hyperelastic_material.h"
#include "tumbler/structure/kernel/hex_cell_kernel.h"

namespace tumbler::structure {
namespace {

using detail::kCellDofs;
using detail::kInverseJacobianPerCell;
using detail::kQuadPoints;

/// A distorted cell of about 1 cm, and displacements of about `strain` times its size.
struct TestCell {
  double Jinv[kInverseJacobianPerCell], jxw[kQuadPoints], ue[kCellDofs], ve[kCellDofs];
};
TestCell distorted_cell(double strain) {
  TestCell c;
  double x[8][3], vol[8];
  for (int a = 0; a < 8; ++a)
    for (int d = 0; d < 3; ++d)
      x[a][d] = ((a >> d) & 1) * (0.01 + 0.002 * d) + 0.0011 * std::sin(3.0 * a + d + 0.4);
  EXPECT_GT(detail::cell_geometry(x, c.Jinv, c.jxw, vol), 0.0);
  for (int i = 0; i < kCellDofs; ++i) {
    c.ue[i] = strain * 0.01 * std::cos(1.7 * i + 0.3);
    c.ve[i] = 0.2 * std::sin(0.9 * i + 1.1);
  }
  return c;
}

/// The device's sum over a cell's eight threads: x_i += x_(i xor m) for m = 1, 2, 4.
template <class T>
void butterfly_sum(T* x) {
  for (int m = 1; m < 8; m <<= 1) {
    T y[kQuadPoints];
    for (int i = 0; i < kQuadPoints; ++i)
      y[i] = x[i] + x[i ^ m];
    std::copy(y, y + kQuadPoints, x);
  }
}

/// cell_forces_by_gauss_points.cuh's sequence on the host, point by point; returns the verdict.
template <class T>
int force_by_gauss_points(
    const MaterialConstants& mat, bool mean_dilatation, const TestCell& c, const T* ue, T* fe) {
  Mat3T<T> F[kQuadPoints], P[kQuadPoints], cof[kQuadPoints], Q[kQuadPoints];
  T J[kQuadPoints], wJ[kQuadPoints], s[kQuadPoints];
  double w[kQuadPoints];
  int verdict = -1;
  for (int q = 0; q < kQuadPoints; ++q) {
    F[q] = detail::deformation_gradient_at(detail::reference_gradient_at_gauss_point(ue, q),
                                           c.Jinv + 9 * q);
    J[q] = determinant(F[q]);
    wJ[q] = T(c.jxw[q]) * J[q];
    w[q] = c.jxw[q];
  }
  if (mean_dilatation) {
    butterfly_sum(wJ);
    butterfly_sum(w);
    for (int q = 0; q < kQuadPoints; ++q) {
      if (!(J[q] > 0.0) && verdict < 0)
        verdict = q;
      const T Jbar = wJ[q] * (1.0 / w[q]);
      s[q] = T(c.jxw[q]) * detail::dilated_point_stress(
                               mat, F[q], J[q], Jbar, volumetric_factor(mat, Jbar), &cof[q], &P[q]);
    }
    butterfly_sum(s);
    for (int q = 0; q < kQuadPoints; ++q) {
      const T Jbar = wJ[q] * (1.0 / w[q]);
      detail::add_dilatation_pressure(s[q] / (Jbar * w[q]), cof[q], &P[q]);
    }
  } else {
    for (int q = 0; q < kQuadPoints; ++q)
      if (!first_piola(mat, F[q], &P[q]) && verdict < 0)
        verdict = q;
  }
  for (int q = 0; q < kQuadPoints; ++q)
    Q[q] = detail::stress_work_at(c.Jinv + 9 * q, c.jxw[q], P[q]);
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
      fe[3 * a + i] = detail::reference_gradient_work_at_node(Q, a, i);
  return verdict;
}

TEST(HexPointKernel, EachPointsGradientAndEachNodesWorkAreTheCellsBitForBit) {
  const TestCell c = distorted_cell(0.1);
  Mat3 H[kQuadPoints], Q[kQuadPoints];
  detail::reference_gradients_at_gauss_points(c.ue, H);
  for (int q = 0; q < kQuadPoints; ++q) {
    const Mat3 Hq = detail::reference_gradient_at_gauss_point(c.ue, q);
    for (int k = 0; k < 9; ++k) {
      EXPECT_EQ(Hq.m[k], H[q].m[k]) << "point " << q << " entry " << k;
      Q[q].m[k] = std::sin(1.3 * q + 0.7 * k + 0.2);
    }
  }
  double fe[kCellDofs] = {};
  detail::add_reference_gradient_work(Q, fe);
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(detail::reference_gradient_work_at_node(Q, a, i), fe[3 * a + i])
          << "node " << a << " component " << i;
}

TEST(HexPointKernel, PointByPointIsTheCellsForceToRoundOff) {
  MaterialParameters neo = mat007_rubber(1.5e6);
  neo.model = MaterialModel::neo_hookean;
  for (const MaterialParameters& law : {mat007_rubber(1.5e6), neo})
    for (bool mean_dilatation : {true, false})
      for (double strain : {0.01, 0.1}) {
        const MaterialConstants mat = make_constants(law);
        const TestCell c = distorted_cell(strain);
        const std::string what = std::string(to_string(law.model)) +
                                 (mean_dilatation ? " mean dilatation" : "") + " strain " +
                                 std::to_string(strain);
        double f_cell[kCellDofs], f_points[kCellDofs], scale = 0;
        ASSERT_EQ(detail::cell_elastic_force(mat, mean_dilatation, c.Jinv, c.jxw, c.ue, f_cell),
                  -1);
        ASSERT_EQ(force_by_gauss_points(mat, mean_dilatation, c, c.ue, f_points), -1) << what;
        for (double f : f_cell)
          scale = std::max(scale, std::abs(f));
        ASSERT_GT(scale, 0);
        for (int i = 0; i < kCellDofs; ++i)
          EXPECT_NEAR(f_points[i], f_cell[i], 1e-14 * scale) << what << " dof " << i;

        // The Rayleigh pass: forces and their derivative along the velocity.
        Dual<double> ud[kCellDofs], fd_cell[kCellDofs], fd_points[kCellDofs];
        for (int i = 0; i < kCellDofs; ++i)
          ud[i] = Dual<double>(c.ue[i], c.ve[i]);
        ASSERT_EQ(detail::cell_elastic_force(mat, mean_dilatation, c.Jinv, c.jxw, ud, fd_cell), -1);
        ASSERT_EQ(force_by_gauss_points(mat, mean_dilatation, c, ud, fd_points), -1);
        double dscale = 0;
        for (const Dual<double>& f : fd_cell)
          dscale = std::max(dscale, std::abs(f.d));
        ASSERT_GT(dscale, 0);
        for (int i = 0; i < kCellDofs; ++i) {
          EXPECT_NEAR(fd_points[i].v, fd_cell[i].v, 1e-14 * scale) << what << " dual dof " << i;
          EXPECT_NEAR(fd_points[i].d, fd_cell[i].d, 1e-13 * dscale) << what << " dual dof " << i;
        }
      }
}

TEST(HexPointKernel, AnInvertedCellsFirstBadPointIsTheCells) {
  const MaterialConstants mat = make_constants(mat007_rubber(1.5e6));
  TestCell c = distorted_cell(0.01);
  for (int a = 0; a < 8; ++a)
    c.ue[3 * a] = -0.03 * (a & 1);  // folds the cell through itself along x
  for (bool mean_dilatation : {true, false}) {
    double f[kCellDofs];
    const int expected = detail::cell_elastic_force(mat, mean_dilatation, c.Jinv, c.jxw, c.ue, f);
    ASSERT_GE(expected, 0);
    EXPECT_EQ(force_by_gauss_points(mat, mean_dilatation, c, c.ue, f), expected);
  }
}

}  // namespace
}  // namespace tumbler::structure
