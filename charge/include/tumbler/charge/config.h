#pragma once
/// @file config.h
/// Build-wide definitions of the charge library: the floating-point type (and, from the
/// execution policies, the host-device marker that lets one physics function serve both backends).

#include "tumbler/execution/host_device.h"

namespace tumbler::charge {

#if defined(TUMBLER_PRECISION_SINGLE)
/// Floating-point type of particle state and contact laws (build option TUMBLER_PRECISION).
using real = float;
inline constexpr const char* precision_name = "single";
#else
using real = double;
inline constexpr const char* precision_name = "double";
#endif

}  // namespace tumbler::charge
