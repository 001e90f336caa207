// |sin(pi x)| without a libm call, for the per-sample highlight bands: the argument reduced to
// the nearest half period exactly (floor and subtraction are exact in float), then an odd
// polynomial on [0, 1/2]. Absolute error below 2e-7 (two float ulps at 1) for |x| < 2^22; libm's
// sinf would first reduce pi x, which costs more than the band it draws.
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/lanes.h"

namespace hvc {

// F: float, or a packet of lanes (kernels/math/lanes.h).
template <typename F>
HVC_HD inline F abs_sin_pi(F x) {
  F r = lane_abs(x);
  r = r - lane_floor(r);              // [0, 1): |sin(pi x)| has period 1
  r = select(r > 0.5f, 1.0f - r, r);  // symmetric about 1/2
  // sin(pi r) by its Taylor series to r^11: the remainder at r = 1/2 is (pi/2)^13 / 13! < 6e-8.
  const F p = 3.14159265f * r;
  const F p2 = p * p;
  const F s =
      1.0f - p2 * (1.0f / 6.0f -
                   p2 * (1.0f / 120.0f - p2 * (1.0f / 5040.0f - p2 * (1.0f / 362880.0f -
                                                                      p2 * (1.0f / 39916800.0f)))));
  return p * s;
}

}  // namespace hvc
