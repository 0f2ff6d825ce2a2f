#pragma once
/// @file hex_cell_kernel.h
/// Internal: the per-cell laws of the trilinear hexahedron, total-Lagrangian, 2x2x2 Gauss points.
/// Plain data in, plain data out (no deal.II), so the explicit loop, the matrix-free operator's
/// check and the critical-step estimate all call the same code.
///
/// Data of one cell: the inverse Jacobian Jinv[9 q + 3 k + d] = dxi_k/dX_d of the reference map
/// at Gauss point q, and jxw[q] = det(dX/dxi) * weight. Nodal vectors are ue[3 a + c] (node a,
/// component c), nodes in deal.II's lexicographic hexahedron order (bit d of a: the node's unit-cube
/// coordinate d), Gauss points likewise.
///
/// The shape gradients are not stored: dN_a/dX = grad_xi N_a(xi_q) Jinv_q, and grad_xi N_a at the
/// Gauss points is the same for every cell, a tensor product of 1D factors. So the gradient of a
/// nodal field at the 8 points is taken by sum factorization (differences along one direction,
/// then 2-point interpolation along the other two), then mapped by Jinv_q; the force is the exact
/// transpose. Against storing the 192 shape gradients of a cell this reads 72 numbers instead of
/// 192 and takes about half the arithmetic.

#include <algorithm>
#include <cmath>

#include "tumbler/structure/dual_number.h"
#include "tumbler/structure/hyperelastic_material.h"
#include "tumbler/structure/kernel/cell_lanes.h"
#include "tumbler/structure/mat3.h"

