// The distance-based transfer function (optical attribute S_o), per sample, host and device.
// The geometry SDF value d (bohr, negative inside) gives the extinction: full at the surface,
// fading smoothly to zero over the shell thickness into the interior and over a quarter bohr
// outside, so the image keeps its look when the grid or the step changes (all lengths in bohr).
// The support is compact on both sides: the renderer sphere traces through empty space outside
// and through the hollow interior alike, and only marches the shell.
// The isosurface highlight puts f bands over the shell (see highlight_coefficient) and shapes the
// opacity there: inside the surface it is o_h times the surface's (highlighted_extinction).
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/lanes.h"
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
  // Highlight: o_0, the threshold above which a band is shaded as a surface, d_max (the depth
  // over which the bands lie, bohr, at most the shell's thickness; 0: the shell's thickness) and
  // the formula.
  float highlight_base = 0.6f;
  float highlight_threshold = 0.5f;
  float highlight_depth = 0.0f;
  HighlightFormula highlight_formula = HighlightFormula::kBanded;
};

// F: float, or a packet of lanes (kernels/math/lanes.h).
template <typename F>
HVC_HD inline F tf_extinction(const TransferFunctionParams& tf, F sdf) {
  const auto inside = sdf <= 0.0f;
  // Inside: 1 at the surface, 0 at the shell's floor, squared; outside: a linear ramp. A NaN
  // lands on the outside side with a NaN weight, which the last test turns into no matter.
  const F w = select(inside, 1.0f + sdf / tf.shell_thickness, 1.0f - sdf / tf.outside_ramp);
  const F e = select(inside, tf.surface_extinction * w * w, tf.surface_extinction * w);
  return select(w > 0.0f, e, F(0.0f));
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
  const float d_max = tf.highlight_depth > 0.0f ? tf.highlight_depth : tf.shell_thickness;
  return {std::log2(tf.highlight_base), tf.band_count, 1.0f / d_max, tf.highlight_formula};
}

// The highlight coefficient o_h in [0, 1] at SDF value d: u = depth into the shell over d_max,
// d/d_max of the paper. Zero outside the surface and below d_max.
template <typename F>
HVC_HD inline F highlight_coefficient(const HighlightShape& shape, F sdf) {
  const F u = -sdf * shape.inverse_shell;
  const auto in_shell = (sdf < 0.0f) & (u < 1.0f);  // false for NaN
  if (shape.band_count <= 0.0f || !any(in_shell)) return F(0.0f);
  const F fade = lane_exp2(u * shape.log2_fade);  // o_0^u
  const F bands = u * shape.band_count;           // the phase over pi
  const F wave =
      shape.formula == HighlightFormula::kBanded ? abs_sin_pi(bands) : bands * 3.14159265f;
  return select(in_shell, lane_min(fade * wave, F(1.0f)), F(0.0f));
}

HVC_HD inline float highlight_coefficient(const TransferFunctionParams& tf, float sdf) {
  return highlight_coefficient(highlight_shape(tf), sdf);
}

// The extinction where the highlight is on: inside the surface the transfer function's opacity
// is shaped by o_h, sigma = surface_extinction * o_h, so the shell shows as f nested isosurfaces
// with clear space between them (the paper's highlight); outside the surface the ramp stays.
template <typename F>
HVC_HD inline F highlighted_extinction(const TransferFunctionParams& tf, F sigma, F sdf,
                                       F highlight) {
  return select(sdf < 0.0f, tf.surface_extinction * highlight, sigma);
}

}  // namespace hvc
