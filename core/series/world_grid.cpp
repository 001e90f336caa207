#include "core/series/world_grid.h"

#include <algorithm>
#include <cmath>

#include "kernels/field/tricubic.h"

namespace hvc {

StatusOr<WorldGridChoice> choose_world_grid(const std::vector<const Grid*>& grids,
                                            std::size_t max_voxels) {
  if (grids.empty()) return invalid_argument("world grid: no grids");
  Vec3d lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  double finest = 1e300;
  for (const Grid* g : grids) {
    const GridDims d = g->dims;
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3d p = g->world_from_voxel((corner & 1) ? d.nx - 1 : 0, (corner & 2) ? d.ny - 1 : 0,
                                          (corner & 4) ? d.nz - 1 : 0);
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], p[a]);
        hi[a] = std::max(hi[a], p[a]);
      }
    }
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 1) finest = std::min(finest, length(g->axis(a)));
    }
  }
  if (!(finest > 0 && finest < 1e300)) return invalid_argument("world grid: no axis has a step");
  WorldGridChoice out;
  out.finest_spacing_bohr = finest;
  double h = finest;
  auto points = [&](double step) {
    const auto n = [&](int a) {
      return static_cast<int>(std::ceil((hi[a] - lo[a]) / step - 1e-9)) + 1;
    };
    return GridDims{n(0), n(1), n(2)};
  };
  GridDims dims = points(h);
  if (max_voxels > 0 && dims.count() > max_voxels) {
    h *= std::cbrt(double(dims.count()) / double(max_voxels));
    for (dims = points(h); dims.count() > max_voxels; dims = points(h)) h *= 1.01;
    out.coarsened = true;
  }
  out.spacing_bohr = h;
  HVC_ASSIGN_OR_RETURN(out.grid, Grid::create(dims, lo, {h, 0, 0}, {0, h, 0}, {0, 0, h}));
  return out;
}

double far_value_of(const ScalarField& f) {
  const GridDims d = f.grid.dims;
  double sum = 0;
  std::size_t n = 0;
  for (int k = 0; k < d.nz; ++k) {
    for (int j = 0; j < d.ny; ++j) {
      for (int i = 0; i < d.nx; ++i) {
        const bool border =
            i == 0 || j == 0 || k == 0 || i == d.nx - 1 || j == d.ny - 1 || k == d.nz - 1;
        if (!border) continue;
        sum += f.at(i, j, k);
        ++n;
      }
    }
  }
  return n ? sum / double(n) : 0.0;
}

ResampleResult resample_field(const ScalarField& field, const Grid& world) {
  ResampleResult r;
  r.far_value = far_value_of(field);
  r.field.grid = world;
  r.field.name = field.name;
  r.field.values.resize(world.dims.count());
  const GridDims src = field.grid.dims;
  const double eps = 1e-6;
  std::size_t padded = 0, index = 0;
  for (int k = 0; k < world.dims.nz; ++k) {
    for (int j = 0; j < world.dims.ny; ++j) {
      for (int i = 0; i < world.dims.nx; ++i, ++index) {
        const Vec3d u = field.grid.geometry.index_from_world(world.world_from_voxel(i, j, k));
        bool inside = true;
        for (int a = 0; a < 3; ++a) inside = inside && u[a] >= -eps && u[a] <= src[a] - 1 + eps;
        if (inside) {
          r.field.values[index] = sample_tricubic_clamped(field.values.data(), src, u);
        } else {
          r.field.values[index] = r.far_value;
          ++padded;
        }
      }
    }
  }
  r.padded_share = double(padded) / double(std::max<std::size_t>(1, index));
  return r;
}

}  // namespace hvc