namespace tumbler::structure::detail {

constexpr int kNodes = 8;
constexpr int kQuadPoints = 8;
constexpr int kCellDofs = 24;
constexpr int kInverseJacobianPerCell = kQuadPoints * 9;

/// The 2-point Gauss rule on [0, 1]: xi = 1/2 -+ 1/(2 sqrt 3) (the double nearest sqrt 3). The
/// linear 1D shape functions there: phi_0(g_0) = phi_1(g_1) = kGaussHigh, phi_0(g_1) = phi_1(g_0)
/// = kGaussLow.
constexpr double kGaussLow = 0.5 - 0.5 / 1.7320508075688772;
constexpr double kGaussHigh = 0.5 + 0.5 / 1.7320508075688772;

/// The cube root of a ratio of volume changes, Jbar / J_q, which in a cell of rubber is within
/// a few per mille of 1: a cubic Taylor start and two Halley steps, y <- y (y^3 + 2x) / (2y^3 + x)
/// (cubic convergence: the start's 2e-4 at |x - 1| = 0.25 becomes 1e-11, then round-off), within
/// 3 ulp of std::cbrt at a fraction of its cost, and free of branches, so that it runs in SIMD
/// lanes. Beyond |x - 1| < 0.25 the overloads below take std::cbrt.
template <class T>
TUMBLER_HD inline T ratio_cube_root_near_one(const T& x) {
  const T d = x - 1.0;
  T y = 1.0 + d * (1.0 / 3.0 - d * (1.0 / 9.0 - d * (5.0 / 81.0)));
  for (int k = 0; k < 2; ++k) {
    const T y3 = y * y * y;
    y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
  }
  return y;
}
TUMBLER_HD inline bool ratio_near_one(double x) {
  return std::abs(x - 1.0) < 0.25;
}
TUMBLER_HD inline double ratio_cube_root(double x) {
  return ratio_near_one(x) ? ratio_cube_root_near_one(x) : std::cbrt(x);
}
#if !defined(__CUDACC__)
inline Lanes ratio_cube_root(const Lanes& x) {
  Lanes y = ratio_cube_root_near_one(x);
  for (int l = 0; l < kLanes; ++l)
    if (!ratio_near_one(x[l]))
      y.set(l, std::cbrt(x[l]));
  return y;
}
#endif
/// Dual numbers (the Rayleigh beta pass, the tangent) keep cbrt and its exact derivative.
template <class T>
TUMBLER_HD inline Dual<T> ratio_cube_root(const Dual<T>& x) {
  return cbrt(x);
}

/// Gauss point q of the 2x2x2 rule on the unit cube, lexicographic like the nodes.
TUMBLER_HD inline void gauss_point(int q, double xi[3]) {
  for (int d = 0; d < 3; ++d)
    xi[d] = ((q >> d) & 1) ? kGaussHigh : kGaussLow;
}

/// Trilinear shape function a and its gradient on the unit cube at xi.
TUMBLER_HD inline double shape_value(int a, const double xi[3]) {
  double n = 1.0;
  for (int d = 0; d < 3; ++d)
    n *= ((a >> d) & 1) ? xi[d] : 1.0 - xi[d];
  return n;
}
TUMBLER_HD inline void shape_gradient(int a, const double xi[3], double g[3]) {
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

/// J_dk = dX_d / dxi_k, the Jacobian of the trilinear map of a cell with vertices x, at xi.
TUMBLER_HD inline Mat3 reference_jacobian(const double x[kNodes][3], const double xi[3]) {
  Mat3 J = zero<double>();
  for (int a = 0; a < kNodes; ++a) {
    double g[3];
    shape_gradient(a, xi, g);
    for (int d = 0; d < 3; ++d)
      for (int k = 0; k < 3; ++k)
        J.m[3 * d + k] += x[a][d] * g[k];
  }
  return J;
}

/// Reference shape gradients G[3 a + d] = dN_a/dX_d at xi (any point of the unit cube, not only
/// a Gauss point: the point probes use it too). Returns det(dX/dxi).
TUMBLER_HD inline double reference_gradients(const double x[kNodes][3],
                                             const double xi[3],
                                             double* G) {
  const Mat3 J = reference_jacobian(x, xi);
  const double det = determinant(J);
  const Mat3 Jinv = inverse(J, det);
  for (int a = 0; a < kNodes; ++a) {
    double dN[3];
    shape_gradient(a, xi, dN);
    // dN/dX_d = sum_k dN/dxi_k dxi_k/dX_d = sum_k dN_k Jinv_kd
    for (int d = 0; d < 3; ++d)
      G[3 * a + d] = dN[0] * Jinv.m[0 + d] + dN[1] * Jinv.m[3 + d] + dN[2] * Jinv.m[6 + d];
  }
  return det;
}

/// Reference geometry of one cell from its 8 vertices: Jinv (kInverseJacobianPerCell values), jxw
/// (8), and the lumped (row-sum) nodal volumes vol[a] = sum_q N_a(xi_q) jxw[q], so that the lumped
/// mass is density * vol. Returns the smallest det(dX/dxi) over the Gauss points and the corners
/// (<= 0: a bad cell).
TUMBLER_HD inline double cell_geometry(const double x[kNodes][3],
                                       double* Jinv,
                                       double* jxw,
                                       double* vol) {
  double min_det = 1e300;
  for (int a = 0; a < kNodes; ++a)
    vol[a] = 0.0;
  for (int q = 0; q < kQuadPoints; ++q) {
    double xi[3];
    gauss_point(q, xi);
    const Mat3 J = reference_jacobian(x, xi);
    const double det = determinant(J);
    const Mat3 inv = inverse(J, det);
    for (int i = 0; i < 9; ++i)
      Jinv[9 * q + i] = inv.m[i];
    min_det = std::fmin(min_det, det);
    jxw[q] = det * 0.125;
    for (int a = 0; a < kNodes; ++a)
      vol[a] += shape_value(a, xi) * jxw[q];
  }
  // A cell can be valid at every Gauss point and inverted at a corner: check the corners too.
  for (int corner = 0; corner < kNodes; ++corner) {
    const double xi[3] = {double(corner & 1), double((corner >> 1) & 1), double((corner >> 2) & 1)};
    min_det = std::fmin(min_det, determinant(reference_jacobian(x, xi)));
  }
  return min_det;
}

/// Deformation gradient F = I + sum_a u_a (x) G_a at one point, from the shape gradients there
/// G[3 a + d] = dN_a/dX_d (reference_gradients): the point probes, anywhere in a cell.
template <class T>
TUMBLER_HD inline Mat3T<T> point_deformation_gradient(const double* G, const T* ue) {
  Mat3T<T> F = identity<T>();
  for (int a = 0; a < kNodes; ++a)
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d)
        F.m[3 * c + d] += ue[3 * a + c] * G[3 * a + d];
  return F;
}

/// The two directions other than k, in a fixed order: j = (k + 1) % 3, l = (k + 2) % 3.
TUMBLER_HD inline int other_direction(int k, int which) {
  return (k + 1 + which) % 3;
}

/// Reference gradients H[q].m[3 c + k] = du_c/dxi_k at the 8 Gauss points of the nodal field ue,
/// by sum factorization: along k the trilinear field's derivative is the difference of the two
/// nodes (the same at both Gauss points of k), along the other two it is interpolated with the
/// 1D weights kGaussHigh/kGaussLow. 28 operations per component and direction against 128.
template <class T>
TUMBLER_HD inline void reference_gradients_at_gauss_points(const T* ue, Mat3T<T>* H) {
  constexpr double hi = kGaussHigh, lo = kGaussLow;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) {
      const int j = other_direction(k, 0), l = other_direction(k, 1);
      T D[2][2], E[2][2];
      for (int bj = 0; bj < 2; ++bj)
        for (int bl = 0; bl < 2; ++bl) {
          const int a = (bj << j) | (bl << l);
          D[bj][bl] = ue[3 * (a | (1 << k)) + c] - ue[3 * a + c];
        }
      for (int bl = 0; bl < 2; ++bl) {  // to the Gauss points along j
        E[0][bl] = hi * D[0][bl] + lo * D[1][bl];
        E[1][bl] = lo * D[0][bl] + hi * D[1][bl];
      }
      for (int qj = 0; qj < 2; ++qj) {  // along l, and the same value at both points along k
        const T at_low = hi * E[qj][0] + lo * E[qj][1], at_high = lo * E[qj][0] + hi * E[qj][1];
        for (int qk = 0; qk < 2; ++qk) {
          H[(qk << k) | (qj << j)].m[3 * c + k] = at_low;
          H[(qk << k) | (qj << j) | (1 << l)].m[3 * c + k] = at_high;
        }
      }
    }
}

