#pragma once
/// @file dual_number.h
/// Forward-mode dual numbers x = v + d eps with eps^2 = 0.
///
/// Evaluating a function on duals carries its exact directional derivative along with its
/// value: f(v + d eps) = f(v) + f'(v) d eps. The material laws are templates on the scalar type,
/// so running `first_piola` once on a tensor of duals F + H eps gives P(F) and the consistent
/// tangent applied to H, A(F) : H, to round-off, with no finite-difference step to choose and no
/// second, hand-written tangent to keep in step with the stress.

#include <cmath>

#include "tumbler/structure/kernel/volume_power.h"
#include "tumbler/structure/mat3.h"

namespace tumbler::structure {

/// A dual number: value `v` and derivative part `d`. A value converts implicitly to a constant
/// (d = 0), so the laws can mix duals with plain coefficients.
template <class T>
struct Dual {
  T v, d;

  /// Uninitialized, as a plain double would be; `Dual{}` is zero.
  Dual() = default;
  TUMBLER_HD_INLINE constexpr Dual(T value, T derivative = T{0})  // NOLINT: implicit
      : v(value), d(derivative) {}

  TUMBLER_HD_INLINE Dual& operator+=(const Dual& b) {
    v += b.v;
    d += b.d;
    return *this;
  }
  TUMBLER_HD_INLINE Dual& operator-=(const Dual& b) {
    v -= b.v;
    d -= b.d;
    return *this;
  }
  TUMBLER_HD_INLINE Dual& operator*=(const Dual& b) {
    d = d * b.v + v * b.d;
    v *= b.v;
    return *this;
  }
};

/// The value part of a plain number (itself) or of a dual; lets generic code compare values.
TUMBLER_HD_INLINE double value(double x) {
  return x;
}
template <class T>
TUMBLER_HD_INLINE T value(const Dual<T>& x) {
  return x.v;
}

// --- arithmetic between duals --------------------------------------------------------------

template <class T>
TUMBLER_HD_INLINE Dual<T> operator-(const Dual<T>& a) {
  return {-a.v, -a.d};
}
template <class T>
TUMBLER_HD_INLINE Dual<T> operator+(const Dual<T>& a, const Dual<T>& b) {
  return {a.v + b.v, a.d + b.d};
}
template <class T>
TUMBLER_HD_INLINE Dual<T> operator-(const Dual<T>& a, const Dual<T>& b) {
  return {a.v - b.v, a.d - b.d};
}
template <class T>
TUMBLER_HD_INLINE Dual<T> operator*(const Dual<T>& a, const Dual<T>& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d};
}
/// (a/b)' = (a' - (a/b) b') / b: one division.
template <class T>
TUMBLER_HD_INLINE Dual<T> operator/(const Dual<T>& a, const Dual<T>& b) {
  const T inv = T{1} / b.v;
  const T q = a.v * inv;
  return {q, (a.d - q * b.d) * inv};
}

// --- arithmetic with plain scalars (cheaper than promoting the scalar to a dual) -----------

template <class T>
TUMBLER_HD_INLINE Dual<T> operator+(const Dual<T>& a, const detail::nondeduced_t<T>& s) {
  return {a.v + s, a.d};
}
template <class T>
TUMBLER_HD_INLINE Dual<T> operator+(const detail::nondeduced_t<T>& s, const Dual<T>& a) {
  return {s + a.v, a.d};
}
template <class T>
TUMBLER_HD_INLINE Dual<T> operator-(const Dual<T>& a, const detail::nondeduced_t<T>& s) {
  return {a.v - s, a.d};
}
template <class T>
TUMBLER_HD_INLINE Dual<T> operator-(const detail::nondeduced_t<T>& s, const Dual<T>& a) {
  return {s - a.v, -a.d};
}
template <class T>
TUMBLER_HD_INLINE Dual<T> operator*(const Dual<T>& a, const detail::nondeduced_t<T>& s) {
  return {a.v * s, a.d * s};
}
template <class T>
TUMBLER_HD_INLINE Dual<T> operator*(const detail::nondeduced_t<T>& s, const Dual<T>& a) {
  return {s * a.v, s * a.d};
}
template <class T>
TUMBLER_HD_INLINE Dual<T> operator/(const Dual<T>& a, const detail::nondeduced_t<T>& s) {
  const T inv = T{1} / s;
  return {a.v * inv, a.d * inv};
}
/// (s/b)' = -(s/b) b' / b.
template <class T>
TUMBLER_HD_INLINE Dual<T> operator/(const detail::nondeduced_t<T>& s, const Dual<T>& b) {
  const T inv = T{1} / b.v;
  const T q = s * inv;
  return {q, -q * b.d * inv};
}

