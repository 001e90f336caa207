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
#include "kernels/optics/shading.h"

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

// The transfer function as the per-sample functions below read it: its parameters'
// reciprocals and products, made once. A pre-integrated march sample would otherwise divide by
// the shell's thickness or the ramp's length some twenty times, and on the GPU a division costs
// about eight instructions where a product with a kernel parameter costs one. RenderParams
// carries one made per frame (RenderTerms); elsewhere a TransferFunctionParams converts to it at
// the call. Not a number until made, so a frame whose terms were never derived draws nothing.
struct TransferFunctionTerms {
  float extinction = NAN;       // E, per bohr
  float inverse_shell = NAN;    // 1 / T
  float inverse_ramp = NAN;     // 1 / R
  float inside_integral = NAN;  // E T / 3: the antiderivative's inside part at the surface
  float ramp_integral = NAN;    // E R / 2: the outside ramp's whole integral
  float weighted_inside = NAN;  // E T / 4
  float weighted_square = NAN;  // E (1 / R + 1 / T) / 2
  float weighted_cube = NAN;    // E / (3 R T)
  float weighted_reach = NAN;   // min(R, T)
  float flat_segment = NAN;     // 1e-3 min(R, T): below this difference of d a segment is flat
  float faint_matter = NAN;     // 1e-4 E T: below this a segment's matter is noise

  TransferFunctionTerms() = default;
  // Implicit: a TransferFunctionParams may stand wherever its terms are read.
  HVC_HD TransferFunctionTerms(const TransferFunctionParams& tf)
      : extinction(tf.surface_extinction),
        inverse_shell(1.0f / tf.shell_thickness),
        inverse_ramp(1.0f / tf.outside_ramp),
        inside_integral(tf.surface_extinction * tf.shell_thickness * (1.0f / 3.0f)),
        ramp_integral(0.5f * tf.surface_extinction * tf.outside_ramp),
        weighted_inside(0.25f * tf.surface_extinction * tf.shell_thickness),
        weighted_square(tf.surface_extinction * 0.5f *
                        (1.0f / tf.outside_ramp + 1.0f / tf.shell_thickness)),
        weighted_cube(tf.surface_extinction / (3.0f * tf.outside_ramp * tf.shell_thickness)),
        weighted_reach(tf.outside_ramp < tf.shell_thickness ? tf.outside_ramp : tf.shell_thickness),
        flat_segment(1e-3f * weighted_reach),
        faint_matter(1e-4f * tf.surface_extinction * tf.shell_thickness) {}
};

// F: float, or a packet of lanes (kernels/math/lanes.h).
template <typename F>
HVC_HD inline F tf_extinction(const TransferFunctionTerms& tf, F sdf) {
  const auto inside = sdf <= 0.0f;
  // Inside: 1 at the surface, 0 at the shell's floor, squared; outside: a linear ramp. A NaN
  // lands on the outside side with a NaN weight, which the last test turns into no matter.
  const F w = select(inside, 1.0f + sdf * tf.inverse_shell, 1.0f - sdf * tf.inverse_ramp);
  const F e = select(inside, tf.extinction * w * w, tf.extinction * w);
  return select(w > 0.0f, e, F(0.0f));
}

// shading.h's surface weight from the terms: 1 at the isosurface, 0 a shell thickness away.
template <typename F>
HVC_HD inline F tf_surface_weight(const TransferFunctionTerms& tf, F sdf) {
  return surface_weight_inverse(sdf, tf.inverse_shell);
}

// Pre-integration (Engel et al. 2001, in closed form): between two march samples the SDF is
// taken as linear in t, so a segment's optical depth is its length times the mean extinction
// over the d it crosses, (S(d_back) - S(d_front)) / (d_back - d_front), with S the transfer
// function's antiderivative. A thin peak such as the quarter-bohr outside ramp is then counted
// whole wherever the samples fall, where a point sample sees it only at some depths and draws
// rings along the shell.
//   S(d) = 0                               d <= -T
//        = E T / 3 (1 + d / T)^3           -T < d <= 0   (the squared inside falloff)
//        = E T / 3 + E R / 2 (1 - w^2)     0 < d, w = max(1 - d / R, 0)   (the linear ramp)
template <typename F>
HVC_HD inline F tf_ramp_integral(const TransferFunctionTerms& tf, F sdf) {  // d >= 0 part
  const F w = lane_max(1.0f - lane_max(sdf, F(0.0f)) * tf.inverse_ramp, F(0.0f));
  return tf.ramp_integral * (1.0f - w * w);
}
template <typename F>
HVC_HD inline F tf_extinction_integral(const TransferFunctionTerms& tf, F sdf) {
  const F w = lane_max(1.0f + lane_min(sdf, F(0.0f)) * tf.inverse_shell, F(0.0f));
  return tf.inside_integral * (w * w * w) + tf_ramp_integral(tf, sdf);
}

