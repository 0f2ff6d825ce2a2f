/// @file explicit_liner_cpu.cc
/// The explicit liner's CPU backend: the core over OpenMP, the cells in SIMD lanes.

#include "../explicit_liner_core.h"
#include "tumbler/execution/cpu_execution.h"

namespace tumbler::structure {

std::unique_ptr<ExplicitLiner::Core> make_cpu_explicit_core(const ExplicitLinerSetup& setup) {
  return std::make_unique<ExplicitLinerCore<execution::CpuExecution, detail::Lanes>>(setup);
}

}  // namespace tumbler::structure
