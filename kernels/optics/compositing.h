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
  // Small x: the series of 1 - exp(-x) to x^4 (relative error below x^4 / 120, 1.3e-7 at the
  // switch), where 1 - exp(-x) would cancel to zero. Above it 1 - exp(-x) loses at most 1e-6
  // relatively, and exp costs a third of expm1 in the renderer's innermost loop.
  if (x < 0.0625f) return x * (1.0f - x * (0.5f - x * (1.0f / 6.0f - x * (1.0f / 24.0f))));
  return 1.0f - std::exp(-x);
}

// The uncorrected opacity sigma * dt (clamped to [0, 1]): what a marcher without opacity
// correction uses. Kept for the accuracy report, which shows what it costs in error.
HVC_HD inline float step_opacity_linear(float extinction, float step) {
  const float x = extinction * step;
  if (!(x > 0.0f)) return 0.0f;
  return x < 1.0f ? x : 1.0f;
}

// Accumulates in double: with steps of 1e-4 voxel a ray composites a million samples, and a
// float transmittance multiplied by (1 - 2e-6) that often drifts by 3 % (each factor rounds by
// up to 3e-8). Four FP64 operations a sample cost nothing next to the trilinear fetches.
struct Accumulator {
  Vec3<double> colour_sum{0, 0, 0};
  double transmittance = 1.0;

  // Adds a sample of opacity alpha emitting `c` (premultiplied by nothing: c is the colour).
  HVC_HD void add(Vec3f c, float alpha) {
    const double w = transmittance * double(alpha);
    colour_sum = colour_sum + vec_cast<double>(c) * w;
    transmittance *= 1.0 - double(alpha);
  }
  HVC_HD bool opaque(float termination) const { return transmittance <= double(termination); }
  HVC_HD Vec3f colour() const { return vec_cast<float>(colour_sum); }
};

}  // namespace hvc
