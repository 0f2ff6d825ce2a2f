#pragma once
/// @file sums.h
/// K sums taken in one pass over the items (Exec::sums_of): a value type with a host-device +.

#include "tumbler/execution/host_device.h"

namespace tumbler::execution {

template <int K>
struct Sums {
  double v[K];

  TUMBLER_HD_INLINE Sums operator+(const Sums& o) const {
    Sums s;
    for (int k = 0; k < K; ++k)
      s.v[k] = v[k] + o.v[k];
    return s;
  }
  static TUMBLER_HD_INLINE Sums zero() {
    Sums s;
    for (int k = 0; k < K; ++k)
      s.v[k] = 0.0;
    return s;
  }
};

}  // namespace tumbler::execution
