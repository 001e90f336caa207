// Front-to-back compositing of the discretised volume rendering integral (eq. 1 of the paper).
// A sample's opacity comes from extinction and step length, alpha = 1 - exp(-sigma dt), so it
// is corrected for the step by construction and stays in [0, 1] for any step (no sigma * dt
// that exceeds one, no division).
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/lanes.h"
#include "kernels/math/vec3.h"

namespace hvc {

// F: float, or a packet of lanes (kernels/math/lanes.h).
template <typename F>
HVC_HD inline F step_opacity(F extinction, F step) {
  const F x = extinction * step;
  const auto matter = x > 0.0f;  // zero, negative or NaN: transparent
  // Small x: the series of 1 - exp(-x) to x^4 (relative error below x^4 / 120, 1.3e-7 at the
  // switch), where 1 - exp(-x) would cancel to zero. Above it 1 - exp(-x) loses at most 1e-6
  // relatively, and exp costs a third of expm1 in the renderer's innermost loop.
  const auto small = x < 0.0625f;
  F alpha = x * (1.0f - x * (0.5f - x * (1.0f / 6.0f - x * (1.0f / 24.0f))));
  if (any(matter & !small)) alpha = select(small, alpha, 1.0f - lane_exp(-x));
  return select(matter, alpha, F(0.0f));
}

// The uncorrected opacity sigma * dt (clamped to [0, 1]): what a marcher without opacity
// correction uses. Kept for the accuracy report, which shows what it costs in error.
template <typename F>
HVC_HD inline F step_opacity_linear(F extinction, F step) {
  const F x = extinction * step;
  return select(x > 0.0f, lane_min(x, F(1.0f)), F(0.0f));
}

// Where in a segment of optical depth tau its light comes from, as a fraction of its length
// from the front: the centroid of the attenuated weight exp(-tau x) over x in [0, 1],
// g = 1 / tau - 1 / (e^tau - 1). 1/2 for a thin segment; toward the front (1 / tau) for a thick
// one, whose back the front hides. Pre-integration interpolates a segment's colour between its
// ends' at g. Below tau = 0.05 the series 1/2 - tau / 12 (error below tau^3 / 720).
template <typename F>
HVC_HD inline F segment_light_centroid(F tau) {
  const auto thin = tau < 0.05f;
  F g = 0.5f - tau * (1.0f / 12.0f);
  if (any(!thin)) {
    const F safe = select(thin, F(1.0f), tau);
    g = select(thin, g, 1.0f / safe - 1.0f / (lane_exp(safe) - 1.0f));
  }
  return g;
}

// Accumulates in double: with steps of 1e-4 voxel a ray composites a million samples, and a
// float transmittance multiplied by (1 - 2e-6) that often drifts by 3 % (each factor rounds by
// up to 3e-8). Four FP64 operations a sample cost nothing next to the trilinear fetches.
// F: float, or a packet of lanes accumulated in as many double lanes.
template <typename F>
struct AccumulatorT {
  using Wide = lane_wide_t<F>;
  Vec3<Wide> colour_sum{Wide(0.0), Wide(0.0), Wide(0.0)};
  Wide transmittance = Wide(1.0);

  // Adds a sample of opacity alpha emitting `c` (premultiplied by nothing: c is the colour).
  // A lane with alpha 0 is left as it was.
  HVC_HD void add(Vec3<F> c, F alpha) {
    const Wide a = lane_widen(alpha);
    const Wide w = transmittance * a;
    colour_sum =
        colour_sum + Vec3<Wide>{lane_widen(c.x) * w, lane_widen(c.y) * w, lane_widen(c.z) * w};
    transmittance = transmittance * (1.0 - a);
  }
  HVC_HD auto opaque(float termination) const { return transmittance <= double(termination); }
  HVC_HD Vec3<F> colour() const {
    return {lane_narrow(colour_sum.x), lane_narrow(colour_sum.y), lane_narrow(colour_sum.z)};
  }
};
using Accumulator = AccumulatorT<float>;

}  // namespace hvc
