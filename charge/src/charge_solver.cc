/// @file charge_solver.cc
/// Backend selection.

#include "tumbler/charge/charge_solver.h"

#include <stdexcept>

namespace tumbler::charge {
namespace detail {
std::unique_ptr<ChargeSolver> make_cpu_charge_solver(const ChargeSetup& setup);
#if defined(TUMBLER_HAVE_CUDA)
std::unique_ptr<ChargeSolver> make_cuda_charge_solver(const ChargeSetup& setup);
bool cuda_device_present();
std::string cuda_device_description();
void cuda_profiler_capture(bool on);
#endif
}  // namespace detail

bool cuda_device_available() {
#if defined(TUMBLER_HAVE_CUDA)
  return detail::cuda_device_present();
#else
  return false;
#endif
}

std::string cuda_device_name() {
#if defined(TUMBLER_HAVE_CUDA)
  return detail::cuda_device_present() ? detail::cuda_device_description() : std::string();
#else
  return {};
#endif
}

void set_cuda_profiler_capture(bool on) {
#if defined(TUMBLER_HAVE_CUDA)
  if (detail::cuda_device_present())
    detail::cuda_profiler_capture(on);
#else
  (void)on;
#endif
}

std::unique_ptr<ChargeSolver> make_charge_solver(const ChargeSetup& setup, Backend backend) {
  if (backend == Backend::cpu)
    return detail::make_cpu_charge_solver(setup);
#if defined(TUMBLER_HAVE_CUDA)
  if (!detail::cuda_device_present())
    throw std::runtime_error("the CUDA backend was asked for, but no CUDA device is present");
  return detail::make_cuda_charge_solver(setup);
#else
  throw std::runtime_error("the CUDA backend was asked for, but Tumbler was built without CUDA");
#endif
}

}  // namespace tumbler::charge
