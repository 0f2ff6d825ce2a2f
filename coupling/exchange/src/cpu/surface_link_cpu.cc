/// @file surface_link_cpu.cc
/// The surface link on the host (OpenMP), and the choice of backend.

#include <stdexcept>

#include "../surface_link_core.h"
#include "tumbler/execution/cpu_execution.h"

namespace tumbler::coupling::exchange {

#if defined(TUMBLER_HAVE_CUDA)
std::unique_ptr<SurfaceLink> make_cuda_surface_link(int vertex_count);
#endif

std::unique_ptr<SurfaceLink> make_surface_link(execution::Backend backend, int vertex_count) {
  if (backend == execution::Backend::cpu)
    return std::make_unique<SurfaceLinkCore<execution::CpuExecution>>(vertex_count);
#if defined(TUMBLER_HAVE_CUDA)
  return make_cuda_surface_link(vertex_count);
#else
  throw std::invalid_argument("surface link: this build has no CUDA backend");
#endif
}

}  // namespace tumbler::coupling::exchange
