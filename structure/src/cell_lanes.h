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

namespace tumbler::structure::detail {

#if defined(__AVX512F__)
constexpr int kLanes = 8;
#else
constexpr int kLanes = 4;
#endif

struct Lanes {
  typedef double Vector __attribute__((vector_size(kLanes * sizeof(double))));
  Vector v;

  Lanes() = default;  ///< uninitialized, as a double would be; `Lanes{}` is zero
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

inline Lanes operator-(const Lanes& a) { return Lanes(-a.v); }
inline Lanes operator+(const Lanes& a, const Lanes& b) { return Lanes(a.v + b.v); }
inline Lanes operator-(const Lanes& a, const Lanes& b) { return Lanes(a.v - b.v); }
inline Lanes operator*(const Lanes& a, const Lanes& b) { return Lanes(a.v * b.v); }
inline Lanes operator/(const Lanes& a, const Lanes& b) { return Lanes(a.v / b.v); }

/// A comparison holds for a group of cells when it holds in every lane: the laws' guards
/// (`if (!(J > 0)) reject`) then reject the group when any of its cells fails, and the caller
/// evaluates that group's cells one by one to say which (NaN fails, as in the scalar code).
inline bool operator>(const Lanes& a, double b) {
  for (int l = 0; l < kLanes; ++l)
    if (!(a.v[l] > b))
      return false;
  return true;
}

/// The laws' transcendental functions lane by lane (one pow or log per cell; the cube root of
/// the volume ratio is ratio_cube_root in hex_cell_kernel.h).
inline Lanes pow(const Lanes& x, double e) {
  Lanes r;
  for (int l = 0; l < kLanes; ++l)
    r.v[l] = std::pow(x.v[l], e);
  return r;
}
inline Lanes log(const Lanes& x) {
  Lanes r;
  for (int l = 0; l < kLanes; ++l)
    r.v[l] = std::log(x.v[l]);
  return r;
}

}  // namespace tumbler::structure::detail
