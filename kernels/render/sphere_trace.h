// Sphere tracing against a signed distance volume: step by the distance itself, which a
// 1-Lipschitz SDF guarantees cannot pass through the surface. A hit is declared within `epsilon`
// (bohr) of the zero set. A ray that starts inside (negative distance) first walks out by |d|,
// so a camera inside an atom sphere sees the scene from there instead of a wall.
#pragma once

#include "kernels/hd.h"
#include "kernels/render/camera.h"
#include "kernels/render/volume_view.h"

namespace hvc {

struct SurfaceHit {
  bool hit = false;
  float t = 0.0f;
  int samples = 0;  // trilinear samples taken
};

template <typename View>
HVC_HD inline SurfaceHit sphere_trace(const View& sdf, const Ray& ray, float t_begin, float t_end,
                                      float epsilon) {
  SurfaceHit r;
  float t = t_begin;
  bool leaving = true;  // until the first non-negative distance
  while (t <= t_end) {
    const float d = sdf.sample(ray.origin + ray.direction * t);
    ++r.samples;
    if (leaving) {
      if (d < 0.0f) {
        t += -d > epsilon ? -d : epsilon;
        continue;
      }
      leaving = false;
      if (t > t_begin && d < epsilon) {  // just crossed out of the inside: not a front face
        t += epsilon;
        continue;
      }
    }
    if (d < epsilon) {
      r.hit = true;
      r.t = t;
      return r;
    }
    t += d;
  }
  return r;
}

}  // namespace hvc