/// The 1D weights of a Gauss point's coordinate bit on the two nodes of a direction: the node on
/// the point's side (bit equal) weighs kGaussHigh, the other kGaussLow.
TUMBLER_HD inline void gauss_weights(int bit, double* w0, double* w1) {
  *w0 = bit ? kGaussLow : kGaussHigh;
  *w1 = bit ? kGaussHigh : kGaussLow;
}

/// reference_gradients_at_gauss_points at Gauss point q alone, with the same arithmetic (so the
/// same bits): the device's way, a thread per Gauss point.
template <class T>
TUMBLER_HD inline Mat3T<T> reference_gradient_at_gauss_point(const T* ue, int q) {
  Mat3T<T> H;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) {
      const int j = other_direction(k, 0), l = other_direction(k, 1);
      double wj0, wj1, wl0, wl1;
      gauss_weights((q >> j) & 1, &wj0, &wj1);
      gauss_weights((q >> l) & 1, &wl0, &wl1);
      T E[2];
      for (int bl = 0; bl < 2; ++bl) {
        const int a0 = bl << l, a1 = (1 << j) | (bl << l);
        E[bl] = wj0 * (ue[3 * (a0 | (1 << k)) + c] - ue[3 * a0 + c]) +
                wj1 * (ue[3 * (a1 | (1 << k)) + c] - ue[3 * a1 + c]);
      }
      H.m[3 * c + k] = wl0 * E[0] + wl1 * E[1];
    }
  return H;
}

