/// @file cpu_sph_backend.cc
/// The CPU backend of the SPH fluid: its time loop over OpenMP loops.

#include "sph_core.h"
#include "tumbler/execution/cpu_execution.h"

namespace tumbler::charge::detail {

std::unique_ptr<SphFluid> make_cpu_sph_fluid(const SphFluidSetup& setup,
                                             const SphTimeStep& step,
                                             std::vector<SphWallBinding> walls) {
  return std::make_unique<SphCore<execution::CpuExecution>>(setup, step, std::move(walls));
}

}  // namespace tumbler::charge::detail
