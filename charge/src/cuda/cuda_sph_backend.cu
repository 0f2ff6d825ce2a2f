/// @file cuda_sph_backend.cu
/// The CUDA backend of the SPH fluid: its time loop over kernel launches.

#include "sph_core.h"
#include "tumbler/execution/cuda_execution.cuh"

namespace tumbler::charge::detail {

std::unique_ptr<SphFluid> make_cuda_sph_fluid(const SphFluidSetup& setup,
                                              const SphTimeStep& step,
                                              std::vector<SphWallBinding> walls) {
  return std::make_unique<SphCore<execution::CudaExecution>>(setup, step, std::move(walls));
}

}  // namespace tumbler::charge::detail
