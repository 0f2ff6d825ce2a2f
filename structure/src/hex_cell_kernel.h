#pragma once
/// @file hex_cell_kernel.h
/// Internal: the per-cell laws of the trilinear hexahedron, total-Lagrangian, 2x2x2 Gauss points.
/// Plain data in, plain data out (no deal.II), so the explicit loop, the matrix-free operator's
/// check and the critical-step estimate all call the same code.
///
/// Data of one cell: G[q][a][d] = dN_a/dX_d at Gauss point q (reference configuration), and
/// jxw[q] = det(dX/dxi) * weight. Nodal vectors are ue[3 a + c] (node a, component c), nodes in
/// deal.II's lexicographic hexahedron order.

#include <cmath>

#include "tumbler/structure/hyperelastic_material.h"
#include "tumbler/structure/mat3.h"

namespace tumbler::structure::detail {

constexpr int kNodes = 8;
constexpr int kQuadPoints = 8;
constexpr int kCellDofs = 24;
constexpr int kGradientsPerCell = kQuadPoints * kNodes * 3;

/// Gauss point q of the 2x2x2 rule on the unit cube, lexicographic like the nodes.
inline void gauss_point(int q, double xi[3]) {
  const double a = 0.5 - 0.5 / std::sqrt(3.0), b = 0.5 + 0.5 / std::sqrt(3.0);
  xi[0] = (q & 1) ? b : a;
  xi[1] = (q & 2) ? b : a;
  xi[2] = (q & 4) ? b : a;
}

/// Trilinear shape function a and its gradient on the unit cube at xi.
inline double shape_value(int a, const double xi[3]) {
  double n = 1.0;
  for (int d = 0; d < 3; ++d)
    n *= ((a >> d) & 1) ? xi[d] : 1.0 - xi[d];
  return n;
}
inline void shape_gradient(int a, const double xi[3], double g[3]) {
  double f[3], df[3];
  for (int d = 0; d < 3; ++d) {
    const bool one = (a >> d) & 1;
    f[d] = one ? xi[d] : 1.0 - xi[d];
    df[d] = one ? 1.0 : -1.0;
  }
  g[0] = df[0] * f[1] * f[2];
  g[1] = f[0] * df[1] * f[2];
  g[2] = f[0] * f[1] * df[2];
}

/// Reference geometry of one cell from its 8 vertices: G (kGradientsPerCell values), jxw (8),
/// and the lumped (row-sum) nodal volumes vol[a] = sum_q N_a(xi_q) jxw[q], so that the lumped mass
/// is density * vol. Returns the smallest det(dX/dxi) over the Gauss points (<= 0: bad cell).
inline double cell_geometry(const double x[kNodes][3], double* G, double* jxw, double* vol) {
  double min_det = 1e300;
  for (int a = 0; a < kNodes; ++a)
    vol[a] = 0.0;
  for (int q = 0; q < kQuadPoints; ++q) {
    double xi[3];
    gauss_point(q, xi);
    double dN[kNodes][3];
    Mat3 J = zero<double>();  // J_dk = dX_d / dxi_k
    for (int a = 0; a < kNodes; ++a) {
      shape_gradient(a, xi, dN[a]);
      for (int d = 0; d < 3; ++d)
        for (int k = 0; k < 3; ++k)
          J.m[3 * d + k] += x[a][d] * dN[a][k];
    }
    const double det = determinant(J);
    min_det = std::fmin(min_det, det);
    const Mat3 Jinv = inverse(J, det);
    jxw[q] = det * 0.125;
    for (int a = 0; a < kNodes; ++a) {
      // dN/dX_d = sum_k dN/dxi_k dxi_k/dX_d = sum_k dN_k Jinv_kd
      for (int d = 0; d < 3; ++d)
        G[(q * kNodes + a) * 3 + d] =
            dN[a][0] * Jinv.m[0 + d] + dN[a][1] * Jinv.m[3 + d] + dN[a][2] * Jinv.m[6 + d];
      vol[a] += shape_value(a, xi) * jxw[q];
    }
  }
  return min_det;
}

/// Deformation gradient F = I + sum_a u_a (x) G_qa at Gauss point q.
inline Mat3 deformation_gradient(const double* G, int q, const double* ue) {
  Mat3 F = identity<double>();
  const double* g = G + q * kNodes * 3;
  for (int a = 0; a < kNodes; ++a)
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d)
        F.m[3 * c + d] += ue[3 * a + c] * g[3 * a + d];
  return F;
}

