// The transfer function's pieces: the diverging colour map, the isosurface highlight bands,
// safe normals and Blinn-Phong shading never produce NaN or out-of-range values; the paper's
// eq. 4 terms, the phase of single scattering and the highlight's shaping of the opacity; the
// pre-integrated segment extinction equals the transfer function's mean over the segment.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "kernels/optics/colour_map.h"
#include "kernels/optics/scattering.h"
#include "kernels/optics/shading.h"
#include "kernels/optics/transfer_function.h"

namespace hvc {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(DivergingColour, NegativeIsRedPositiveIsBlueAndExtremesClamp) {
  const Vec3f neg = diverging_colour(-0.05f, -0.05f, 0.05f);
  const Vec3f pos = diverging_colour(0.05f, -0.05f, 0.05f);
  EXPECT_GT(neg.x, neg.z);
  EXPECT_GT(pos.z, pos.x);
  // The ESP at a nucleus is huge (Coulomb singularity): clamps to the end colour.
  const Vec3f nucleus = diverging_colour(1e30f, -0.05f, 0.05f);
  EXPECT_FLOAT_EQ(nucleus.z, pos.z);
  const Vec3f inf = diverging_colour(std::numeric_limits<float>::infinity(), -0.05f, 0.05f);
  EXPECT_FLOAT_EQ(inf.z, pos.z);
}

TEST(DivergingColour, NanMapsToTheMidpointColour) {
  const Vec3f c = diverging_colour(kNaN, -0.05f, 0.05f);
  const Vec3f mid = diverging_colour(0.0f, -0.05f, 0.05f);
  EXPECT_EQ(c.x, mid.x);
  EXPECT_EQ(c.z, mid.z);
}

TEST(Highlight, BandedFormulaGivesBandCountPeaksOverTheShell) {
  TransferFunctionParams tf;
  tf.band_count = 4;
  int peaks = 0;
  float prev2 = 0, prev1 = 0;
  for (int i = 0; i <= 1000; ++i) {
    const float h = highlight_coefficient(tf, -float(i) / 1000.0f * tf.shell_thickness);
    EXPECT_GE(h, 0.0f);
    EXPECT_LE(h, 1.0f);
    if (i >= 2 && prev1 > prev2 && prev1 >= h) ++peaks;
    prev2 = prev1;
    prev1 = h;
  }
  EXPECT_EQ(peaks, 4);
}

TEST(Highlight, ZeroOutsideTheSurfaceBeyondTheShellAndWithoutBands) {
  TransferFunctionParams tf;
  tf.band_count = 3;
  EXPECT_EQ(highlight_coefficient(tf, 0.2f), 0.0f);
  EXPECT_EQ(highlight_coefficient(tf, -2.0f * tf.shell_thickness), 0.0f);
  EXPECT_EQ(highlight_coefficient(tf, kNaN), 0.0f);
  tf.band_count = 0;
  EXPECT_EQ(highlight_coefficient(tf, -0.3f), 0.0f);
}

TEST(Highlight, EqualsTheFadedSineBandsOfItsDefinition) {
  // o_0^u |sin(u pi f)|, evaluated without pow or sin per sample.
  TransferFunctionParams tf;
  tf.band_count = 4;
  tf.shell_thickness = 0.8f;
  for (int i = 1; i < 1000; ++i) {
    const float u = float(i) / 1000.0f;
    const float expected =
        std::pow(tf.highlight_base, u) * std::fabs(std::sin(u * 3.14159265f * 4));
    EXPECT_NEAR(highlight_coefficient(tf, -u * tf.shell_thickness), expected, 1e-6f) << u;
  }
}

TEST(Highlight, PrintedFormulaIsSelectableAndBounded) {
  TransferFunctionParams tf;
  tf.band_count = 4;
  tf.highlight_formula = HighlightFormula::kPrinted;
  EXPECT_NEAR(highlight_coefficient(tf, -0.01f), std::pow(0.6f, 0.01f) * 0.01f * 3.14159265f * 4,
              1e-5f);
  EXPECT_EQ(highlight_coefficient(tf, -0.9f), 1.0f);  // clamped
}

TEST(TransferFunction, ExtinctionIsZeroBeyondItsOutsideSupport) {
  TransferFunctionParams tf;
  EXPECT_EQ(tf_extinction(tf, tf_support_outside(tf)), 0.0f);
  EXPECT_GT(tf_extinction(tf, 0.5f * tf_support_outside(tf)), 0.0f);
  EXPECT_FLOAT_EQ(tf_extinction(tf, 0.0f), tf.surface_extinction);
  // Inside, the shell's floor: zero from there on, so the hollow interior can be skipped.
  EXPECT_EQ(tf_extinction(tf, -tf_support_inside(tf)), 0.0f);
  EXPECT_EQ(tf_extinction(tf, -5.0f * tf_support_inside(tf)), 0.0f);
  EXPECT_GT(tf_extinction(tf, -0.5f * tf_support_inside(tf)), 0.0f);
}

TEST(SafeNormal, ZeroOrNonFiniteGradientGivesTheFallbackNotNan) {
  const Vec3f fallback{0, 0, 1};
  for (Vec3f g : {Vec3f{0, 0, 0}, Vec3f{kNaN, 0, 0}, Vec3f{1e-30f, 0, 0},
                  Vec3f{std::numeric_limits<float>::infinity(), 0, 0}}) {
    const Vec3f n = safe_normal(g, fallback);
    EXPECT_EQ(n.z, 1.0f);
  }
  const Vec3f n = safe_normal(Vec3f{3, 0, 4}, fallback);
  EXPECT_FLOAT_EQ(length(n), 1.0f);
}

TEST(BlinnPhong, LightFromBehindLeavesOnlyAmbientAndNothingIsNan) {
  const SurfaceCoefficients k = phong_at(ShadingParams{}, 0.0f);
  const Vec3f c{0.5f, 0.5f, 0.5f}, white{1, 1, 1};
  const Vec3f lit = blinn_phong(k, c, {0, 0, 1}, {0, 0, -1}, {0, 0, 1}, white, 1.0f);
  EXPECT_FLOAT_EQ(lit.x, c.x * k.ambient);
  // Light exactly opposite the eye: the half vector vanishes.
  const Vec3f odd = blinn_phong(k, c, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}, white, 1.0f);
  EXPECT_TRUE(std::isfinite(odd.x) && std::isfinite(odd.y) && std::isfinite(odd.z));
}

