#pragma once
/// @file config.h
/// Build-wide definitions of the charge library: the host-device marker that lets
/// one physics function serve both backends, and the floating-point type.

#if defined(__CUDACC__)
/// Marks a function callable from host and device code. Every per-particle,
/// per-pair and per-wall law is written once with this marker; the CPU backend
/// and the CUDA backend both call it (DESIGN.md, "One physics, two backends").
#define TUMBLER_HD __host__ __device__
#define TUMBLER_HD_INLINE __host__ __device__ __forceinline__
#else
#define TUMBLER_HD
#define TUMBLER_HD_INLINE inline __attribute__((always_inline))
#endif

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
