// The distance-based transfer function (optical attribute S_o), per sample, host and device.
// The geometry SDF value d (bohr, negative inside) gives the extinction: full at the surface,
// fading smoothly to zero over the shell thickness into the interior and over a quarter bohr
// outside, so the image keeps its look when the grid or the step changes (all lengths in bohr).
// The support is compact on both sides: the renderer sphere traces through empty space outside
// and through the hollow interior alike, and only marches the shell.
// The isosurface highlight puts f bright bands over the shell (see highlight_coefficient).
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/sin_pi.h"

namespace hvc {

enum class HighlightFormula : int {
  kBanded = 0,   // o_0^(u) * |sin(u * pi * f)|: f bands over the shell (our reading)
  kPrinted = 1,  // o_0^(u) * |u * pi * f|: the formula as printed in the paper
};

struct TransferFunctionParams {
  float surface_extinction = 4.0f;  // per bohr
  float shell_thickness = 1.0f;     // bohr
  float outside_ramp = 0.25f;       // bohr
  float band_count = 0.0f;
  float colour_min = -0.1f, colour_max = 0.1f;  // ESP range of the colour map, hartree/e
  // Highlight: o_0, the threshold above which a band is shaded as a surface, and the formula.
  float highlight_base = 0.6f;
  float highlight_threshold = 0.5f;
  float highlight_gain = 1.0f;  // a band's extra extinction, in units of surface_extinction
  HighlightFormula highlight_formula = HighlightFormula::kBanded;
};

HVC_HD inline float tf_extinction(const TransferFunctionParams& tf, float sdf) {
  if (!(sdf == sdf)) return 0.0f;  // NaN carries no matter
  if (sdf <= 0.0f) {
    const float w = 1.0f + sdf / tf.shell_thickness;  // 1 at the surface, 0 at the shell's floor
    return w > 0.0f ? tf.surface_extinction * w * w : 0.0f;
  }
  const float w = 1.0f - sdf / tf.outside_ramp;
  return w > 0.0f ? tf.surface_extinction * w : 0.0f;
}

// The SDF values beyond which the transfer function is empty (extinction exactly zero): outside
// the surface and inside it. Empty-space skipping may skip to these.
HVC_HD inline float tf_support_outside(const TransferFunctionParams& tf) { return tf.outside_ramp; }
HVC_HD inline float tf_support_inside(const TransferFunctionParams& tf) {
  return tf.shell_thickness;
}

// The highlight's constants, derived once per ray: the fade as a power of two, so that a sample
// pays one exp2 and no pow.
struct HighlightShape {
  float log2_fade = 0.0f;      // log2(o_0)
  float band_count = 0.0f;     // f
  float inverse_shell = 1.0f;  // 1 / shell thickness
  HighlightFormula formula = HighlightFormula::kBanded;
};

HVC_HD inline HighlightShape highlight_shape(const TransferFunctionParams& tf) {
  return {std::log2(tf.highlight_base), tf.band_count, 1.0f / tf.shell_thickness,
          tf.highlight_formula};
}

// The highlight coefficient o_h in [0, 1] at SDF value d: u = depth into the shell over its
// thickness, d/d_max of the paper. Zero outside the surface and beyond the shell.
HVC_HD inline float highlight_coefficient(const HighlightShape& shape, float sdf) {
  if (!(sdf < 0.0f) || shape.band_count <= 0.0f) return 0.0f;
  const float u = -sdf * shape.inverse_shell;
  if (u >= 1.0f) return 0.0f;
  const float fade = std::exp2(u * shape.log2_fade);  // o_0^u
  const float bands = u * shape.band_count;           // the phase over pi
  const float wave =
      shape.formula == HighlightFormula::kBanded ? abs_sin_pi(bands) : bands * 3.14159265f;
  const float o = fade * wave;
  return o < 1.0f ? o : 1.0f;
}

HVC_HD inline float highlight_coefficient(const TransferFunctionParams& tf, float sdf) {
  return highlight_coefficient(highlight_shape(tf), sdf);
}

}  // namespace hvc
