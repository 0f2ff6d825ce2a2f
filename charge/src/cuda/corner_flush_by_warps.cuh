#pragma once
/// @file corner_flush_by_warps.cuh
/// Internal: the CUDA backend's flush of the wall corners' impulses onto their vertices, a warp
/// per vertex.
///
/// A thread per vertex walks its corners one dependent load after another (the corner's index,
/// then its impulse), and a wall list holds every triangle within reach plus the skin, so a
/// vertex has tens of corners, some far more: on the full-length mill's liner (about 2e5 balls)
/// that pass took 281 us a step at 7% of the warps active, a quarter of the coupled step's GPU
/// time. Here the 32 lanes of a warp stride over one vertex's corners and the partial sums meet
/// in a butterfly: a fixed order, so the flush is the same on every run (the CPU's sum, in entry
/// order, to round-off).

#include "solver_core.h"
#include "tumbler/execution/cuda_execution.cuh"

namespace tumbler::charge::detail {

__global__ void flush_corners_by_warps(
    int vertices, const int* start, const int* items, Vec3* impulse, Vec3* j) {
  const int v = int((blockIdx.x * blockDim.x + threadIdx.x) >> 5);
  const int lane = int(threadIdx.x & 31u);
  if (v >= vertices)
    return;  // the whole warp: v is the same on its 32 lanes
  Vec3 sum{0, 0, 0};
  for (int k = start[v] + lane; k < start[v + 1]; k += 32) {
    const int corner = items[k];
    sum += impulse[corner];
    impulse[corner] = Vec3{0, 0, 0};
  }
  for (int m = 16; m > 0; m >>= 1) {
    sum.x += __shfl_xor_sync(0xffffffffu, sum.x, m);
    sum.y += __shfl_xor_sync(0xffffffffu, sum.y, m);
    sum.z += __shfl_xor_sync(0xffffffffu, sum.z, m);
  }
  if (lane == 0)
    j[v] += sum;
}

template <>
struct CornerFlush<execution::CudaExecution> {
  static void run(int vertices, const int* start, const int* items, Vec3* impulse, Vec3* j) {
    if (vertices <= 0)
      return;
    constexpr int block = 128;  // four vertices a block
    const long long threads = 32LL * vertices;
    flush_corners_by_warps<<<int((threads + block - 1) / block), block>>>(vertices, start, items,
                                                                          impulse, j);
    TUMBLER_CUDA_CHECK(cudaGetLastError());
  }
};

}  // namespace tumbler::charge::detail
