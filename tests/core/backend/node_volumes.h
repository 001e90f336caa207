// Small volumes for the node-operation tests: a skewed grid and a density-like field on it.
#pragma once

#include <cmath>
#include <vector>

#include "core/backend/render_data.h"
#include "core/field/grid.h"
#include "core/field/volume_layout.h"
#include "kernels/field/grid_index.h"

namespace hvc::testing {

inline VolumeLayout small_layout() {
  return volume_layout(*Grid::create({24, 20, 18}, {-2.3, -1.9, -1.7}, {0.2, 0.0, 0.0},
                                     {0.02, 0.2, 0.0}, {0.0, 0.01, 0.2}));
}

// Exponential decay from two centres.
inline std::vector<float> two_centre_density(const VolumeLayout& l) {
  std::vector<float> f(l.dims.count());
  for (int k = 0; k < l.dims.nz; ++k)
    for (int j = 0; j < l.dims.ny; ++j)
      for (int i = 0; i < l.dims.nx; ++i) {
        const Vec3f p = l.geometry.world_from_index({float(i), float(j), float(k)});
        f[voxel_index(l.dims, i, j, k)] = std::exp(-2.0f * length(p - Vec3f{-0.6f, 0, 0})) +
                                          std::exp(-2.0f * length(p - Vec3f{0.7f, 0.2f, 0}));
      }
  return f;
}

}  // namespace hvc::testing
