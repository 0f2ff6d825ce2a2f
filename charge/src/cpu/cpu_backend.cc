/// @file cpu_backend.cc
/// The CPU backend: the solver core over OpenMP loops.

#include "solver_core.h"
#include "tumbler/execution/cpu_execution.h"

namespace tumbler::charge::detail {

std::unique_ptr<ChargeSolver> make_cpu_charge_solver(const ChargeSetup& setup) {
  return std::make_unique<SolverCore<execution::CpuExecution>>(setup);
}

}  // namespace tumbler::charge::detail
