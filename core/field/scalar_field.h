// A scalar field on a grid: values stored x fastest (kernels/field/grid_index.h), double
// precision as read from files; renderers convert to their own storage precision.
#pragma once

#include <string>
#include <vector>

#include "core/field/grid.h"

namespace hvc {

struct FieldStats {
  double min = 0.0, max = 0.0, mean = 0.0;
};

struct ScalarField {
  Grid grid;
  std::vector<double> values;  // grid.dims.count() entries
  std::string name;            // what the field holds ("density", "esp", "orbital 5", ...)

  double at(int i, int j, int k) const { return values[voxel_index(grid.dims, i, j, k)]; }
  double& at(int i, int j, int k) { return values[voxel_index(grid.dims, i, j, k)]; }
  // Trilinear value at a world position (bohr), clamped at the borders.
  double sample_world(Vec3d p) const;
  FieldStats stats() const;
};

}  // namespace hvc
