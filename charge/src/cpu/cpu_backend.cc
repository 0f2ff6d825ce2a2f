/// @file cpu_backend.cc
/// The CPU backend: the solver core over OpenMP loops.

#include "cpu/cpu_execution.h"
#include "solver_core.h"

namespace tumbler::charge::detail {

std::unique_ptr<ChargeSolver> make_cpu_charge_solver(const ChargeSetup& setup) {
  return std::make_unique<SolverCore<CpuExecution>>(setup);
}

}  // namespace tumbler::charge::detail