TEST(BlinnPhong, TheSpecularIsTintedByTheSampleAndTheLightsColour) {
  // Light and eye along the normal: N.L = N.H = 1, so I = c (k_a + (k_d + k_s) L cue), per
  // channel; a white specular would add k_s L to the blue channel of a red sample.
  const SurfaceCoefficients k = phong_at(ShadingParams{}, 0.0f);
  const Vec3f red{0.8f, 0.1f, 0.0f}, light{1.0f, 0.5f, 2.0f};
  const Vec3f lit = blinn_phong(k, red, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, light, 0.5f);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(lit[c], red[c] * (k.ambient + (k.diffuse + k.specular) * light[c] * 0.5f), 1e-6f);
  }
  EXPECT_EQ(lit.z, 0.0f);
}

TEST(DepthCue, FallsWithTheDistanceFromThePicturePlaneAsOneOverK1PlusK2D) {
  ShadingParams s;
  s.depth_k1 = 2.0f;
  s.depth_k2 = 3.0f;
  s.depth_scale = 10.0f;
  EXPECT_FLOAT_EQ(depth_cue(s, 0.0f), 0.5f);
  EXPECT_FLOAT_EQ(depth_cue(s, 10.0f), 0.2f);
}

TEST(SurfaceCoefficients, HighlightAboveThresholdShadesAsASurface) {
  ShadingParams s;
  const SurfaceCoefficients deep = surface_coefficients(s, -0.9f, 1.0f, 0.0f, 0.5f, 0.0f);
  EXPECT_LT(deep.diffuse, 0.1f);
  EXPECT_NEAR(deep.surface, 0.1f, 1e-6f);
  const SurfaceCoefficients band = surface_coefficients(s, -0.9f, 1.0f, 0.8f, 0.5f, 0.0f);
  EXPECT_FLOAT_EQ(band.diffuse, 0.8f);
  EXPECT_FLOAT_EQ(band.specular, 0.8f);
}

