// The distance-based transfer function (optical attribute S_o), per sample, host and device.
// The geometry SDF value d (bohr, negative inside) gives the extinction: full at and just inside
// the surface, fading over the shell thickness into the interior and over a quarter bohr outside,
// so the image keeps its look when the grid or the step changes (all lengths are in bohr).
#pragma once

#include <cmath>

#include "kernels/hd.h"

namespace hvc {

struct TransferFunctionParams {
  float surface_extinction = 4.0f;  // per bohr
  float shell_thickness = 1.0f;     // bohr
  float outside_ramp = 0.25f;       // bohr
  float band_count = 0.0f;
  float colour_min = -0.1f, colour_max = 0.1f;  // ESP range of the colour map, hartree/e
};

HVC_HD inline float tf_extinction(const TransferFunctionParams& tf, float sdf) {
  if (!(sdf == sdf)) return 0.0f;  // NaN carries no matter
  if (sdf <= 0.0f) return tf.surface_extinction * std::exp(sdf / tf.shell_thickness);
  const float w = 1.0f - sdf / tf.outside_ramp;
  return w > 0.0f ? tf.surface_extinction * w : 0.0f;
}

}  // namespace hvc