/// The transpose of reference_gradients_at_gauss_points: fe[3 a + c] += sum_q sum_k
/// Q[q].m[3 c + k] dN_a/dxi_k(xi_q), for any Q (here w_q P_q Jinv_q^T, the stress's virtual work
/// on the shape gradients).
template <class T>
TUMBLER_HD inline void add_reference_gradient_work(const Mat3T<T>* Q, T* fe) {
  constexpr double hi = kGaussHigh, lo = kGaussLow;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) {
      const int j = other_direction(k, 0), l = other_direction(k, 1);
      T R[2][2], S[2][2];
      for (int qj = 0; qj < 2; ++qj)  // both points along k see the same derivative
        for (int ql = 0; ql < 2; ++ql) {
          const int q = (qj << j) | (ql << l);
          R[qj][ql] = Q[q].m[3 * c + k] + Q[q | (1 << k)].m[3 * c + k];
        }
      for (int ql = 0; ql < 2; ++ql) {  // from the Gauss points along j to the nodes
        S[0][ql] = hi * R[0][ql] + lo * R[1][ql];
        S[1][ql] = lo * R[0][ql] + hi * R[1][ql];
      }
      for (int bj = 0; bj < 2; ++bj) {  // along l; d phi / d xi = -1 at node 0, +1 at node 1
        const T to_low = hi * S[bj][0] + lo * S[bj][1], to_high = lo * S[bj][0] + hi * S[bj][1];
        const int a = bj << j, b = a | (1 << l);
        fe[3 * a + c] -= to_low;
        fe[3 * (a | (1 << k)) + c] += to_low;
        fe[3 * b + c] -= to_high;
        fe[3 * (b | (1 << k)) + c] += to_high;
      }
    }
}

/// add_reference_gradient_work's sum into fe[3 a + c] alone (node a, component c), with the same
/// arithmetic (so the same bits), from the 8 points' Q: a thread per node.
template <class T>
TUMBLER_HD inline T reference_gradient_work_at_node(const Mat3T<T>* Q, int a, int c) {
  T f(0.0);
  for (int k = 0; k < 3; ++k) {
    const int j = other_direction(k, 0), l = other_direction(k, 1);
    double wj0, wj1, wl0, wl1;
    gauss_weights((a >> j) & 1, &wj0, &wj1);
    gauss_weights((a >> l) & 1, &wl0, &wl1);
    T S[2];
    for (int ql = 0; ql < 2; ++ql) {
      const int q0 = ql << l, q1 = (1 << j) | (ql << l);
      S[ql] = wj0 * (Q[q0].m[3 * c + k] + Q[q0 | (1 << k)].m[3 * c + k]) +
              wj1 * (Q[q1].m[3 * c + k] + Q[q1 | (1 << k)].m[3 * c + k]);
    }
    const T to = wl0 * S[0] + wl1 * S[1];
    if ((a >> k) & 1)
      f += to;
    else
      f -= to;
  }
  return f;
}

/// F_q = I + H_q Jinv_q at one Gauss point, from its reference gradient H_q and its inverse
/// Jacobian g = Jinv + 9 q.
template <class T, class R>
TUMBLER_HD inline Mat3T<T> deformation_gradient_at(const Mat3T<T>& H, const R* g) {
  Mat3T<T> F;
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d)
      F.m[3 * c + d] = (c == d ? T(1.0) : T(0.0)) + H.m[3 * c] * g[d] + H.m[3 * c + 1] * g[3 + d] +
                       H.m[3 * c + 2] * g[6 + d];
  return F;
}

/// Deformation gradients F_q = I + H_q Jinv_q at the 8 Gauss points. R, the type of the reference
/// geometry (Jinv, jxw), is double, or Lanes for a group of cells.
template <class T, class R>
TUMBLER_HD inline void deformation_gradients(const R* Jinv, const T* ue, Mat3T<T>* F) {
  Mat3T<T> H[kQuadPoints];
  reference_gradients_at_gauss_points(ue, H);
  for (int q = 0; q < kQuadPoints; ++q)
    F[q] = deformation_gradient_at(H[q], Jinv + 9 * q);
}