/// fe[3a + c] += sum_d P_cd G_qad * w  (the virtual work of P on the shape gradients).
inline void add_stress_work(const double* G, int q, const Mat3& P, double w, double* fe) {
  const double* g = G + q * kNodes * 3;
  for (int a = 0; a < kNodes; ++a)
    for (int c = 0; c < 3; ++c)
      fe[3 * a + c] +=
          w * (P.m[3 * c] * g[3 * a] + P.m[3 * c + 1] * g[3 * a + 1] + P.m[3 * c + 2] * g[3 * a + 2]);
}

/// Internal force of one cell, fe = sum_q P(F_q) : grad N jxw_q (fe overwritten). With beta > 0
/// and ve given, adds the stiffness-proportional Rayleigh force beta * K(u) ve, where K(u) ve is
/// evaluated exactly as sum_q (dP/dF : grad ve) : grad N jxw_q. Returns -1, or the first Gauss
/// point where det F <= 0.
inline int cell_internal_force(const MaterialConstants& mat, const double* G, const double* jxw,
                               const double* ue, const double* ve, double beta, double* fe) {
  for (int i = 0; i < kCellDofs; ++i)
    fe[i] = 0.0;
  for (int q = 0; q < kQuadPoints; ++q) {
    const Mat3 F = deformation_gradient(G, q, ue);
    Mat3 P;
    if (!first_piola(mat, F, &P))
      return q;
    if (ve != nullptr && beta > 0.0) {
      Mat3 Hv = deformation_gradient(G, q, ve);
      for (int k = 0; k < 3; ++k)
        Hv.m[4 * k] -= 1.0;  // grad v, without the identity deformation_gradient adds
      Mat3 dP;
      if (!stress_derivative(mat, F, Hv, &dP))
        return q;
      for (int k = 0; k < 9; ++k)
        P.m[k] += beta * dP.m[k];
    }
    add_stress_work(G, q, P, jxw[q], fe);
  }
  return -1;
}

/// Element tangent stiffness Ke[24 * i + j] = d fe_i / d ue_j at the state ue, and the internal
/// force fe. Returns -1 or the failing Gauss point.
inline int cell_stiffness(const MaterialConstants& mat, const double* G, const double* jxw,
                          const double* ue, double* Ke, double* fe) {
  for (int i = 0; i < kCellDofs; ++i)
    fe[i] = 0.0;
  for (int i = 0; i < kCellDofs * kCellDofs; ++i)
    Ke[i] = 0.0;
  for (int q = 0; q < kQuadPoints; ++q) {
    const Mat3 F = deformation_gradient(G, q, ue);
    Mat3 P;
    double A[81];
    if (!first_piola(mat, F, &P) || !tangent(mat, F, A))
      return q;
    add_stress_work(G, q, P, jxw[q], fe);
    const double* g = G + q * kNodes * 3;
    // Ke[(a,c),(b,k)] = sum_{J,L} A[cJ kL] g_aJ g_bL jxw
    for (int a = 0; a < kNodes; ++a)
      for (int c = 0; c < 3; ++c) {
        double t[3][3];  // t[k][L] = sum_J A[cJ kL] g_aJ
        for (int k = 0; k < 3; ++k)
          for (int L = 0; L < 3; ++L) {
            double s = 0.0;
            for (int J = 0; J < 3; ++J)
              s += A[9 * (3 * c + J) + 3 * k + L] * g[3 * a + J];
            t[k][L] = s;
          }
        double* row = Ke + kCellDofs * (3 * a + c);
        for (int b = 0; b < kNodes; ++b)
          for (int k = 0; k < 3; ++k)
            row[3 * b + k] +=
                jxw[q] * (t[k][0] * g[3 * b] + t[k][1] * g[3 * b + 1] + t[k][2] * g[3 * b + 2]);
      }
  }
  return -1;
}

/// Cell averages of the Cauchy von Mises stress, the pressure -tr(sigma)/3, the strain energy
/// density W (per reference volume), and the cell's strain energy. false when det F <= 0.
struct CellStress {
  double von_mises, pressure, energy_density, energy;
};
inline bool cell_stress(const MaterialConstants& mat, const double* G, const double* jxw,
                        const double* ue, CellStress* out) {
  double vm = 0, p = 0, e = 0, vol = 0;
  for (int q = 0; q < kQuadPoints; ++q) {
    const Mat3 F = deformation_gradient(G, q, ue);
    Mat3 P;
    double W;
    if (!first_piola(mat, F, &P) || !strain_energy(mat, F, &W))
      return false;
    const Mat3 sigma = cauchy_stress(P, F);
    vm += jxw[q] * von_mises(sigma);
    p -= jxw[q] * trace(sigma) / 3.0;
    e += jxw[q] * W;
    vol += jxw[q];
  }
  *out = CellStress{vm / vol, p / vol, e / vol, e};
  return true;
}

}  // namespace tumbler::structure::detail
