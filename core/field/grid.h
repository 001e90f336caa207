// A 3D sampling grid in world space: dimensions plus geometry (origin and possibly
// non-orthogonal axis step vectors, bohr).
#pragma once

#include <string>

#include "core/util/status.h"
#include "kernels/field/grid_geometry.h"
#include "kernels/field/grid_index.h"

namespace hvc {

struct Grid {
  GridDims dims;
  GridGeometry geometry;

  // Builds a grid from origin and axis step vectors, checking for degenerate axes
  // (zero-length or linearly dependent): those cannot be inverted for sampling.
  static StatusOr<Grid> create(GridDims dims, Vec3d origin, Vec3d axis_x, Vec3d axis_y,
                               Vec3d axis_z);

  Vec3d axis(int a) const { return geometry.axes.col(a); }
  Vec3d origin() const { return geometry.origin; }
  Vec3d world_from_voxel(int i, int j, int k) const {
    return geometry.world_from_index({double(i), double(j), double(k)});
  }
  bool is_orthogonal(double tolerance = 1e-9) const;
  // True when dims agree exactly and origin and axes agree within tolerance_bohr.
  bool same_as(const Grid& other, double tolerance_bohr = 1e-6) const;
  std::string describe() const;
};

}  // namespace hvc
