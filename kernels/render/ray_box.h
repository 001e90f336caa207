// Where a ray crosses a grid's bounds: the parallelepiped origin + axes * [0, n-1]^3, which may
// be non-orthogonal. The ray goes to index space, where the box is axis-aligned, and meets the
// slabs there; the ray parameter t is the same in both spaces because the map is affine.
// Robust by construction: a zero direction component is handled as "inside the slab or not"
// instead of by dividing (0 * inf = NaN, which fmin/fmax would silently drop), so rays parallel
// to an axis, lying exactly in a face plane, or starting inside the box get the right span.
#pragma once

#include <cmath>

#include "kernels/field/grid_geometry.h"
#include "kernels/field/grid_index.h"
#include "kernels/hd.h"
#include "kernels/render/camera.h"

namespace hvc {

struct RaySpan {
  float t_enter = 0.0f, t_exit = -1.0f;
  HVC_HD bool hit() const { return t_exit >= t_enter; }
};

// The span of t >= t_min inside the box [0, hi]^3 in index space (closed: a ray along a face is
// inside). No hit: t_exit < t_enter.
HVC_HD inline RaySpan ray_index_box_span(Vec3f o, Vec3f d, Vec3f hi, float t_min) {
  float t0 = t_min, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0f) {
      if (o[a] < 0.0f || o[a] > hi[a]) return {0.0f, -1.0f};
      continue;
    }
    const float inv = 1.0f / d[a];
    float ta = (0.0f - o[a]) * inv, tb = (hi[a] - o[a]) * inv;
    if (ta > tb) {
      const float s = ta;
      ta = tb;
      tb = s;
    }
    t0 = ta > t0 ? ta : t0;
    t1 = tb < t1 ? tb : t1;
  }
  if (!(t1 >= t0)) return {0.0f, -1.0f};  // also false for NaN
  return {t0, t1};
}

HVC_HD inline RaySpan ray_grid_span(const GridGeometryT<float>& g, GridDims dims, const Ray& ray,
                                    float t_min) {
  const Vec3f o = g.index_from_world(ray.origin);
  const Vec3f d = g.inverse_axes * ray.direction;
  const Vec3f hi{float(dims.nx - 1), float(dims.ny - 1), float(dims.nz - 1)};
  return ray_index_box_span(o, d, hi, t_min);
}

}  // namespace hvc
