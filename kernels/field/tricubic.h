// Tricubic (Catmull-Rom) reconstruction of a voxel grid, clamped to the range of the eight
// voxels around the point. Resampling a field onto another grid (a rotated frame of a series, a
// warped one) with trilinear weights flattens narrow peaks such as a hydrogen's density maximum,
// which sits on the slope of its bonded neighbour's; the cubic keeps them, and the clamp keeps
// it from overshooting (no negative density, no new extrema between voxels).
#pragma once

#include "kernels/field/grid_index.h"
#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

HVC_HD inline void catmull_rom_weights(double t, double w[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2 * t2 - t);
  w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
  w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
}

// data at index-space position u (clamped to the grid, as trilinear_cell does).
template <typename Value>
HVC_HD inline double sample_tricubic_clamped(const Value* data, GridDims d, Vec3d u) {
  int base[3];
  double w[3][4];
  for (int a = 0; a < 3; ++a) {
    const int n = d[a];
    double x = u[a] > 0 ? (u[a] < n - 1 ? u[a] : double(n - 1)) : 0.0;
    int i0 = static_cast<int>(x);
    if (i0 > n - 2) i0 = n > 1 ? n - 2 : 0;
    base[a] = i0;
    catmull_rom_weights(x - i0, w[a]);
  }
  // One voxel past the border continues the border cell linearly, so linear fields stay exact.
  auto inside = [&](int i, int j, int k) { return double(data[voxel_index(d, i, j, k)]); };
  auto extended = [&](int i, int j, int k) {
    const int n[3] = {d.nx, d.ny, d.nz};
    int idx[3] = {i, j, k};
    double value = 0;
    // Each axis that steps out contributes 2 v(border) - v(border inward): expand the product.
    int out_axes[3], count = 0;
    for (int a = 0; a < 3; ++a) {
      if (idx[a] < 0 || idx[a] >= n[a]) out_axes[count++] = a;
    }
    for (int mask = 0; mask < (1 << count); ++mask) {
      int p[3] = {idx[0], idx[1], idx[2]};
      double factor = 1;
      for (int c = 0; c < count; ++c) {
        const int a = out_axes[c];
        const int border = p[a] < 0 ? 0 : n[a] - 1;
        const int inward = n[a] > 1 ? (p[a] < 0 ? 1 : n[a] - 2) : border;
        const bool take_inward = (mask >> c) & 1;
        p[a] = take_inward ? inward : border;
        factor *= take_inward ? -1.0 : 2.0;
      }
      value += factor * inside(p[0], p[1], p[2]);
    }
    return value;
  };
  auto at = [&](int i, int j, int k) {
    if (i >= 0 && j >= 0 && k >= 0 && i < d.nx && j < d.ny && k < d.nz) return inside(i, j, k);
    return extended(i, j, k);
  };
  double sum = 0, lo = 1e300, hi = -1e300;
  for (int c = 0; c < 4; ++c) {
    for (int b = 0; b < 4; ++b) {
      for (int a = 0; a < 4; ++a) {
        const double v = at(base[0] - 1 + a, base[1] - 1 + b, base[2] - 1 + c);
        sum += w[0][a] * w[1][b] * w[2][c] * v;
        if (a >= 1 && a <= 2 && b >= 1 && b <= 2 && c >= 1 && c <= 2) {
          lo = v < lo ? v : lo;
          hi = v > hi ? v : hi;
        }
      }
    }
  }
  return sum < lo ? lo : (sum > hi ? hi : sum);
}

}  // namespace hvc
