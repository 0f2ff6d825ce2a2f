#pragma once
/// @file mat3.h
/// A 3x3 tensor of plain data with the few operations the material laws need.
///
/// The scalar type is a template parameter so that the same law can be evaluated on `double`
/// (the stress in the explicit cell loop) and on `Dual<double>` (its exact directional
/// derivative, see dual_number.h). Nothing here allocates, throws or uses a standard
/// container, so the header compiles for the GPU as well (TUMBLER_HD_INLINE).

#include <type_traits>

// TUMBLER_HD_INLINE: host and device under nvcc; forced inline under GCC, since the laws are
// called 8 times per cell in the explicit loop and GCC otherwise keeps first_piola out of line
// (measured: 10% of the step in the call alone).
#include "tumbler/execution/host_device.h"

namespace tumbler::structure {

namespace detail {
/// `T` in a non-deduced context: a scalar argument of this type takes its type from the
/// tensor or dual argument beside it and accepts anything convertible (an int literal, say).
template <class T>
struct nondeduced {
  using type = T;
};
template <class T>
using nondeduced_t = typename nondeduced<T>::type;
}  // namespace detail

/// A 3x3 tensor, row-major: component (i, j) is `m[3 * i + j]`. An aggregate, so
/// `Mat3{{a, b, c, d, e, f, g, h, k}}` lists the rows in order.
template <class T>
struct Mat3T {
  T m[9];

  TUMBLER_HD_INLINE T& operator()(int i, int j) { return m[3 * i + j]; }
  TUMBLER_HD_INLINE const T& operator()(int i, int j) const { return m[3 * i + j]; }
};

/// The tensor type of the finite-element model.
using Mat3 = Mat3T<double>;

/// The identity tensor.
template <class T = double>
TUMBLER_HD_INLINE Mat3T<T> identity() {
  Mat3T<T> r{};
  r.m[0] = r.m[4] = r.m[8] = T{1};
  return r;
}

/// The zero tensor.
template <class T = double>
TUMBLER_HD_INLINE Mat3T<T> zero() {
  return Mat3T<T>{};
}

/// A diagonal tensor diag(a, b, c).
template <class T>
TUMBLER_HD_INLINE Mat3T<T> diagonal(const T& a, const T& b, const T& c) {
  Mat3T<T> r{};
  r.m[0] = a;
  r.m[4] = b;
  r.m[8] = c;
  return r;
}

template <class T>
TUMBLER_HD_INLINE Mat3T<T> transpose(const Mat3T<T>& A) {
  return Mat3T<T>{{A.m[0], A.m[3], A.m[6], A.m[1], A.m[4], A.m[7], A.m[2], A.m[5], A.m[8]}};
}

template <class T>
TUMBLER_HD_INLINE Mat3T<T> operator+(const Mat3T<T>& A, const Mat3T<T>& B) {
  Mat3T<T> r;
  for (int i = 0; i < 9; ++i)
    r.m[i] = A.m[i] + B.m[i];
  return r;
}

template <class T>
TUMBLER_HD_INLINE Mat3T<T> operator-(const Mat3T<T>& A, const Mat3T<T>& B) {
  Mat3T<T> r;
  for (int i = 0; i < 9; ++i)
    r.m[i] = A.m[i] - B.m[i];
  return r;
}

template <class T>
TUMBLER_HD_INLINE Mat3T<T> operator-(const Mat3T<T>& A) {
  Mat3T<T> r;
  for (int i = 0; i < 9; ++i)
    r.m[i] = -A.m[i];
  return r;
}

template <class T>
TUMBLER_HD_INLINE Mat3T<T>& operator+=(Mat3T<T>& A, const Mat3T<T>& B) {
  for (int i = 0; i < 9; ++i)
    A.m[i] += B.m[i];
  return A;
}

template <class T>
TUMBLER_HD_INLINE Mat3T<T>& operator-=(Mat3T<T>& A, const Mat3T<T>& B) {
  for (int i = 0; i < 9; ++i)
    A.m[i] -= B.m[i];
  return A;
}

/// Matrix product (A B)_ij = A_ik B_kj.
template <class T>
TUMBLER_HD_INLINE Mat3T<T> operator*(const Mat3T<T>& A, const Mat3T<T>& B) {
  Mat3T<T> r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r.m[3 * i + j] =
          A.m[3 * i] * B.m[j] + A.m[3 * i + 1] * B.m[3 + j] + A.m[3 * i + 2] * B.m[6 + j];
    }
  }
  return r;
}

