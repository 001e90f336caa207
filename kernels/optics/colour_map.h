// The diverging colour map of the transfer function: the colour field's value over
// [value_min, value_max] runs red (negative end) through near-white (the midpoint) to blue
// (positive end), as ESP maps are usually drawn. Values outside the range clamp; NaN maps to the
// midpoint, so a singular ESP sample never poisons a pixel.
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/lanes.h"
#include "kernels/math/vec3.h"

namespace hvc {

// The map's range as a sample reads it: its middle and the reciprocal of its half width (0 for
// an empty range, which maps everything to the middle's colour), made once per frame.
struct ColourScale {
  float mid = 0.0f, inverse_half = 0.0f;
};
HVC_HD inline ColourScale colour_scale(float value_min, float value_max) {
  const float half = 0.5f * (value_max - value_min);
  return {0.5f * (value_min + value_max), half > 0.0f ? 1.0f / half : 0.0f};
}

// F: float, or a packet of lanes (kernels/math/lanes.h).
template <typename F>
HVC_HD inline Vec3<F> diverging_colour(const ColourScale& scale, F value) {
  F s = (value - scale.mid) * scale.inverse_half;  // [-1, 1]; NaN where value is not finite
  s = select(s == s, s, F(0.0f));
  s = lane_min(lane_max(s, F(-1.0f)), F(1.0f));
  const Vec3<F> white = broadcast<F>(Vec3f{0.92f, 0.92f, 0.92f});
  const Vec3<F> red = broadcast<F>(Vec3f{0.80f, 0.10f, 0.08f});
  const Vec3<F> blue = broadcast<F>(Vec3f{0.10f, 0.25f, 0.85f});
  const auto negative = s < 0.0f;
  return lerp(white, select(negative, red, blue), select(negative, -s, s));
}
template <typename F>
HVC_HD inline Vec3<F> diverging_colour(F value, float value_min, float value_max) {
  return diverging_colour(colour_scale(value_min, value_max), value);
}

}  // namespace hvc
