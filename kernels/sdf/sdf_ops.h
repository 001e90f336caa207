// Set operations on signed distance values. Each keeps 1-Lipschitz inputs 1-Lipschitz, so
// sphere tracing the result never oversteps a surface:
//  - union (min), intersection (max), difference (max(a, -b)): pointwise min/max of
//    1-Lipschitz functions are 1-Lipschitz;
//  - smooth union (quadratic smooth minimum): its gradient is a convex combination of the
//    inputs' gradients, so its norm stays <= 1; it lies below min(a, b) by at most k / 4.
// Min/max keep exact distances outside (union) and inside (intersection) but are only bounds
// elsewhere: still safe for sphere tracing.
#pragma once

#include <cmath>

#include "kernels/hd.h"

namespace hvc {

template <typename T>
HVC_HD inline T sdf_union(T a, T b) {
  return a < b ? a : b;
}
template <typename T>
HVC_HD inline T sdf_intersection(T a, T b) {
  return a > b ? a : b;
}
template <typename T>
HVC_HD inline T sdf_difference(T a, T b) {
  return sdf_intersection(a, -b);
}
// k: blend width (bohr), > 0.
template <typename T>
HVC_HD inline T sdf_smooth_union(T a, T b, T k) {
  const T d = std::fabs(a - b);
  const T h = d < k ? (k - d) / k : T(0);
  return sdf_union(a, b) - h * h * k * T(0.25);
}

}  // namespace hvc
