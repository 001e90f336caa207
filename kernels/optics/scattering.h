// Single scattering's phase function (the paper's eq. 2): the share of the light travelling
// along the light's direction that a sample scatters toward the eye. Henyey-Greenstein with
// asymmetry g in (-1, 1): g > 0 scatters forward (a backlit shell glows), g < 0 back toward the
// light, g = 0 evenly. Normalised to 4 pi p(theta), so that g = 0 gives 1 in every direction and
// an albedo of 1 with an isotropic phase scatters exactly what emission-absorption would emit.
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/lanes.h"

namespace hvc {

struct ScatteringParams {
  float albedo = 1.0f;   // scattered over extinguished light, [0, 1]
  float phase_g = 0.0f;  // Henyey-Greenstein asymmetry, (-1, 1)
};

// cos_theta: cosine between the light's travel and the scattered light's travel (toward the
// eye). F: float, or a packet of lanes.
template <typename F>
HVC_HD inline F henyey_greenstein(float g, F cos_theta) {
  const F denom = (1.0f + g * g) - (2.0f * g) * cos_theta;  // > 0 for |g| < 1
  return (1.0f - g * g) / (denom * lane_sqrt(denom));
}

}  // namespace hvc
