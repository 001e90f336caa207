// Front-to-back compositing of the discretised volume rendering integral (eq. 1 of the paper).
// A sample's opacity comes from extinction and step length, alpha = 1 - exp(-sigma dt), so it
// is corrected for the step by construction and stays in [0, 1] for any step (no sigma * dt
// that exceeds one, no division).
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

HVC_HD inline float step_opacity(float extinction, float step) {
  const float x = extinction * step;
  if (!(x > 0.0f)) return 0.0f;  // zero, negative or NaN: transparent
  // -expm1 keeps precision for tiny steps, where 1 - exp(-x) would round to zero.
  const float a = -std::expm1(-x);
  return a < 1.0f ? a : 1.0f;
}

struct Accumulator {
  Vec3f colour{0, 0, 0};
  float transmittance = 1.0f;

  // Adds a sample of opacity alpha emitting `c` (premultiplied by nothing: c is the colour).
  HVC_HD void add(Vec3f c, float alpha) {
    colour = colour + c * (transmittance * alpha);
    transmittance *= 1.0f - alpha;
  }
  HVC_HD bool opaque(float termination) const { return transmittance <= termination; }
};

}  // namespace hvc
