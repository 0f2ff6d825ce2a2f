#pragma once
/// @file cell_forces_by_gauss_points.cuh
/// Internal: the CUDA backend's cell force pass, eight threads a cell, one per Gauss point.
///
/// A thread per cell holds a cell's eight deformation gradients and stresses at once (255
/// registers and spills, two blocks of 128 threads an SM): the pass was bound by latency at an
/// eighth of the SM's warps. Here thread q of a cell takes Gauss point q: its reference gradient
/// (reference_gradient_at_gauss_point), F_q, the law and Q_q = w_q P_q Jinv_q^T; the cell's sums
/// over its points (the mean dilatation's Jbar and S) are warp shuffles among its eight threads;
/// then thread a gathers node a's forces from the eight Q_q in shared memory
/// (reference_gradient_work_at_node). The laws are the ones hex_cell_kernel.h gives every
/// backend; only the cell's two sums over its points are in another order (a butterfly), so the
/// device's forces are the CPU's to round-off, and the same on every run.

#include <cstdint>

#include "../explicit_liner_core.h"
#include "tumbler/execution/cuda_execution.cuh"

namespace tumbler::structure::explicit_detail {

using detail::add_dilatation_pressure;
using detail::deformation_gradient_at;
using detail::dilated_point_stress;
using detail::reference_gradient_at_gauss_point;
using detail::reference_gradient_work_at_node;
using detail::stress_work_at;

constexpr int kPointCellsPerBlock = 16;  ///< 128 threads
constexpr unsigned kFullWarp = 0xffffffffu;

__device__ inline double shuffle_xor(double x, int lane_mask) {
  return __shfl_xor_sync(kFullWarp, x, lane_mask);
}
__device__ inline Dual<double> shuffle_xor(const Dual<double>& x, int lane_mask) {
  return Dual<double>(shuffle_xor(x.v, lane_mask), shuffle_xor(x.d, lane_mask));
}
/// The sum over a cell's eight threads (lanes 8c .. 8c + 7 of the warp), the same on all eight.
template <class T>
__device__ inline T sum_over_cell_points(T x) {
  for (int m = 1; m < 8; m <<= 1)
    x += shuffle_xor(x, m);
  return x;
}

/// A DoF's force: f, or with the Rayleigh pass f + beta K v (cell_damped_force's sum).
__device__ inline double damped_force(double f, double) {
  return f;
}
__device__ inline double damped_force(const Dual<double>& f, double beta) {
  return f.v + beta * f.d;
}
/// A node's displacement component x in T, with the Rayleigh pass's direction (its velocity).
template <class T>
__device__ inline T nodal_value(double x, double direction);
template <>
__device__ inline double nodal_value<double>(double x, double) {
  return x;
}
template <>
__device__ inline Dual<double> nodal_value<Dual<double>>(double x, double direction) {
  return Dual<double>(x, direction);
}

/// The forces of cells (a group is a cell: V = double) into force (kCellDofs per cell) and their
/// verdicts into cell_bad: cell_elastic_force (T = double), or cell_damped_force's dual pass
/// (T = Dual<double>), a thread per Gauss point. Every thread of a warp runs to the end (the
/// shuffles need all of them): a thread past the last cell, or of an inverted cell, computes on
/// zeros or on its state but writes no force.
template <class T>
__global__ void __launch_bounds__(8 * kPointCellsPerBlock)
    cell_forces_by_gauss_points(CellView<double> c,
                                int cells,
                                const double* __restrict__ u,
                                const double* __restrict__ v,
                                double beta,
                                double* __restrict__ force,
                                int* __restrict__ cell_bad) {
  // Raw storage in doubles (T is double or a pair of them): a __shared__ array of a type with a
  // constructor cannot be declared.
  constexpr int kDoublesPerT = int(sizeof(T) / sizeof(double));
  __shared__ double shared[kPointCellsPerBlock * (kCellDofs + kQuadPoints * 9) * kDoublesPerT];
  const int slot = threadIdx.x >> 3, q = threadIdx.x & 7;
  const int g = blockIdx.x * kPointCellsPerBlock + slot;
  const bool real = g < cells;
  T* ue = reinterpret_cast<T*>(shared) + slot * kCellDofs;
  Mat3T<T>* Q =
      reinterpret_cast<Mat3T<T>*>(reinterpret_cast<T*>(shared) + kPointCellsPerBlock * kCellDofs) +
      slot * kQuadPoints;

  // Node q's displacements (and velocities for the Rayleigh pass); point q's geometry.
  double g_q[9], w_q = 0.0;
  for (int i = 0; i < 3; ++i) {
    const std::uint32_t dof = real ? c.dofs[std::size_t(g) * kCellDofs + 3 * q + i] : 0u;
    ue[3 * q + i] = real ? nodal_value<T>(u[dof], beta > 0.0 ? v[dof] : 0.0) : T(0.0);
  }
  for (int i = 0; i < 9; ++i)
    g_q[i] = real ? c.inverse_jacobians[std::size_t(g) * kInverseJacobianPerCell + 9 * q + i]
                  : (i % 4 == 0 ? 1.0 : 0.0);
  if (real)
    w_q = c.jxw[std::size_t(g) * kQuadPoints + q];
  const MaterialConstants& mat = c.materials[real ? c.material[g] : 0];
  __syncwarp();

  const Mat3T<T> F = deformation_gradient_at(reference_gradient_at_gauss_point(ue, q), g_q);
  Mat3T<T> P;
  bool inverted;
  if (c.mean_dilatation) {
    const T J = determinant(F);
    inverted = !(J > 0.0);
    const T sum = sum_over_cell_points(T(w_q) * J);
    const double V0 = sum_over_cell_points(w_q);
    const T Jbar = sum * (1.0 / V0);
    Mat3T<T> cof;
    const T s = dilated_point_stress(mat, F, J, Jbar, volumetric_factor(mat, Jbar), &cof, &P);
    const T S = sum_over_cell_points(T(w_q) * s);
    add_dilatation_pressure(S / (Jbar * V0), cof, &P);
  } else {
    P = zero<T>();
    inverted = !first_piola(mat, F, &P);
  }
  // The cell's verdict: its first inverted Gauss point, or -1.
  const unsigned bad_points = (__ballot_sync(kFullWarp, inverted) >> (threadIdx.x & 24u)) & 0xffu;
  const int verdict = bad_points ? __ffs(int(bad_points)) - 1 : -1;
  Q[q] = stress_work_at(g_q, w_q, P);
  __syncwarp();

  if (!real)
    return;
  if (q == 0)
    cell_bad[c.cells[g]] = verdict;
  if (verdict >= 0)
    return;
  // Thread q gathers node q's forces.
  for (int i = 0; i < 3; ++i)
    force[std::size_t(g) * kCellDofs + 3 * q + i] =
        damped_force(reference_gradient_work_at_node(Q, q, i), beta);
}

/// The CUDA backend's pass: the kernel above, in double, or in dual numbers for beta K v.
template <>
struct CellForcePass<execution::CudaExecution, double> {
  static void run(const CellView<double>& c,
                  int groups,
                  const double* u,
                  const double* v,
                  double beta,
                  double* force,
                  int* cell_bad) {
    if (groups <= 0)
      return;
    const int blocks = (groups + kPointCellsPerBlock - 1) / kPointCellsPerBlock;
    if (beta > 0.0)
      cell_forces_by_gauss_points<Dual<double>>
          <<<blocks, 8 * kPointCellsPerBlock>>>(c, groups, u, v, beta, force, cell_bad);
    else
      cell_forces_by_gauss_points<double>
          <<<blocks, 8 * kPointCellsPerBlock>>>(c, groups, u, v, beta, force, cell_bad);
    TUMBLER_CUDA_CHECK(cudaGetLastError());
  }
};

}  // namespace tumbler::structure::explicit_detail