/// Q_q = w_q P_q Jinv_q^T at one Gauss point (g = Jinv + 9 q, w = jxw[q]).
template <class T, class R>
TUMBLER_HD inline Mat3T<T> stress_work_at(const R* g, const R& w, const Mat3T<T>& P) {
  Mat3T<T> Q;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k)
      Q.m[3 * c + k] = w * (P.m[3 * c] * g[3 * k] + P.m[3 * c + 1] * g[3 * k + 1] +
                            P.m[3 * c + 2] * g[3 * k + 2]);
  return Q;
}

/// fe += sum_q w_q P_q : grad N (overwrites nothing else): Q_q = w_q P_q Jinv_q^T, then the
/// transpose of the reference gradient.
template <class T, class R>
TUMBLER_HD inline void add_stress_work(const R* Jinv, const R* jxw, const Mat3T<T>* P, T* fe) {
  Mat3T<T> Q[kQuadPoints];
  for (int q = 0; q < kQuadPoints; ++q)
    Q[q] = stress_work_at(Jinv + 9 * q, jxw[q], P[q]);
  add_reference_gradient_work(Q, fe);
}

/// The deformation the law sees at each Gauss point, and the stress that does work on grad N.
///
/// Full integration: Fbar_q = F_q, and P_eff,q = P(F_q).
///
/// Mean dilatation (the finite-strain form of selective reduced integration of the volumetric
/// part, Nagtegaal-Parks-Rice 1974 / de Souza Neto et al. 1996, which keeps trilinear hexahedra
/// of nearly incompressible rubber from locking): the volume change is the cell's mean,
///   Jbar = (1/V0) sum_q w_q J_q,   Fbar_q = (Jbar / J_q)^(1/3) F_q,
/// and the internal force is the derivative of sum_q w_q W(Fbar_q). With a_q = (Jbar/J_q)^(1/3),
/// Pbar_q = P(Fbar_q) and s_q = (Pbar_q : Fbar_q) / 3, differentiating gives
///   P_eff,q = a_q Pbar_q - s_q F_q^-T + (S / (Jbar V0)) J_q F_q^-T,   S = sum_q w_q s_q,
/// so that fe_a = sum_q w_q P_eff,q . G_qa. Under homogeneous deformation P_eff = P(F).

/// J_q = det F_q at the Gauss points and the cell's mean volume change Jbar = (1/V0) sum_q w_q J_q.
/// Returns -1, or the first Gauss point where J_q is not positive.
template <class T, class R>
TUMBLER_HD inline int cell_volume_change(const Mat3T<T>* F, const R* jxw, T* J, T* Jbar) {
  T sum(0.0);
  R V0(0.0);
  for (int q = 0; q < kQuadPoints; ++q) {
    J[q] = determinant(F[q]);
    if (!(J[q] > 0.0))
      return q;
    sum += jxw[q] * J[q];
    V0 += jxw[q];
  }
  *Jbar = sum * (1.0 / V0);
  return -1;
}

/// Mean dilatation at one Gauss point, given the cell's Jbar and the law's volumetric factor
/// there: cof = cof F_q, Peff = a_q Pbar_q - (s_q / J_q) cof F_q (the cell's pressure term still to
/// add, add_dilatation_pressure); returns s_q = (Pbar_q : Fbar_q) / 3.
template <class T>
TUMBLER_HD inline T dilated_point_stress(const MaterialConstants& mat,
                                         const Mat3T<T>& F,
                                         const T& J,
                                         const T& Jbar,
                                         const VolumetricFactor<T>& volumetric,
                                         Mat3T<T>* cof,
                                         Mat3T<T>* Peff) {
  const T a = ratio_cube_root(Jbar / J);
  const Mat3T<T> Fbar = a * F;
  *cof = cofactor(F);  // J F^-T
  Mat3T<T> Pbar;
  first_piola_from(mat, Fbar, (a * a) * *cof, volumetric, &Pbar);  // cof(a F) = a^2 cof F
  const T s = double_contraction(Pbar, Fbar) * (1.0 / 3.0);
  const T s_over_J = s / J;
  for (int k = 0; k < 9; ++k)
    Peff->m[k] = a * Pbar.m[k] - s_over_J * cof->m[k];
  return s;
}

