#pragma once
/// @file sph_kernel.h
/// The SPH smoothing kernel: the Wendland C2 function in three dimensions (DualSPHysics calls it
/// the quintic Wendland kernel). Free of pairing instability, compact support 2h.

#include "tumbler/charge/vec3.h"

namespace tumbler::charge {

/// W(r, h) = alpha (1 - q/2)^4 (2q + 1), q = r/h <= 2, alpha = 21 / (16 pi h^3); its integral over
/// space is 1 (test_sph_laws). For h = 1.5 dp a particle has about 113 neighbours within 2h.
struct WendlandKernel {
  real h;         ///< smoothing length [m]
  real alpha;     ///< 21 / (16 pi h^3)
  real support2;  ///< (2h)^2

  static WendlandKernel with_smoothing_length(double h) {
    const double pi = 3.14159265358979323846;
    return WendlandKernel{real(h), real(21.0 / (16.0 * pi * h * h * h)), real(4 * h * h)};
  }

  /// W at squared distance r2 (0 at and beyond 2h).
  TUMBLER_HD_INLINE real value(real r2) const {
    if (r2 >= support2)
      return 0;
    const real q = std::sqrt(r2) / h, s = 1 - real(0.5) * q;
    return alpha * s * s * s * s * (2 * q + 1);
  }

  /// F such that grad_i W(r_i - r_j) = F r_ij with r_ij = r_i - r_j: F = (dW/dr) / r
  /// = -5 alpha (1 - q/2)^3 / h^2 (<= 0; no division by r, so it is finite at r = 0).
  TUMBLER_HD_INLINE real gradient_factor(real r2) const {
    if (r2 >= support2)
      return 0;
    const real q = std::sqrt(r2) / h, s = 1 - real(0.5) * q;
    return real(-5) * alpha * s * s * s / (h * h);
  }
};

}  // namespace tumbler::charge