TEST(SurfaceCoefficients, BlendFromTheNearSetAtAnAtomToTheFarSet) {
  ShadingParams s;
  s.near = {0.9f, 0.1f, 1.5f, 200.0f};
  const SurfaceCoefficients at_atom = phong_at(s, 1.0f), half = phong_at(s, 0.5f),
                            away = phong_at(s, 0.0f);
  EXPECT_FLOAT_EQ(at_atom.ambient, 0.9f);
  EXPECT_FLOAT_EQ(at_atom.shininess, 200.0f);
  EXPECT_FLOAT_EQ(away.specular, s.far.specular);
  EXPECT_FLOAT_EQ(half.diffuse, 0.5f * (s.far.diffuse + 0.1f));
}

TEST(HenyeyGreenstein, IsOneEverywhereWhenIsotropicAndAveragesToOneOverTheSphere) {
  for (float c : {-1.0f, -0.3f, 0.0f, 0.7f, 1.0f})
    EXPECT_FLOAT_EQ(henyey_greenstein(0.0f, c), 1.0f);
  for (float g : {-0.8f, -0.3f, 0.5f, 0.9f}) {
    // (1/2) integral over cos theta in [-1, 1] of 4 pi p: 1 for every g (energy conserved).
    double mean = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) mean += henyey_greenstein(g, -1.0f + 2.0f * (i + 0.5f) / n);
    EXPECT_NEAR(mean / n, 1.0, 2e-3) << g;
    // Forward scattering (g > 0) is strongest along the light's travel.
    EXPECT_EQ(henyey_greenstein(g, 1.0f) > henyey_greenstein(g, -1.0f), g > 0) << g;
  }
}

TEST(Highlight, ShapesTheShellsOpacityIntoBandsAndLeavesTheOutsideRamp) {
  TransferFunctionParams tf;
  tf.band_count = 3;
  for (float d : {-0.05f, -1.0f / 6.0f, -0.33f, -0.5f, -0.8f}) {
    const float h = highlight_coefficient(tf, d);
    EXPECT_FLOAT_EQ(highlighted_extinction(tf, tf_extinction(tf, d), d, h),
                    tf.surface_extinction * h)
        << d;
  }
  // Between two bands (u = 1/3) the shell is clear; outside, the ramp is the transfer function's.
  EXPECT_NEAR(highlighted_extinction(tf, tf_extinction(tf, -1.0f / 3.0f), -1.0f / 3.0f,
                                     highlight_coefficient(tf, -1.0f / 3.0f)),
              0.0f, 1e-5f);
  EXPECT_FLOAT_EQ(highlighted_extinction(tf, tf_extinction(tf, 0.1f), 0.1f, 0.0f),
                  tf_extinction(tf, 0.1f));
}

TEST(Highlight, TheBandsLieOverDMaxWhereItIsThinnerThanTheShell) {
  TransferFunctionParams tf;
  tf.band_count = 2;
  tf.highlight_depth = 0.5f;  // d_max, the shell being 1 bohr
  EXPECT_EQ(highlight_coefficient(tf, -0.6f), 0.0f);
  const float u = 0.25f;  // a quarter of d_max: the first band's crest
  EXPECT_NEAR(highlight_coefficient(tf, -u * 0.5f), std::pow(tf.highlight_base, u), 1e-6f);
}

// The mean of f over [a, b] by a fine midpoint rule in double: the reference for the closed
// form and the highlight's sub-samples.
template <typename Fn>
double numeric_mean(Fn f, double a, double b) {
  const int n = 20000;
  double s = 0;
  for (int i = 0; i < n; ++i) s += f(a + (b - a) * (i + 0.5) / n);
  return s / n;
}

