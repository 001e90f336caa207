// Light transmittance toward a directional light, by one sweep of slices across the volume.
// The sweep runs along the index axis on which the light travels fastest; each voxel reads the
// previous slice where its ray toward the light crosses it (bilinear), so any light direction costs
// one pass over the volume, as an axis-aligned sweep does, instead of a shadow ray per voxel.
//   T(x) = T(x + du) * exp(-(sigma(x) + sigma(x + du)) / 2 * |du|_world)
#pragma once

#include <cmath>

#include "kernels/field/grid_index.h"
#include "kernels/field/trilinear.h"
#include "kernels/hd.h"

namespace hvc {

struct LightSweep {
  int axis = 0;              // the index axis swept along
  int first_slice = 0;       // the slice the light enters through
  int step = 1;              // +1 or -1: direction of the sweep in slices
  Vec3f du{};                // index-space step toward the light (du[axis] = -step)
  float step_length = 0.0f;  // |du| in world units, bohr
};

HVC_HD inline VoxelCoord sweep_voxel(const LightSweep& s, int slice, int a, int b) {
  if (s.axis == 0) return {slice, a, b};
  if (s.axis == 1) return {a, slice, b};
  return {a, b, slice};
}

// One voxel of slice `slice`; (a, b) index the two other axes in order.
HVC_HD inline void light_sweep_voxel(const float* sigma, float* transmittance, GridDims d,
                                     const LightSweep& s, int slice, int a, int b) {
  const VoxelCoord v = sweep_voxel(s, slice, a, b);
  const std::size_t idx = voxel_index(d, v.i, v.j, v.k);
  if (slice == s.first_slice) {
    transmittance[idx] = 1.0f;
    return;
  }
  const Vec3f x{float(v.i), float(v.j), float(v.k)};
  const Vec3f u = x + s.du;
  // Where the step toward the light leaves the grid through a side, the light enters there:
  // only the fraction of the step inside the grid attenuates it.
  float inside = 1.0f;
  for (int axis = 0; axis < 3; ++axis) {
    const float hi = float(d[axis] - 1);
    if (u[axis] < 0.0f) inside = fminf(inside, x[axis] / -s.du[axis]);
    if (u[axis] > hi) inside = fminf(inside, (hi - x[axis]) / s.du[axis]);
  }
  if (inside < 1.0f) {
    transmittance[idx] = std::exp(-sigma[idx] * inside * s.step_length);
    return;
  }
  const float t_prev = sample_trilinear(transmittance, d, u);
  const float s_prev = sample_trilinear(sigma, d, u);
  const float tau = 0.5f * (sigma[idx] + s_prev) * s.step_length;
  transmittance[idx] = t_prev * std::exp(-tau);
}

}  // namespace hvc

namespace hvc {

// Plans the sweep for light travelling along `direction` (world). Returns false for a zero or
// non-finite direction.
inline bool plan_light_sweep(const GridGeometryT<float>& geom, GridDims d, Vec3f direction,
                             LightSweep& out) {
  const Vec3f u = geom.inverse_axes * direction;  // direction in index space
  int axis = 0;
  for (int a = 1; a < 3; ++a) {
    if (std::fabs(u[a]) > std::fabs(u[axis])) axis = a;
  }
  if (!(std::fabs(u[axis]) > 0.0f) || !std::isfinite(u[axis])) return false;
  out.axis = axis;
  out.step = u[axis] > 0.0f ? 1 : -1;
  out.first_slice = out.step > 0 ? 0 : d[axis] - 1;
  const float inv = 1.0f / std::fabs(u[axis]);
  out.du = Vec3f{-u.x * inv, -u.y * inv, -u.z * inv};
  out.step_length = length(geom.axes * out.du);
  return true;
}

}  // namespace hvc