// The mean extinction over a segment whose SDF runs linearly from d_front to d_back. NaN at
// either end: no matter, as a point sample would give. Below TransferFunctionTerms::flat_segment
// of difference in d the difference quotient would cancel in float; there the extinction at the
// segment's middle is the mean to second order.
template <typename F>
HVC_HD inline F tf_segment_extinction(const TransferFunctionTerms& tf, F d_front, F d_back) {
  const F delta = d_back - d_front;
  const auto flat = lane_abs(delta) < tf.flat_segment;
  const F quotient = (tf_extinction_integral(tf, d_back) - tf_extinction_integral(tf, d_front)) /
                     select(flat, F(1.0f), delta);
  const F mean = select(flat, tf_extinction(tf, 0.5f * (d_front + d_back)), quotient);
  return select(mean > 0.0f, mean, F(0.0f));  // false for NaN
}

// The mean surface weight of a pre-integrated segment (shading.h's surface_weight, which
// scales the diffuse and specular terms), weighted by the extinction as the light it reflects
// is: the integral of sigma w over the integral of sigma. Both peak at the isosurface, so a
// segment that crosses it between two samples shades as the surface it holds, not as the
// fainter shell at its ends. W, the antiderivative of sigma w (m = min(R, T)):
//   W(d) = E T / 4 (1 + d_i / T)^4 + E (d_o - d_o^2 (1 / R + 1 / T) / 2 + d_o^3 / (3 R T)),
// with d_i = clamp(d, -T, 0) and d_o = clamp(d, 0, m).
template <typename F>
HVC_HD inline F tf_weighted_integral(const TransferFunctionTerms& tf, F sdf) {
  const F wi = lane_max(1.0f + lane_min(sdf, F(0.0f)) * tf.inverse_shell, F(0.0f));
  const F o = lane_min(lane_max(sdf, F(0.0f)), F(tf.weighted_reach));
  const F inside = tf.weighted_inside * (wi * wi) * (wi * wi);
  const F outside = o * (tf.extinction - o * (tf.weighted_square - o * tf.weighted_cube));
  return inside + outside;
}
template <typename F>
HVC_HD inline F tf_segment_surface_weight(const TransferFunctionTerms& tf, F d_front, F d_back) {
  const F matter = tf_extinction_integral(tf, d_back) - tf_extinction_integral(tf, d_front);
  // Little matter, or a segment along a level set: the quotient of two small differences of
  // rounded integrals would be noise; the weight at the middle is the mean there.
  const auto faint =
      (lane_abs(matter) < tf.faint_matter) | (lane_abs(d_back - d_front) < tf.flat_segment);
  const F mean = (tf_weighted_integral(tf, d_back) - tf_weighted_integral(tf, d_front)) /
                 select(faint, F(1.0f), matter);
  const F at_mid = tf_surface_weight(tf, 0.5f * (d_front + d_back));
  const F w = select(faint, at_mid, mean);
  return select(w > 0.0f, lane_min(w, F(1.0f)), F(0.0f));  // NaN: no surface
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
HVC_HD inline F highlighted_extinction(const TransferFunctionTerms& tf, F sigma, F sdf,
                                       F highlight) {
  return select(sdf < 0.0f, tf.extinction * highlight, sigma);
}

// The segment's mean extinction where the highlight shapes the inside: outside the surface the
// ramp in closed form as above; inside, E o_h has no closed antiderivative in the printed form,
// so the part of the segment under the surface is integrated in d by the midpoint rule over
// kHighlightSubsamples points (transfer-function evaluations only, no volume samples).
constexpr int kHighlightSubsamples = 4;
template <typename F>
HVC_HD inline F highlighted_segment_extinction(const TransferFunctionTerms& tf,
                                               const HighlightShape& shape, F d_front, F d_back) {
  const F lo = lane_min(d_front, d_back), hi = lane_max(d_front, d_back);
  const F width = hi - lo;
  const auto flat = width < tf.flat_segment;
  const F outside = tf_ramp_integral(tf, hi) - tf_ramp_integral(tf, lo);
  const F in_lo = lane_min(lo, F(0.0f));
  const F part = (lane_min(hi, F(0.0f)) - in_lo) * (1.0f / kHighlightSubsamples);
  F inside(0.0f);
  for (int k = 0; k < kHighlightSubsamples; ++k) {
    inside = inside + highlight_coefficient(shape, in_lo + (float(k) + 0.5f) * part);
  }
  inside = inside * (tf.extinction * part);
  const F mid = 0.5f * (d_front + d_back);
  const F at_mid =
      highlighted_extinction(tf, tf_extinction(tf, mid), mid, highlight_coefficient(shape, mid));
  const F mean = select(flat, at_mid, (outside + inside) / select(flat, F(1.0f), width));
  return select(mean > 0.0f, mean, F(0.0f));
}

}  // namespace hvc