/// Peff_q += k_vol cof F_q with k_vol = S / (Jbar V0), S = sum_q w_q s_q: the cell's pressure.
template <class T>
TUMBLER_HD inline void add_dilatation_pressure(const T& k_vol,
                                               const Mat3T<T>& cof,
                                               Mat3T<T>* Peff) {
  for (int k = 0; k < 9; ++k)
    Peff->m[k] += k_vol * cof.m[k];
}

/// The stresses P_eff,q that do work on grad N at the Gauss points, from the deformation gradients
/// F_q and weights jxw_q of one cell. Returns -1, or the first Gauss point where a Jacobian is not
/// positive. Shared by the cell loop and the matrix-free operator.
template <class T, class R>
TUMBLER_HD inline int effective_stress(const MaterialConstants& mat,
                                       bool mean_dilatation,
                                       const Mat3T<T>* F,
                                       const R* jxw,
                                       Mat3T<T>* Peff) {
  if (!mean_dilatation) {
    for (int q = 0; q < kQuadPoints; ++q)
      if (!first_piola(mat, F[q], &Peff[q]))
        return q;
    return -1;
  }
  Mat3T<T> cof[kQuadPoints];
  T J[kQuadPoints], Jbar;
  const int bad = cell_volume_change(F, jxw, J, &Jbar);
  if (bad >= 0)
    return bad;
  R V0(0.0);
  for (int q = 0; q < kQuadPoints; ++q)
    V0 += jxw[q];
  // det Fbar_q = Jbar at every point: the law's J-dependent factor is taken once per cell.
  const VolumetricFactor<T> volumetric = volumetric_factor(mat, Jbar);
  T S(0.0);
  for (int q = 0; q < kQuadPoints; ++q)
    S += jxw[q] * dilated_point_stress(mat, F[q], J[q], Jbar, volumetric, &cof[q], &Peff[q]);
  const T k_vol = S / (Jbar * V0);
  for (int q = 0; q < kQuadPoints; ++q)
    add_dilatation_pressure(k_vol, cof[q], &Peff[q]);
  return -1;
}

/// Internal force of one cell fe = d/due sum_q w_q W(Fbar_q) (overwritten), for T = double,
/// Dual<double> (then fe.d is the tangent stiffness applied to ue.d), or Lanes with R = Lanes (a
/// group of cells, one in each lane). Returns -1, or the first Gauss point where a Jacobian is not
/// positive (for Lanes: in any of the lanes).
template <class T, class R>
TUMBLER_HD inline int cell_elastic_force(const MaterialConstants& mat,
                                         bool mean_dilatation,
                                         const R* Jinv,
                                         const R* jxw,
                                         const T* ue,
                                         T* fe) {
  Mat3T<T> F[kQuadPoints], P[kQuadPoints];
  deformation_gradients(Jinv, ue, F);
  const int bad = effective_stress(mat, mean_dilatation, F, jxw, P);
  if (bad >= 0)
    return bad;
  for (int i = 0; i < kCellDofs; ++i)
    fe[i] = T(0.0);
  add_stress_work(Jinv, jxw, P, fe);
  return -1;
}

/// Internal force, plus (beta > 0, ve given) the stiffness-proportional Rayleigh force
/// beta K(u) ve, K(u) ve evaluated exactly as the directional derivative of the cell force along
/// ve (one dual-number pass).
TUMBLER_HD inline int cell_damped_force(const MaterialConstants& mat,
                                        bool mean_dilatation,
                                        const double* Jinv,
                                        const double* jxw,
                                        const double* ue,
                                        const double* ve,
                                        double beta,
                                        double* fe) {
  if (ve == nullptr || beta <= 0.0)
    return cell_elastic_force(mat, mean_dilatation, Jinv, jxw, ue, fe);
  Dual<double> ud[kCellDofs], fd[kCellDofs];
  for (int i = 0; i < kCellDofs; ++i)
    ud[i] = Dual<double>(ue[i], ve[i]);
  const int bad = cell_elastic_force(mat, mean_dilatation, Jinv, jxw, ud, fd);
  for (int i = 0; i < kCellDofs; ++i)
    fe[i] = fd[i].v + beta * fd[i].d;
  return bad;
}

