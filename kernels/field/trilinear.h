// Trilinear reconstruction of a voxel grid at a continuous index-space position.
//
// A lookup is split in two: the cell holding the position with its weights (trilinear_cell),
// then reads of a volume in that cell (its value, or the exact derivative of the interpolant).
// The renderer's geometry, colour and gradient volumes share one grid, so a sample finds its
// cell once and reads all of them there.
#pragma once

#include <cmath>
#include <cstddef>

#include "kernels/field/grid_index.h"
#include "kernels/hd.h"
#include "kernels/math/lanes.h"
#include "kernels/math/vec3.h"

namespace hvc {

template <typename T>
struct TrilinearCellT {
  using Index = typename LaneTraits<T>::Index;
  using Offset = typename LaneTraits<T>::Offset;
  Index base{};         // offset of the cell's lower corner (per lane)
  Offset step[3] = {};  // offsets to its upper corner along x, y, z (0 on one-point axes)
  T weight[3] = {T(0), T(0), T(0)};  // the position within the cell, each in [0, 1]
};
using TrilinearCell = TrilinearCellT<float>;

// The cell of grid d (x fastest, see grid_index.h) holding index-space position u, clamped to
// the grid: outside positions take the border value, so reads at or past the border stay
// finite. A NaN coordinate is clamped to the lower border (the comparisons are written so NaN
// lands on 0, and no libm call is needed). The upper border lies in the last cell at weight 1,
// so the derivative there is the last cell's slope.
template <typename T>
HVC_HD inline TrilinearCellT<T> trilinear_cell(GridDims d, Vec3<T> u) {
  using Offset = typename LaneTraits<T>::Offset;
  TrilinearCellT<T> c;
  Offset stride = 1;
  for (int a = 0; a < 3; ++a) {
    const int n = d[a];
    const T hi = lane_from_int(n - 1, T(0));
    const T x = select(u[a] > T(0), select(u[a] < hi, u[a], hi), T(0));
    // x >= 0: truncation is floor; the last cell holds the upper border.
    const auto i0 = lane_min(lane_to_int(x), n > 1 ? n - 2 : 0);
    c.weight[a] = x - lane_from_int(i0, T(0));
    c.base = c.base + i0 * stride;
    c.step[a] = n > 1 ? stride : 0;
    stride *= static_cast<Offset>(n);
  }
  return c;
}

// The eight values of data at the corners of cell c, [z][y][x]: read once where both the value
// and the derivative are wanted (the renderer's geometry SDF).
template <typename T>
struct TrilinearCorners {
  T v[2][2][2];
};

template <typename Value, typename T>
HVC_HD inline TrilinearCorners<T> trilinear_corners(const Value* data, const TrilinearCellT<T>& c) {
  const auto sx = c.step[0], sy = c.step[1], sz = c.step[2];
  TrilinearCorners<T> k;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y) {
      // The corners in pairs along x (one gather of neighbours for a packet).
      const LanePair<T> row = lane_load_pair(data, c.base + (y * sy + z * sz), sx, T(0));
      k.v[z][y][0] = row.lo;
      k.v[z][y][1] = row.hi;
    }
  return k;
}

// The interpolated value in cell c from its corners.
template <typename T>
HVC_HD inline T trilinear_value(const TrilinearCorners<T>& k, const TrilinearCellT<T>& c) {
  const T wx = c.weight[0];
  const T c00 = k.v[0][0][0] + (k.v[0][0][1] - k.v[0][0][0]) * wx;
  const T c10 = k.v[0][1][0] + (k.v[0][1][1] - k.v[0][1][0]) * wx;
  const T c01 = k.v[1][0][0] + (k.v[1][0][1] - k.v[1][0][0]) * wx;
  const T c11 = k.v[1][1][0] + (k.v[1][1][1] - k.v[1][1][0]) * wx;
  const T c0 = c00 + (c10 - c00) * c.weight[1];
  const T c1 = c01 + (c11 - c01) * c.weight[1];
  return c0 + (c1 - c0) * c.weight[2];
}

// The interpolated value of data in cell c.
template <typename Value, typename T>
HVC_HD inline T trilinear_value(const Value* data, const TrilinearCellT<T>& c) {
  return trilinear_value(trilinear_corners(data, c), c);
}

// The exact derivative of the trilinear interpolant in cell c, per unit of index space (zero
// along one-point axes), from its corners.
template <typename T>
HVC_HD inline Vec3<T> trilinear_derivative(const TrilinearCorners<T>& k,
                                           const TrilinearCellT<T>& c) {
  const auto& v = k.v;
  auto mix = [](T a, T b, T t) { return a + (b - a) * t; };
  const T wx = c.weight[0], wy = c.weight[1], wz = c.weight[2];
  return {mix(mix(v[0][0][1] - v[0][0][0], v[0][1][1] - v[0][1][0], wy),
              mix(v[1][0][1] - v[1][0][0], v[1][1][1] - v[1][1][0], wy), wz),
          mix(mix(v[0][1][0] - v[0][0][0], v[0][1][1] - v[0][0][1], wx),
              mix(v[1][1][0] - v[1][0][0], v[1][1][1] - v[1][0][1], wx), wz),
          mix(mix(v[1][0][0] - v[0][0][0], v[1][0][1] - v[0][0][1], wx),
              mix(v[1][1][0] - v[0][1][0], v[1][1][1] - v[0][1][1], wx), wy)};
}

template <typename Value, typename T>
HVC_HD inline Vec3<T> trilinear_derivative(const Value* data, const TrilinearCellT<T>& c) {
  return trilinear_derivative(trilinear_corners(data, c), c);
}

// Samples data at index-space position u (see trilinear_cell for the clamping).
template <typename Value, typename T>
HVC_HD inline T sample_trilinear(const Value* data, GridDims d, Vec3<T> u) {
  return trilinear_value(data, trilinear_cell(d, u));
}

}  // namespace hvc
