// The diverging colour map of the transfer function: the colour field's value over
// [value_min, value_max] runs red (negative end) through near-white (the midpoint) to blue
// (positive end), as ESP maps are usually drawn. Values outside the range clamp; NaN maps to the
// midpoint, so a singular ESP sample never poisons a pixel.
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

HVC_HD inline Vec3f diverging_colour(float value, float value_min, float value_max) {
  const float mid = 0.5f * (value_min + value_max);
  const float half = 0.5f * (value_max - value_min);
  float s = half > 0.0f ? (value - mid) / half : 0.0f;  // [-1, 1]
  if (!(s == s)) s = 0.0f;
  s = fminf(fmaxf(s, -1.0f), 1.0f);
  const Vec3f white{0.92f, 0.92f, 0.92f};
  const Vec3f red{0.80f, 0.10f, 0.08f}, blue{0.10f, 0.25f, 0.85f};
  return s < 0.0f ? lerp(white, red, -s) : lerp(white, blue, s);
}

}  // namespace hvc
