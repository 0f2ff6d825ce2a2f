#pragma once
/// @file volume_power.h
/// J^e, the power of the volume change that the Blatz-Ko law takes once per cell (e = -2 beta - 1
/// with beta = nu / (1 - 2 nu): about -13.5 for MAT_007's nu = 0.463).
///
/// In rubber J stays within a few per cent of 1, where J^e = exp(e ln J) is cheap to evaluate
/// with no branch and no table: ln J from the atanh series, exp by Cody-Waite reduction and a
/// Taylor polynomial, the power of two by building its exponent bits. That is one division and
/// about 60 flops, all of which run in SIMD lanes; std::pow, called lane by lane, was as costly
/// as the rest of a cell's force together (perf, the coupled slice). The same code serves double
/// and the lanes (cell_lanes.h), so a cell's stress does not depend on its group. Outside
/// |J - 1| < 1/4 (or for |e| >= 2000, nu above 0.49975) std::pow is taken.
///
/// Accuracy: within (4 + 2 |e ln J|) ulp of std::pow (CellKernelMath.VolumePowerIsStdPowToRoundOff
/// sweeps it): 3e-15 relative for MAT_007's exponent over |J - 1| < 1/4. The error of the
/// exponent's product e ln J carries into the power like that; std::pow carries extra bits.

#include <cmath>
#include <cstdint>
#include <cstring>

#include "tumbler/execution/host_device.h"

namespace tumbler::structure::detail {

/// 2^k for an integral k in [-1022, 1023], from its exponent bits.
TUMBLER_HD inline double two_to_the(double k) {
  const std::uint64_t bits = std::uint64_t(std::int64_t(k) + 1023) << 52;
  double p;
  std::memcpy(&p, &bits, sizeof p);
  return p;
}

/// Where the branch-free form below is used (|x - 1| < 1/4, |e| < 2000: |e ln x| < 576, so
/// 2^k stays a normal number).
TUMBLER_HD inline bool volume_power_near_one(double x, double e) {
  return std::abs(x - 1.0) < 0.25 && std::abs(e) < 2000.0;
}

/// x^e for x and e where volume_power_near_one holds, written once for double and the lanes.
template <class T>
TUMBLER_HD inline T power_near_one(const T& x, double e) {
  // ln x = 2 atanh(s) = 2 s sum_k s^(2k) / (2k + 1), s = (x - 1) / (x + 1): |s| <= 1/7, so the
  // first term left out, s^20 / 21, is below 2^-60 of the first. x - 1 is exact (Sterbenz).
  static constexpr double kOdd[10] = {1.0,        1.0 / 3.0,  1.0 / 5.0,  1.0 / 7.0,  1.0 / 9.0,
                                      1.0 / 11.0, 1.0 / 13.0, 1.0 / 15.0, 1.0 / 17.0, 1.0 / 19.0};
  const T s = (x - 1.0) / (x + 1.0);
  const T z = s * s;
  T series = kOdd[9];
  for (int k = 8; k >= 0; --k)
    series = kOdd[k] + z * series;
  const T y = e * (2.0 * (s * series));  // e ln x

  // exp y = 2^k exp r: k the integer nearest y / ln 2 (adding and taking away 1.5 2^52 rounds to
  // an integer; contraction is off in every build), r = y - k ln 2 with ln 2 in two parts so that
  // k ln2_hi is exact (Cody-Waite). |r| <= ln2 / 2: 14 Taylor terms reach 4e-18.
  constexpr double kInvLn2 = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 significant bits
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kRoundShift = 6755399441055744.0;  // 1.5 * 2^52
  static constexpr double kInvFactorial[14] = {1.0,
                                               1.0,
                                               1.0 / 2.0,
                                               1.0 / 6.0,
                                               1.0 / 24.0,
                                               1.0 / 120.0,
                                               1.0 / 720.0,
                                               1.0 / 5040.0,
                                               1.0 / 40320.0,
                                               1.0 / 362880.0,
                                               1.0 / 3628800.0,
                                               1.0 / 39916800.0,
                                               1.0 / 479001600.0,
                                               1.0 / 6227020800.0};
  const T k = (y * kInvLn2 + kRoundShift) - kRoundShift;
  const T r = (y - k * kLn2Hi) - k * kLn2Lo;
  T p = kInvFactorial[13];
  for (int n = 12; n >= 0; --n)
    p = kInvFactorial[n] + r * p;
  return p * two_to_the(k);
}

}  // namespace tumbler::structure::detail

namespace tumbler::structure {

/// x^e for the laws' volume-change powers (x = J > 0): the branch-free form near 1, else
/// std::pow. The lanes (cell_lanes.h) and dual numbers (dual_number.h) overload it.
TUMBLER_HD inline double volume_power(double x, double e) {
  return detail::volume_power_near_one(x, e) ? detail::power_near_one(x, e) : std::pow(x, e);
}

}  // namespace tumbler::structure
