#pragma once
/// @file host_device.h
/// The host-device markers that let one function serve every execution policy: compiled by nvcc
/// a function or lambda so marked runs on the host and on the GPU, compiled by the host compiler
/// it is a plain (always inlined) function. Every per-particle, per-pair, per-cell and per-node
/// law is written once with them (docs/physics_charge.md).

#if defined(__CUDACC__)
#define TUMBLER_HD __host__ __device__
#define TUMBLER_HD_INLINE __host__ __device__ __forceinline__
#define TUMBLER_LAMBDA __host__ __device__
#else
#define TUMBLER_HD
#define TUMBLER_HD_INLINE inline __attribute__((always_inline))
#define TUMBLER_LAMBDA
#endif