/// Scalar times tensor. The scalar takes the tensor's type (so `2.0 * A` works for a tensor of
/// duals as well as of doubles).
template <class T>
TUMBLER_HD_INLINE Mat3T<T> operator*(const detail::nondeduced_t<T>& s, const Mat3T<T>& A) {
  Mat3T<T> r;
  for (int i = 0; i < 9; ++i)
    r.m[i] = s * A.m[i];
  return r;
}

template <class T>
TUMBLER_HD_INLINE Mat3T<T> operator*(const Mat3T<T>& A, const detail::nondeduced_t<T>& s) {
  return s * A;
}

template <class T>
TUMBLER_HD_INLINE T trace(const Mat3T<T>& A) {
  return A.m[0] + A.m[4] + A.m[8];
}

template <class T>
TUMBLER_HD_INLINE T determinant(const Mat3T<T>& A) {
  return A.m[0] * (A.m[4] * A.m[8] - A.m[5] * A.m[7]) -
         A.m[1] * (A.m[3] * A.m[8] - A.m[5] * A.m[6]) +
         A.m[2] * (A.m[3] * A.m[7] - A.m[4] * A.m[6]);
}

/// Cofactor tensor, cof A = det(A) A^-T (defined for singular A too). The laws use it in place
/// of F^-T because it needs no division: F^-T = cof F / J.
template <class T>
TUMBLER_HD_INLINE Mat3T<T> cofactor(const Mat3T<T>& A) {
  return Mat3T<T>{{A.m[4] * A.m[8] - A.m[5] * A.m[7], A.m[5] * A.m[6] - A.m[3] * A.m[8],
                   A.m[3] * A.m[7] - A.m[4] * A.m[6], A.m[2] * A.m[7] - A.m[1] * A.m[8],
                   A.m[0] * A.m[8] - A.m[2] * A.m[6], A.m[1] * A.m[6] - A.m[0] * A.m[7],
                   A.m[1] * A.m[5] - A.m[2] * A.m[4], A.m[2] * A.m[3] - A.m[0] * A.m[5],
                   A.m[0] * A.m[4] - A.m[1] * A.m[3]}};
}

/// Inverse A^-1 = (cof A)^T / det, with `det` = determinant(A) already computed by the caller
/// (every law needs J = det F anyway). The caller checks det != 0.
template <class T>
TUMBLER_HD_INLINE Mat3T<T> inverse(const Mat3T<T>& A, const detail::nondeduced_t<T>& det) {
  const T inv_det = T{1} / det;
  return inv_det * transpose(cofactor(A));
}

/// Double contraction A : B = A_ij B_ij.
template <class T>
TUMBLER_HD_INLINE T double_contraction(const Mat3T<T>& A, const Mat3T<T>& B) {
  T s = A.m[0] * B.m[0];
  for (int i = 1; i < 9; ++i)
    s += A.m[i] * B.m[i];
  return s;
}

/// Deviator dev A = A - (tr A / 3) I.
template <class T>
TUMBLER_HD_INLINE Mat3T<T> deviator(const Mat3T<T>& A) {
  const T p = trace(A) * (1.0 / 3.0);
  Mat3T<T> r = A;
  r.m[0] -= p;
  r.m[4] -= p;
  r.m[8] -= p;
  return r;
}

/// Symmetric part (A + A^T) / 2.
template <class T>
TUMBLER_HD_INLINE Mat3T<T> symmetric_part(const Mat3T<T>& A) {
  return 0.5 * (A + transpose(A));
}

}  // namespace tumbler::structure
