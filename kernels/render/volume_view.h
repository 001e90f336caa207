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
  template <typename T>
  HVC_HD static TrilinearCellT<T> locate(GridDims d, Vec3<T> u) {
    return trilinear_cell(d, u);
  }
  template <typename T>
  HVC_HD static T read(const float* data, unsigned long long, const TrilinearCellT<T>& c) {
    return trilinear_value(data, c);
  }
  template <typename T>
  HVC_HD static const TrilinearCellT<T>& software_cell(GridDims, const TrilinearCellT<T>& c) {
    return c;
  }
  // The corners read once for the value and the interpolant's derivative.
  template <typename T>
  HVC_HD static TrilinearCorners<T> corners(const float* data, const TrilinearCellT<T>& c) {
    return trilinear_corners(data, c);
  }
  template <typename T>
  HVC_HD static T read_corners(const float*, unsigned long long, const TrilinearCellT<T>& c,
                               const TrilinearCorners<T>& k) {
    return trilinear_value(k, c);
  }
  template <typename T>
  HVC_HD static Vec3<T> derivative(const float*, GridDims, const TrilinearCellT<T>& c,
                                   const TrilinearCorners<T>& k) {
    return trilinear_derivative(k, c);
  }
};

// Positions and values are per lane of F (kernels/math/lanes.h): float for one ray, a packet
// of rays on the CPU's SIMD path.
template <typename Filter>
struct VolumeViewT {
  using Cell = typename Filter::Cell;

  const float* data = nullptr;
  GridDims dims{};
  GridGeometryT<float> geometry{};
  unsigned long long texture = 0;  // a CUDA texture object over the same values, where used

  HVC_HD bool present() const { return data != nullptr; }
  template <typename F>
  HVC_HD auto cell(Vec3<F> u) const {
    return Filter::locate(dims, u);
  }
  // The value in a cell found on this volume's grid (or on one of the same dimensions).
  template <typename C>
  HVC_HD auto sample_cell(const C& c) const {
    return Filter::read(data, texture, c);
  }
  template <typename F>
  HVC_HD F sample_index(Vec3<F> u) const {
    return sample_cell(cell(u));
  }
  template <typename F>
  HVC_HD F sample(Vec3<F> world) const {
    return sample_index(geometry.index_from_world(world));
  }

  // Gradient in world space (per bohr).
  template <typename F>
  HVC_HD Vec3<F> gradient(Vec3<F> world, GradientMethod method) const {
    return gradient_at_index(geometry.index_from_world(world), method);
  }
  template <typename F>
  HVC_HD Vec3<F> gradient_at_index(Vec3<F> u, GradientMethod method) const {
    return method == GradientMethod::kTrilinearAnalytic
               ? world_from_index_gradient(trilinear_derivative(data, trilinear_cell(dims, u)))
               : world_from_index_gradient(central_difference(u));
  }
  // The trilinear interpolant's exact gradient in a cell (from the values in memory).
  template <typename C>
  HVC_HD auto gradient_in_cell(const C& c) const {
    return world_from_index_gradient(trilinear_derivative(data, Filter::software_cell(dims, c)));
  }
  // A cell read once for both its value and its gradient: the filter's corners (the software
  // filter's eight values; nothing for a hardware filter, whose derivative reads memory).
  template <typename C>
  HVC_HD auto corners(const C& c) const {
    return Filter::corners(data, c);
  }
  template <typename C, typename K>
  HVC_HD auto sample_corners(const C& c, const K& k) const {
    return Filter::read_corners(data, texture, c, k);
  }
  template <typename C, typename K>
  HVC_HD auto gradient_in_cell(const C& c, const K& k) const {
    return world_from_index_gradient(Filter::derivative(data, dims, c, k));
  }
  // An index-space gradient in world space: through the transposed inverse axes,
  // d/dp = (A^-1)^T d/du.
  template <typename F>
  HVC_HD Vec3<F> world_from_index_gradient(Vec3<F> g) const {
    const Mat3<float>& m = geometry.inverse_axes;
    return {m.m[0][0] * g.x + m.m[1][0] * g.y + m.m[2][0] * g.z,
            m.m[0][1] * g.x + m.m[1][1] * g.y + m.m[2][1] * g.z,
            m.m[0][2] * g.x + m.m[1][2] * g.y + m.m[2][2] * g.z};
  }

  template <typename F>
  HVC_HD Vec3<F> central_difference(Vec3<F> u) const {
    Vec3<F> g;
    for (int a = 0; a < 3; ++a) {
      Vec3<F> lo = u, hi = u;
      lo[a] = lo[a] - 1.0f;
      hi[a] = hi[a] + 1.0f;
      g[a] = 0.5f * (sample_index(hi) - sample_index(lo));
    }
    return g;
  }
};

using VolumeView = VolumeViewT<SoftwareFilter>;

}  // namespace hvc
