/// @file explicit_liner_cuda.cu
/// The explicit liner's CUDA backend: the core over kernel launches, a thread per Gauss point in
/// the cells' force pass (cell_forces_by_gauss_points.cuh), a thread per DoF or node elsewhere.

#include "../explicit_liner_core.h"
#include "cell_forces_by_gauss_points.cuh"
#include "tumbler/execution/cuda_execution.cuh"

namespace tumbler::structure {

std::unique_ptr<ExplicitLiner::Core> make_cuda_explicit_core(const ExplicitLinerSetup& setup) {
  return std::make_unique<ExplicitLinerCore<execution::CudaExecution, double>>(setup);
}

bool explicit_liner_cuda_device_present() {
  return execution::cuda_device_present();
}

}  // namespace tumbler::structure
