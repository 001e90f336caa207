// Small 3-vector and 3x3 matrix math, written once for host and device.
#pragma once

#include <cmath>

#include "kernels/hd.h"

namespace hvc {

template <typename T>
struct Vec3 {
  T x{}, y{}, z{};

  HVC_HD constexpr T operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  HVC_HD constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

using Vec3d = Vec3<double>;
using Vec3f = Vec3<float>;

template <typename T>
HVC_HD constexpr Vec3<T> operator+(Vec3<T> a, Vec3<T> b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <typename T>
HVC_HD constexpr Vec3<T> operator-(Vec3<T> a, Vec3<T> b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <typename T>
HVC_HD constexpr Vec3<T> operator-(Vec3<T> a) {
  return {-a.x, -a.y, -a.z};
}
template <typename T>
HVC_HD constexpr Vec3<T> operator*(Vec3<T> a, T s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <typename T>
HVC_HD constexpr Vec3<T> operator*(T s, Vec3<T> a) {
  return a * s;
}
// Component by component: a colour lit by a coloured light.
template <typename T>
HVC_HD constexpr Vec3<T> hadamard(Vec3<T> a, Vec3<T> b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
template <typename T>
HVC_HD constexpr T dot(Vec3<T> a, Vec3<T> b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <typename T>
HVC_HD constexpr Vec3<T> cross(Vec3<T> a, Vec3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <typename T>
HVC_HD inline T length(Vec3<T> a) {
  return std::sqrt(dot(a, a));
}
template <typename T>
HVC_HD constexpr Vec3<T> lerp(Vec3<T> a, Vec3<T> b, T w) {
  return a + (b - a) * w;
}
template <typename To, typename From>
HVC_HD constexpr Vec3<To> vec_cast(Vec3<From> a) {
  return {static_cast<To>(a.x), static_cast<To>(a.y), static_cast<To>(a.z)};
}

// A vector of one lane type as another: a scalar vector broadcast to a packet of lanes.
template <typename To, typename From>
HVC_HD constexpr Vec3<To> broadcast(Vec3<From> a) {
  return {To(a.x), To(a.y), To(a.z)};
}

// Row-major 3x3 matrix; m[r][c].
template <typename T>
struct Mat3 {
  T m[3][3]{};

  HVC_HD constexpr Vec3<T> row(int r) const { return {m[r][0], m[r][1], m[r][2]}; }
  HVC_HD constexpr Vec3<T> col(int c) const { return {m[0][c], m[1][c], m[2][c]}; }
};

using Mat3d = Mat3<double>;

template <typename T>
HVC_HD constexpr Mat3<T> mat3_from_columns(Vec3<T> a, Vec3<T> b, Vec3<T> c) {
  Mat3<T> r;
  for (int i = 0; i < 3; ++i) {
    r.m[i][0] = a[i];
    r.m[i][1] = b[i];
    r.m[i][2] = c[i];
  }
  return r;
}
template <typename T>
HVC_HD constexpr Vec3<T> operator*(const Mat3<T>& a, Vec3<T> v) {
  return {dot(a.row(0), v), dot(a.row(1), v), dot(a.row(2), v)};
}
// A matrix of scalars times a vector of another lane type (a packet of positions).
template <typename T, typename F>
HVC_HD constexpr Vec3<F> transform(const Mat3<T>& a, Vec3<F> v) {
  return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
          a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
          a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
}
template <typename T>
HVC_HD constexpr T determinant(const Mat3<T>& a) {
  return dot(a.col(0), cross(a.col(1), a.col(2)));
}
// Inverse by the adjugate; the caller checks the determinant first.
template <typename T>
HVC_HD constexpr Mat3<T> inverse(const Mat3<T>& a) {
  const Vec3<T> c0 = a.col(0), c1 = a.col(1), c2 = a.col(2);
  const T inv_det = T(1) / dot(c0, cross(c1, c2));
  const Vec3<T> r0 = cross(c1, c2) * inv_det;
  const Vec3<T> r1 = cross(c2, c0) * inv_det;
  const Vec3<T> r2 = cross(c0, c1) * inv_det;
  Mat3<T> r;
  for (int j = 0; j < 3; ++j) {
    r.m[0][j] = r0[j];
    r.m[1][j] = r1[j];
    r.m[2][j] = r2[j];
  }
  return r;
}

}  // namespace hvc
