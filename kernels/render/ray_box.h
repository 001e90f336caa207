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

// An axis-aligned box in a grid's index space, closed. The default is unbounded (it holds every
// point); lo > hi on an axis makes it empty.
struct IndexBox {
  Vec3f lo{-INFINITY, -INFINITY, -INFINITY};
  Vec3f hi{INFINITY, INFINITY, INFINITY};
  HVC_HD bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
};

// The box of a grid's points, [0, n-1] per axis.
HVC_HD inline IndexBox grid_index_box(GridDims dims) {
  return {{0.0f, 0.0f, 0.0f}, {float(dims.nx - 1), float(dims.ny - 1), float(dims.nz - 1)}};
}

// The span of t >= t_min inside `box` for the index-space ray o + t d (closed: a ray along a face
// is inside). No hit: t_exit < t_enter. Infinite bounds give infinite slab ends, never NaN.
HVC_HD inline RaySpan ray_index_box_span(Vec3f o, Vec3f d, const IndexBox& box, float t_min) {
  if (box.empty()) return {0.0f, -1.0f};
  float t0 = t_min, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0f) {
      if (o[a] < box.lo[a] || o[a] > box.hi[a]) return {0.0f, -1.0f};
      continue;
    }
    const float inv = 1.0f / d[a];
    float ta = (box.lo[a] - o[a]) * inv, tb = (box.hi[a] - o[a]) * inv;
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

// The part of `span` (of the same index-space ray) that lies in `box`.
HVC_HD inline RaySpan clip_span(RaySpan span, Vec3f o, Vec3f d, const IndexBox& box) {
  if (!span.hit()) return span;
  RaySpan s = ray_index_box_span(o, d, box, span.t_enter);
  if (s.t_exit > span.t_exit) s.t_exit = span.t_exit;
  return s;
}

HVC_HD inline RaySpan ray_grid_span(const GridGeometryT<float>& g, GridDims dims, const Ray& ray,
                                    float t_min) {
  return ray_index_box_span(g.index_from_world(ray.origin), g.inverse_axes * ray.direction,
                            grid_index_box(dims), t_min);
}

}  // namespace hvc
