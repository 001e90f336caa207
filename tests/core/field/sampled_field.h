// A scalar field sampled from a function of world position (bohr) on a grid: what the field,
// series and chemistry tests build their synthetic densities from.
#pragma once

#include <string>
#include <utility>

#include "core/field/scalar_field.h"

namespace hvc::testing {

template <typename Fn>
ScalarField sampled_field(const Grid& grid, std::string name, Fn&& value_at) {
  ScalarField f;
  f.grid = grid;
  f.name = std::move(name);
  f.values.resize(grid.dims.count());
  std::size_t n = 0;
  for (int k = 0; k < grid.dims.nz; ++k)
    for (int j = 0; j < grid.dims.ny; ++j)
      for (int i = 0; i < grid.dims.nx; ++i, ++n)
        f.values[n] = value_at(grid.world_from_voxel(i, j, k));
  return f;
}

}  // namespace hvc::testing