TEST(Preintegration, TheSegmentMeanIsTheTransferFunctionsIntegralOverTheSdfItCrosses) {
  TransferFunctionParams tf;
  const auto sigma = [&](double d) { return double(tf_extinction(tf, float(d))); };
  // Across the surface, across the ramp's end, the shell's floor, within one piece, reversed.
  const float ends[][2] = {{-0.3f, 0.2f}, {0.1f, 0.4f},  {-1.2f, -0.7f}, {-0.5f, -0.4f},
                           {0.2f, -0.3f}, {-2.0f, 2.0f}, {0.5f, 0.9f}};
  for (const auto& e : ends) {
    const double want = numeric_mean(sigma, e[0], e[1]);
    EXPECT_NEAR(tf_segment_extinction(tf, e[0], e[1]), want, 2e-5 + 1e-4 * want)
        << e[0] << " .. " << e[1];
  }
  // Over the whole support the integral is E (T / 3 + R / 2), whatever the ends beyond it.
  const float whole = tf.surface_extinction * (tf.shell_thickness / 3 + tf.outside_ramp / 2);
  EXPECT_NEAR(tf_segment_extinction(tf, -3.0f, 1.0f) * 4.0f, whole, 1e-5f);
  EXPECT_NEAR(tf_segment_extinction(tf, -1.5f, 3.0f) * 4.5f, whole, 1e-5f);
}

TEST(Preintegration, AFlatSegmentIsThePointExtinctionAndNanIsNoMatter) {
  TransferFunctionParams tf;
  for (float d : {-0.6f, -1e-4f, 0.0f, 1e-4f, 0.1f, 0.3f}) {
    EXPECT_NEAR(tf_segment_extinction(tf, d, d), tf_extinction(tf, d), 1e-6f) << d;
    EXPECT_NEAR(tf_segment_extinction(tf, d, d + 1e-6f), tf_extinction(tf, d), 1e-4f) << d;
  }
  EXPECT_EQ(tf_segment_extinction(tf, kNaN, 0.0f), 0.0f);
  EXPECT_EQ(tf_segment_extinction(tf, 0.0f, kNaN), 0.0f);
  EXPECT_EQ(tf_segment_extinction(tf, 2.0f, 3.0f), 0.0f);
  EXPECT_EQ(tf_segment_extinction(tf, -3.0f, -2.0f), 0.0f);
}

TEST(Preintegration, TheHighlightedMeanFollowsTheBandsAndKeepsTheRampExact) {
  TransferFunctionParams tf;
  tf.band_count = 4;
  const HighlightShape shape = highlight_shape(tf);
  const auto sigma = [&](double d) {
    const float x = float(d);
    return double(
        highlighted_extinction(tf, tf_extinction(tf, x), x, highlight_coefficient(shape, x)));
  };
  // Outside the surface the ramp's closed form, to rounding.
  EXPECT_NEAR(highlighted_segment_extinction(tf, shape, 0.05f, 0.2f),
              tf_segment_extinction(tf, 0.05f, 0.2f), 1e-6f);
  // Inside, segments up to a step's length (the interactive step crosses about 0.2 bohr of d):
  // the four midpoints put the mean within a tenth of the surface extinction of the exact one.
  for (float a : {-0.9f, -0.7f, -0.45f, -0.2f, -0.1f}) {
    const double want = numeric_mean(sigma, a, a + 0.2f);
    EXPECT_NEAR(highlighted_segment_extinction(tf, shape, a, a + 0.2f), want,
                0.1 * tf.surface_extinction)
        << a;
  }
  // Short segments converge on the point value, and NaN is no matter.
  EXPECT_NEAR(highlighted_segment_extinction(tf, shape, -0.3f, -0.3f), sigma(-0.3), 1e-5);
  EXPECT_NEAR(highlighted_segment_extinction(tf, shape, -0.3f, -0.29f),
              numeric_mean(sigma, -0.3, -0.29), 1e-3);
  EXPECT_EQ(highlighted_segment_extinction(tf, shape, kNaN, -0.3f) >= 0.0f, true);
  EXPECT_FALSE(std::isnan(highlighted_segment_extinction(tf, shape, kNaN, kNaN)));
}

}  // namespace
}  // namespace hvc
