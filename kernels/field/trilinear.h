// Trilinear reconstruction of a voxel grid at a continuous index-space position.
#pragma once

#include <cmath>

#include "kernels/field/grid_index.h"
#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

// Samples data (x fastest, see grid_index.h) at index-space position u, clamped to the grid:
// outside positions take the border value, so reads at or past the border stay finite.
// A NaN coordinate is clamped to the lower border (fmax drops NaN) rather than read wild.
template <typename Value, typename T>
HVC_HD inline T sample_trilinear(const Value* data, GridDims d, Vec3<T> u) {
  T c[3];
  int i0[3], i1[3];
  T w[3];
  for (int a = 0; a < 3; ++a) {
    const T hi = static_cast<T>(d[a] - 1);
    c[a] = std::fmin(std::fmax(u[a], T(0)), hi);
    const T f = std::floor(c[a]);
    i0[a] = static_cast<int>(f);
    i1[a] = i0[a] + 1 < d[a] ? i0[a] + 1 : i0[a];
    w[a] = c[a] - f;
  }
  auto at = [&](int i, int j, int k) { return static_cast<T>(data[voxel_index(d, i, j, k)]); };
  const T c00 = at(i0[0], i0[1], i0[2]) * (T(1) - w[0]) + at(i1[0], i0[1], i0[2]) * w[0];
  const T c10 = at(i0[0], i1[1], i0[2]) * (T(1) - w[0]) + at(i1[0], i1[1], i0[2]) * w[0];
  const T c01 = at(i0[0], i0[1], i1[2]) * (T(1) - w[0]) + at(i1[0], i0[1], i1[2]) * w[0];
  const T c11 = at(i0[0], i1[1], i1[2]) * (T(1) - w[0]) + at(i1[0], i1[1], i1[2]) * w[0];
  const T c0 = c00 * (T(1) - w[1]) + c10 * w[1];
  const T c1 = c01 * (T(1) - w[1]) + c11 * w[1];
  return c0 * (T(1) - w[2]) + c1 * w[2];
}

}  // namespace hvc
