/// @file surface_link_cuda.cu
/// The surface link on one CUDA device: a thread per surface vertex.

#include "../surface_link_core.h"
#include "tumbler/execution/cuda_execution.cuh"

namespace tumbler::coupling::exchange {

std::unique_ptr<SurfaceLink> make_cuda_surface_link(int vertex_count) {
  return std::make_unique<SurfaceLinkCore<execution::CudaExecution>>(vertex_count);
}

}  // namespace tumbler::coupling::exchange
