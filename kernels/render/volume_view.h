// A read-only view of one node volume as the renderer samples it: values, dimensions, the map
// from world space (bohr) to index space and the filter that reads it. Plain data, so it
// travels to the device by value.
#pragma once

#include "kernels/field/grid_geometry.h"
#include "kernels/field/grid_index.h"
#include "kernels/field/trilinear.h"
#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

enum class GradientMethod : int {
  kCentralDifference = 0,  // six extra samples one voxel apart
  kTrilinearAnalytic = 1,  // derivative of the trilinear interpolant in the sample's cell
  kPrecomputed = 2,        // central differences stored per voxel, interpolated (3 samples;
                           // equal to kCentralDifference away from the border)
};

// How a view turns an index-space position into values: the cell a position lies in (found
// once on the geometry grid and shared by the volumes on it), the value there, and the software
// trilinear cell for the interpolant's exact derivative. This one is the software filter over
// memory, used by the CPU backend and by CUDA's global-memory path; kernels/cuda/texture_filter.cuh
// has the hardware-filtered one.
struct SoftwareFilter {
  using Cell = TrilinearCell;
  HVC_HD static Cell locate(GridDims d, Vec3f u) { return trilinear_cell(d, u); }
  HVC_HD static float read(const float* data, unsigned long long, const Cell& c) {
    return trilinear_value(data, c);
  }
  HVC_HD static TrilinearCell software_cell(GridDims, const Cell& c) { return c; }
};

template <typename Filter>
struct VolumeViewT {
  using Cell = typename Filter::Cell;

  const float* data = nullptr;
  GridDims dims{};
  GridGeometryT<float> geometry{};
  unsigned long long texture = 0;  // a CUDA texture object over the same values, where used

  HVC_HD bool present() const { return data != nullptr; }
  HVC_HD Cell cell(Vec3f u) const { return Filter::locate(dims, u); }
  // The value in a cell found on this volume's grid (or on one of the same dimensions).
  HVC_HD float sample_cell(const Cell& c) const { return Filter::read(data, texture, c); }
  HVC_HD float sample_index(Vec3f u) const { return sample_cell(cell(u)); }
  HVC_HD float sample(Vec3f world) const { return sample_index(geometry.index_from_world(world)); }

  // Gradient in world space (per bohr).
  HVC_HD Vec3f gradient(Vec3f world, GradientMethod method) const {
    return gradient_at_index(geometry.index_from_world(world), method);
  }
  HVC_HD Vec3f gradient_at_index(Vec3f u, GradientMethod method) const {
    return method == GradientMethod::kTrilinearAnalytic
               ? world_from_index_gradient(trilinear_derivative(data, trilinear_cell(dims, u)))
               : world_from_index_gradient(central_difference(u));
  }
  // The trilinear interpolant's exact gradient in a cell (from the values in memory).
  HVC_HD Vec3f gradient_in_cell(const Cell& c) const {
    return world_from_index_gradient(trilinear_derivative(data, Filter::software_cell(dims, c)));
  }
  // An index-space gradient in world space: through the transposed inverse axes,
  // d/dp = (A^-1)^T d/du.
  HVC_HD Vec3f world_from_index_gradient(Vec3f g) const {
    const Mat3<float>& m = geometry.inverse_axes;
    return {m.m[0][0] * g.x + m.m[1][0] * g.y + m.m[2][0] * g.z,
            m.m[0][1] * g.x + m.m[1][1] * g.y + m.m[2][1] * g.z,
            m.m[0][2] * g.x + m.m[1][2] * g.y + m.m[2][2] * g.z};
  }

  HVC_HD Vec3f central_difference(Vec3f u) const {
    Vec3f g;
    for (int a = 0; a < 3; ++a) {
      Vec3f lo = u, hi = u;
      lo[a] -= 1.0f;
      hi[a] += 1.0f;
      g[a] = 0.5f * (sample_index(hi) - sample_index(lo));
    }
    return g;
  }
};

using VolumeView = VolumeViewT<SoftwareFilter>;

}  // namespace hvc
