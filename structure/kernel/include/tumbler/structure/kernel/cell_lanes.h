#pragma once
/// @file cell_lanes.h
/// Internal: a scalar type that holds one value for each of kLanes cells, so that the cell laws
/// (templates on the scalar type, like the dual pass) run on kLanes cells at once in the SIMD
/// registers. Each lane does the same IEEE operations in the same order as the scalar code, so a
/// cell's force does not depend on which lane or group it was computed in.
///
/// It is GCC's (and Clang's) vector extension, which every x86-64 compiler target lowers to its
/// widest registers: two SSE2 registers per value in a portable build, one AVX-512 register with
/// -march=native where the machine has it.

#include <cmath>

#include "tumbler/structure/kernel/volume_power.h"

namespace tumbler::structure::detail {

#if defined(__AVX512F__)
constexpr int kLanes = 8;
#else
constexpr int kLanes = 4;
#endif

// The CPU's way to run the laws: a CUDA thread takes one cell, with T = double.
#if !defined(__CUDACC__)
struct Lanes {
  typedef double Vector __attribute__((vector_size(kLanes * sizeof(double))));
  Vector v;

  Lanes() = default;                    ///< uninitialized, as a double would be; `Lanes{}` is zero
  Lanes(double s) : v(Vector{} + s) {}  // NOLINT: implicit, a coefficient fills every lane
  explicit Lanes(const Vector& x) : v(x) {}

  double operator[](int lane) const { return v[lane]; }
  void set(int lane, double x) { v[lane] = x; }

  Lanes& operator+=(const Lanes& b) {
    v += b.v;
    return *this;
  }
  Lanes& operator-=(const Lanes& b) {
    v -= b.v;
    return *this;
  }
  Lanes& operator*=(const Lanes& b) {
    v *= b.v;
    return *this;
  }
};

inline Lanes operator-(const Lanes& a) {
  return Lanes(-a.v);
}
inline Lanes operator+(const Lanes& a, const Lanes& b) {
  return Lanes(a.v + b.v);
}
inline Lanes operator-(const Lanes& a, const Lanes& b) {
  return Lanes(a.v - b.v);
}
inline Lanes operator*(const Lanes& a, const Lanes& b) {
  return Lanes(a.v * b.v);
}
inline Lanes operator/(const Lanes& a, const Lanes& b) {
  return Lanes(a.v / b.v);
}

/// A comparison holds for a group of cells when it holds in every lane: the laws' guards
/// (`if (!(J > 0)) reject`) then reject the group when any of its cells fails, and the caller
/// evaluates that group's cells one by one to say which (NaN fails, as in the scalar code).
inline bool operator>(const Lanes& a, double b) {
  for (int l = 0; l < kLanes; ++l)
    if (!(a.v[l] > b))
      return false;
  return true;
}

/// 2^k lane by lane for integral k in [-1022, 1023], from the exponent bits (volume_power.h).
inline Lanes two_to_the(const Lanes& k) {
  typedef long long Integers __attribute__((vector_size(kLanes * sizeof(long long))));
  const Integers bits = (__builtin_convertvector(k.v, Integers) + 1023) << 52;
  return Lanes((Lanes::Vector)bits);  // a cast between vectors of one size keeps the bits
}

/// J^e for a group of cells: the branch-free form of volume_power.h in every lane, and std::pow
/// in the lanes (if any) where J is not near 1.
inline Lanes volume_power(const Lanes& x, double e) {
  Lanes p = power_near_one(x, e);
  for (int l = 0; l < kLanes; ++l)
    if (!volume_power_near_one(x.v[l], e))
      p.v[l] = std::pow(x.v[l], e);
  return p;
}

/// The neo-Hookean law's log, lane by lane (one per cell).
inline Lanes log(const Lanes& x) {
  Lanes r;
  for (int l = 0; l < kLanes; ++l)
    r.v[l] = std::log(x.v[l]);
  return r;
}

#endif  // !__CUDACC__

}  // namespace tumbler::structure::detail
