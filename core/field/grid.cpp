#include "core/field/grid.h"

#include <cmath>
#include <sstream>

namespace hvc {

StatusOr<Grid> Grid::create(GridDims dims, Vec3d origin, Vec3d axis_x, Vec3d axis_y, Vec3d axis_z) {
  if (dims.nx <= 0 || dims.ny <= 0 || dims.nz <= 0) {
    return invalid_argument("grid dimensions must be positive");
  }
  const Vec3d axes[3] = {axis_x, axis_y, axis_z};
  for (int a = 0; a < 3; ++a) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(axes[a][c]) || !std::isfinite(origin[c])) {
        return invalid_argument("grid origin and axes must be finite numbers");
      }
    }
    if (length(axes[a]) <= 0.0) {
      return invalid_argument("axis " + std::to_string(a + 1) + " has zero length (degenerate)");
    }
  }
  Grid g;
  g.dims = dims;
  g.geometry.origin = origin;
  g.geometry.axes = mat3_from_columns(axis_x, axis_y, axis_z);
  // Scale-free test for linear dependence: |det| against the product of the lengths.
  const double volume = std::fabs(determinant(g.geometry.axes));
  const double scale = length(axis_x) * length(axis_y) * length(axis_z);
  if (volume <= 1e-8 * scale) {
    return invalid_argument(
        "axes are linearly dependent (degenerate voxel, |det| = " + std::to_string(volume) + ")");
  }
  g.geometry.inverse_axes = inverse(g.geometry.axes);
  return g;
}

bool Grid::is_orthogonal(double tolerance) const {
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      const double c = dot(axis(a), axis(b)) / (length(axis(a)) * length(axis(b)));
      if (std::fabs(c) > tolerance) return false;
    }
  }
  return true;
}

bool Grid::same_as(const Grid& other, double tolerance_bohr) const {
  if (!(dims == other.dims)) return false;
  auto close = [&](Vec3d a, Vec3d b) { return length(a - b) <= tolerance_bohr; };
  if (!close(origin(), other.origin())) return false;
  for (int a = 0; a < 3; ++a) {
    if (!close(axis(a), other.axis(a))) return false;
  }
  return true;
}

std::string Grid::describe() const {
  std::ostringstream s;
  s << dims.nx << "x" << dims.ny << "x" << dims.nz << " origin (" << origin().x << ", "
    << origin().y << ", " << origin().z << ") bohr";
  return s.str();
}

}  // namespace hvc
