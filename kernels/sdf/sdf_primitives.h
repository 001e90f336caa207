// Analytic signed distance functions of the balls-and-sticks model, bohr.
#pragma once

#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

template <typename T>
HVC_HD inline T sdf_sphere(Vec3<T> p, Vec3<T> centre, T radius) {
  return length(p - centre) - radius;
}

// Capsule around segment ab; a degenerate segment (a == b) is a sphere.
template <typename T>
HVC_HD inline T sdf_capsule(Vec3<T> p, Vec3<T> a, Vec3<T> b, T radius) {
  const Vec3<T> pa = p - a, ba = b - a;
  const T len2 = dot(ba, ba);
  T h = len2 > T(0) ? dot(pa, ba) / len2 : T(0);
  h = h < T(0) ? T(0) : (h > T(1) ? T(1) : h);
  return length(pa - ba * h) - radius;
}

}  // namespace hvc
