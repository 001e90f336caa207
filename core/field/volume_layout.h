// A grid as the kernels see it: dimensions plus float geometry.
#pragma once

#include "core/backend/render_data.h"
#include "core/field/grid.h"

namespace hvc {

inline VolumeLayout volume_layout(const Grid& g) {
  VolumeLayout l;
  l.dims = g.dims;
  l.geometry.origin = vec_cast<float>(g.geometry.origin);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      l.geometry.axes.m[r][c] = static_cast<float>(g.geometry.axes.m[r][c]);
      l.geometry.inverse_axes.m[r][c] = static_cast<float>(g.geometry.inverse_axes.m[r][c]);
    }
  return l;
}

}  // namespace hvc