/// Element tangent stiffness Ke[24 * i + j] = d fe_i / d ue_j at the state ue (exact: one dual
/// pass per column), and the internal force fe. Returns -1 or the failing Gauss point.
TUMBLER_HD inline int cell_stiffness(const MaterialConstants& mat,
                                     bool mean_dilatation,
                                     const double* Jinv,
                                     const double* jxw,
                                     const double* ue,
                                     double* Ke,
                                     double* fe) {
  Dual<double> ud[kCellDofs], fd[kCellDofs];
  for (int j = 0; j < kCellDofs; ++j) {
    for (int i = 0; i < kCellDofs; ++i)
      ud[i] = Dual<double>(ue[i], i == j ? 1.0 : 0.0);
    const int bad = cell_elastic_force(mat, mean_dilatation, Jinv, jxw, ud, fd);
    if (bad >= 0)
      return bad;
    for (int i = 0; i < kCellDofs; ++i)
      Ke[kCellDofs * i + j] = fd[i].d;
  }
  for (int i = 0; i < kCellDofs; ++i)
    fe[i] = fd[i].v;
  return -1;
}

/// The deformation gradients the law sees (Fbar) at the Gauss points and the smallest Gauss-point
/// volume ratio J_q = det F_q (before the mean dilatation); false if a J <= 0.
TUMBLER_HD inline bool cell_deformation(bool mean_dilatation,
                                        const double* Jinv,
                                        const double* jxw,
                                        const double* ue,
                                        Mat3* Fbar,
                                        double* smallest_J) {
  double J[kQuadPoints], Jbar;
  deformation_gradients(Jinv, ue, Fbar);
  if (cell_volume_change(Fbar, jxw, J, &Jbar) >= 0)
    return false;
  *smallest_J = J[0];
  for (int q = 1; q < kQuadPoints; ++q)
    *smallest_J = std::min(*smallest_J, J[q]);
  if (mean_dilatation)
    for (int q = 0; q < kQuadPoints; ++q)
      Fbar[q] = ratio_cube_root(Jbar / J[q]) * Fbar[q];
  return true;
}

/// Cell averages of the Cauchy von Mises stress, the pressure -tr(sigma)/3, the strain energy
/// density W (per reference volume), the cell's strain energy, and its smallest Gauss-point volume
/// ratio det F (how near the cell is to inverting). false when det F <= 0.
struct CellStress {
  double von_mises, pressure, energy_density, energy, smallest_volume_ratio;
};
TUMBLER_HD inline bool cell_stress(const MaterialConstants& mat,
                                   bool mean_dilatation,
                                   const double* Jinv,
                                   const double* jxw,
                                   const double* ue,
                                   CellStress* out) {
  Mat3 Fbar[kQuadPoints];
  double smallest_J;
  if (!cell_deformation(mean_dilatation, Jinv, jxw, ue, Fbar, &smallest_J))
    return false;
  double vm = 0, p = 0, e = 0, vol = 0;
  for (int q = 0; q < kQuadPoints; ++q) {
    Mat3 P;
    double W;
    if (!first_piola(mat, Fbar[q], &P) || !strain_energy(mat, Fbar[q], &W))
      return false;
    const Mat3 sigma = cauchy_stress(P, Fbar[q]);
    vm += jxw[q] * von_mises(sigma);
    p -= jxw[q] * trace(sigma) / 3.0;
    e += jxw[q] * W;
    vol += jxw[q];
  }
  *out = CellStress{vm / vol, p / vol, e / vol, e, smallest_J};
  return true;
}

}  // namespace tumbler::structure::detail