// --- comparisons, on the value part --------------------------------------------------------

template <class T>
TUMBLER_HD_INLINE bool operator<(const Dual<T>& a, const Dual<T>& b) {
  return a.v < b.v;
}
template <class T>
TUMBLER_HD_INLINE bool operator>(const Dual<T>& a, const Dual<T>& b) {
  return a.v > b.v;
}
template <class T>
TUMBLER_HD_INLINE bool operator<=(const Dual<T>& a, const Dual<T>& b) {
  return a.v <= b.v;
}
template <class T>
TUMBLER_HD_INLINE bool operator>=(const Dual<T>& a, const Dual<T>& b) {
  return a.v >= b.v;
}
template <class T>
TUMBLER_HD_INLINE bool operator<(const Dual<T>& a, const detail::nondeduced_t<T>& s) {
  return a.v < s;
}
template <class T>
TUMBLER_HD_INLINE bool operator>(const Dual<T>& a, const detail::nondeduced_t<T>& s) {
  return a.v > s;
}
template <class T>
TUMBLER_HD_INLINE bool operator<=(const Dual<T>& a, const detail::nondeduced_t<T>& s) {
  return a.v <= s;
}
template <class T>
TUMBLER_HD_INLINE bool operator>=(const Dual<T>& a, const detail::nondeduced_t<T>& s) {
  return a.v >= s;
}

// --- elementary functions ------------------------------------------------------------------
// Found by argument-dependent lookup, so generic code writes `using std::pow; pow(x, e)` and
// gets std::pow for doubles and these for duals.

/// (x^e)' = e x^(e-1) x' = e (x^e / x) x': one pow, one division.
template <class T>
TUMBLER_HD_INLINE Dual<T> pow(const Dual<T>& x, double e) {
  using std::pow;
  const T p = pow(x.v, e);
  return {p, e * p / x.v * x.d};
}
/// volume_power(x, e)' = e (x^e / x) x', the value from the same function as for the scalar.
template <class T>
TUMBLER_HD_INLINE Dual<T> volume_power(const Dual<T>& x, double e) {
  const T p = volume_power(x.v, e);
  return {p, e * p / x.v * x.d};
}
/// (cbrt x)' = x' / (3 cbrt(x)^2).
template <class T>
TUMBLER_HD_INLINE Dual<T> cbrt(const Dual<T>& x) {
  using std::cbrt;
  const T c = cbrt(x.v);
  return {c, x.d / (3.0 * c * c)};
}
/// (sqrt x)' = x' / (2 sqrt x).
template <class T>
TUMBLER_HD_INLINE Dual<T> sqrt(const Dual<T>& x) {
  using std::sqrt;
  const T s = sqrt(x.v);
  return {s, x.d / (s + s)};
}
/// (ln x)' = x' / x.
template <class T>
TUMBLER_HD_INLINE Dual<T> log(const Dual<T>& x) {
  using std::log;
  return {log(x.v), x.d / x.v};
}
/// (exp x)' = exp(x) x'.
template <class T>
TUMBLER_HD_INLINE Dual<T> exp(const Dual<T>& x) {
  using std::exp;
  const T e = exp(x.v);
  return {e, e * x.d};
}
/// |x|' = sign(x) x' (the derivative at 0 is taken from the right).
template <class T>
TUMBLER_HD_INLINE Dual<T> abs(const Dual<T>& x) {
  return x.v < T{0} ? Dual<T>{-x.v, -x.d} : x;
}

/// Tensor of the values of a tensor of duals.
template <class T>
TUMBLER_HD_INLINE Mat3T<T> value(const Mat3T<Dual<T>>& A) {
  Mat3T<T> r;
  for (int i = 0; i < 9; ++i)
    r.m[i] = A.m[i].v;
  return r;
}
/// Tensor of the derivative parts of a tensor of duals.
template <class T>
TUMBLER_HD_INLINE Mat3T<T> derivative(const Mat3T<Dual<T>>& A) {
  Mat3T<T> r;
  for (int i = 0; i < 9; ++i)
    r.m[i] = A.m[i].d;
  return r;
}
/// The dual tensor F + H eps: its derivative part is the direction H.
template <class T>
TUMBLER_HD_INLINE Mat3T<Dual<T>> make_dual(const Mat3T<T>& F, const Mat3T<T>& H) {
  Mat3T<Dual<T>> r;
  for (int i = 0; i < 9; ++i)
    r.m[i] = Dual<T>{F.m[i], H.m[i]};
  return r;
}

}  // namespace tumbler::structure
