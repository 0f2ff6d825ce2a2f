/// @file cuda_backend.cu
/// The CUDA backend: the solver core over kernel launches (the wall corners' flush a warp per
/// vertex: corner_flush_by_warps.cuh).

#include <cuda_profiler_api.h>

#include "corner_flush_by_warps.cuh"
#include "solver_core.h"
#include "tumbler/execution/cuda_execution.cuh"

namespace tumbler::charge::detail {

std::unique_ptr<ChargeSolver> make_cuda_charge_solver(const ChargeSetup& setup) {
  return std::make_unique<SolverCore<execution::CudaExecution>>(setup);
}

bool cuda_device_present() {
  return execution::cuda_device_present();
}

std::string cuda_device_description() {
  cudaDeviceProp prop{};
  TUMBLER_CUDA_CHECK(cudaGetDeviceProperties(&prop, 0));
  return prop.name;
}

void cuda_profiler_capture(bool on) {
  TUMBLER_CUDA_CHECK(on ? cudaProfilerStart() : cudaProfilerStop());
}

}  // namespace tumbler::charge::detail
