// The per-pixel march (kernels/render/ray_march.h) on small analytic volumes: the shortcuts a
// frame may take must give what the general path gives.
#include "kernels/render/ray_march.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hvc {
namespace {

struct SphereScene {
  static constexpr int n = 24;
  GridDims d{n, n, n};
  GridGeometryT<float> g;
  std::vector<float> sdf, esp, light;
  SphereScene() : sdf(d.count()), esp(d.count()), light(d.count()) {
    g.origin = {-3, -3, -3};
    g.axes = mat3_from_columns(Vec3f{0.25f, 0, 0}, Vec3f{0, 0.25f, 0}, Vec3f{0.02f, 0, 0.25f});
    g.inverse_axes = inverse(g.axes);
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const Vec3f p = g.world_from_index({float(i), float(j), float(k)});
          const std::size_t v = voxel_index(d, i, j, k);
          sdf[v] = length(p) - 1.5f;
          esp[v] = 0.02f * p.x;
          light[v] = 0.5f + 0.5f * std::tanh(p.y);  // brighter above
        }
  }
  RenderParams params() const {
    RenderParams rp;
    rp.camera.eye = {0.3f, 0.2f, 6.0f};
    rp.camera.width = 24;
    rp.camera.height = 18;
    rp.march.step = 0.05f;
    rp.effects.single_scattering = true;
    rp.to_light = {0, 1, 0};
    return with_render_terms(rp);
  }
  RenderVolumes volumes() const {
    RenderVolumes v;
    v.geometry = {sdf.data(), d, g};
    v.colour = {esp.data(), d, g};
    v.lighting = {light.data(), d, g};
    return v;
  }
};

TEST(RayMarch, LightingReadInTheSampleCellGivesWhatItsOwnTransformGives) {
  const SphereScene s;
  const RenderParams rp = s.params();
  RenderVolumes shared = s.volumes(), own = s.volumes();
  shared.lighting_on_geometry_grid = true;
  own.lighting_on_geometry_grid = false;
  int lit = 0;
  for (int y = 0; y < rp.camera.height; ++y)
    for (int x = 0; x < rp.camera.width; ++x) {
      const PixelResult a = render_pixel(rp, shared, x, y), b = render_pixel(rp, own, x, y);
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(a.colour[c], b.colour[c], 2e-5f) << x << "," << y;
      EXPECT_EQ(a.samples, b.samples);
      lit += a.alpha > 0.1f;
    }
  EXPECT_GT(lit, 20);  // the sphere covers part of the image
}

TEST(RayMarch, AFrameWhoseTermsWereNeverDerivedDrawsNothing) {
  // A path that forgot with_render_terms cannot pass for right: its transfer function has no
  // matter, so every ray shows the background.
  const SphereScene s;
  const RenderParams derived = s.params();
  RenderParams underived = derived;
  underived.terms = RenderTerms{};
  const RenderVolumes v = s.volumes();
  ASSERT_GT(render_pixel(derived, v, 12, 9).alpha, 0.5f);
  const PixelResult r = render_pixel(underived, v, 12, 9);
  EXPECT_EQ(r.alpha, 0.0f);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(r.colour[c], underived.background[c]);
}

TEST(RayMarch, TermsFollowTheParametersTheyAreDerivedFrom) {
  RenderParams rp;
  rp.tf.shell_thickness = 0.8f;
  rp.tf.outside_ramp = 0.4f;
  rp.tf.surface_extinction = 3.0f;
  rp.tf.colour_min = -0.2f;
  rp.tf.colour_max = 0.1f;
  rp.shading.depth_k2 = 0.9f;
  rp.shading.depth_scale = 3.0f;
  rp = with_render_terms(rp);
  EXPECT_FLOAT_EQ(rp.terms.tf.inverse_shell, 1.25f);
  EXPECT_FLOAT_EQ(rp.terms.tf.inverse_ramp, 2.5f);
  EXPECT_FLOAT_EQ(rp.terms.tf.inside_integral, 3.0f * 0.8f / 3.0f);
  EXPECT_FLOAT_EQ(rp.terms.tf.ramp_integral, 0.5f * 3.0f * 0.4f);
  EXPECT_FLOAT_EQ(rp.terms.colour.mid, -0.05f);
  EXPECT_FLOAT_EQ(rp.terms.colour.inverse_half, 1.0f / 0.15f);
  EXPECT_FLOAT_EQ(rp.terms.depth_cue.slope, 0.3f);
  // The per-sample functions read the same transfer function through the terms as through the
  // parameters (which convert at the call).
  for (float d : {-1.0f, -0.5f, -0.1f, 0.0f, 0.2f, 0.5f}) {
    EXPECT_EQ(tf_extinction(rp.terms.tf, d), tf_extinction(rp.tf, d)) << d;
    EXPECT_EQ(tf_segment_surface_weight(rp.terms.tf, d, d + 0.3f),
              tf_segment_surface_weight(rp.tf, d, d + 0.3f))
        << d;
  }
}

TEST(RayMarch, RayMissingTheBandBoxTakesNoSampleAndShowsTheBackground) {
  const SphereScene s;
  RenderParams rp = s.params();
  const RenderVolumes v = s.volumes();
  const PixelResult centre = render_pixel(rp, v, 12, 9);
  ASSERT_GT(centre.alpha, 0.5f);
  rp.march.band_box = IndexBox{{0, 0, 0}, {2, 2, 2}};  // a corner the centre ray never meets
  const PixelResult clipped = render_pixel(rp, v, 12, 9);
  EXPECT_EQ(clipped.samples, 0);
  EXPECT_EQ(clipped.alpha, 0.0f);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(clipped.colour[c], rp.background[c]);
  // The plain marcher (no skipping) ignores the band box: it is empty-space skipping too.
  rp.march.skip_empty = false;
  EXPECT_GT(render_pixel(rp, v, 12, 9).alpha, 0.5f);
}

}  // namespace
}  // namespace hvc
