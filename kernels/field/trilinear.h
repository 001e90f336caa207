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
  // Clamp with comparisons written so that NaN lands on 0 (and no libm call is needed).
  std::size_t base = 0;
  std::size_t step[3];
  T w[3];
  std::size_t stride = 1;
  for (int a = 0; a < 3; ++a) {
    const int n = d[a];
    const T hi = static_cast<T>(n - 1);
    const T c = u[a] > T(0) ? (u[a] < hi ? u[a] : hi) : T(0);
    const int i0 = static_cast<int>(c);  // c >= 0: truncation is floor
    w[a] = c - static_cast<T>(i0);
    base += static_cast<std::size_t>(i0) * stride;
    step[a] = i0 + 1 < n ? stride : 0;  // the upper border reuses its own value
    stride *= static_cast<std::size_t>(n);
  }
  const Value* p = data + base;
  const std::size_t sx = step[0], sy = step[1], sz = step[2];
  auto at = [&](std::size_t off) { return static_cast<T>(p[off]); };
  const T c00 = at(0) + (at(sx) - at(0)) * w[0];
  const T c10 = at(sy) + (at(sy + sx) - at(sy)) * w[0];
  const T c01 = at(sz) + (at(sz + sx) - at(sz)) * w[0];
  const T c11 = at(sz + sy) + (at(sz + sy + sx) - at(sz + sy)) * w[0];
  const T c0 = c00 + (c10 - c00) * w[1];
  const T c1 = c01 + (c11 - c01) * w[1];
  return c0 + (c1 - c0) * w[2];
}

}  // namespace hvc
