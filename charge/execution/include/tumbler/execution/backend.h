#pragma once
/// @file backend.h
/// Which execution policy a solver runs on: the charge and the explicit liner choose alike.

namespace tumbler::execution {

enum class Backend {
  cpu,  ///< OpenMP on the host (cpu_execution.h)
  cuda  ///< one CUDA device (cuda_execution.cuh)
};

}  // namespace tumbler::execution
