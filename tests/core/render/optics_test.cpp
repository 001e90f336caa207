// The optical models as rendered, on every backend this machine runs: single scattering differs
// measurably from emission-absorption, its phase function matters where the light comes from
// behind, the look's parameters reach the image, balls and sticks composite in depth order
// with the shell, the jitter turns the step's rings into noise, and pre-integration takes them
// out.
#include <gtest/gtest.h>

#include <cmath>

#include "core/backend/backends.h"
#include "core/render/hand_made_frames.h"
#include "core/render/render_support.h"

namespace hvc {
namespace {

using testing::builtin_scene;
using testing::builtin_variant;
using testing::compare_float;
using testing::frame_of;
using testing::framed_request;
using testing::volume;

std::vector<float> render_scene(Backend& b, std::shared_ptr<const Scene> scene,
                                const hvcast::v1::Effects& fx, int w = 64, int h = 48) {
  SceneRenderer renderer(scene, b);
  RenderRequest r = framed_request(*scene, w, h);
  r.quality = QualityPreset::kInteractive;
  r.effects = fx;
  auto img = renderer.render(r);
  EXPECT_TRUE(img.ok()) << img.status().to_string();
  return img.ok() ? img->pixels.rgb : std::vector<float>{};
}

double mean(const std::vector<float>& v) {
  double s = 0;
  for (float x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}

class OpticsOnEachBackend : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_BACKEND(OpticsOnEachBackend);

TEST_P(OpticsOnEachBackend, SingleScatteringDiffersMeasurablyFromEmissionAbsorption) {
  Backend* b = &backend();
  for (bool shading : {false, true}) {
    hvcast::v1::Effects ea = builtin_scene()->spec.effects(), ss = ea;
    ea.set_optical_model(hvcast::v1::Effects::EMISSION_ABSORPTION);
    ss.set_optical_model(hvcast::v1::Effects::SINGLE_SCATTERING);
    ea.set_shading(shading);
    ss.set_shading(shading);
    const auto d = compare_float(render_scene(*b, builtin_scene(), ea),
                                 render_scene(*b, builtin_scene(), ss), 4.0 / 255.0);
    // Shadowed shell behind the light's first layer, and the in-scattered light in front.
    EXPECT_GT(d.rmse, 0.01) << b->describe() << (shading ? " shaded" : " unshaded");
    EXPECT_GT(d.share_over, 0.05) << b->describe();
  }
}

TEST_P(OpticsOnEachBackend, ForwardScatteringBrightensAShellLitFromBehind) {
  Backend* b = &backend();
  // The light travels toward the eye (from -z to +z): a forward-scattering medium (g > 0) sends
  // more of it to the eye than an isotropic one, a back-scattering one (g < 0) less.
  auto sdf = volume(25, 0.2f, [](Vec3f p) { return length(p) - 1.6f; });
  auto esp = volume(25, 0.2f, [](Vec3f) { return 0.0f; });
  double brightness[3];
  const float g[3] = {-0.6f, 0.0f, 0.6f};
  for (int i = 0; i < 3; ++i) {
    RenderFrame f = frame_of(sdf, esp);
    f.params.effects = {
        .single_scattering = true, .shading = false, .highlight = false, .overlay = false};
    f.params.to_light = {0, 0, -1};
    f.params.scattering.phase_g = g[i];
    RenderOutput out;
    ASSERT_TRUE(b->render(f, {.rgb8 = true, .rgb_float = true}, out).ok());
    brightness[i] = mean(out.rgb);
  }
  EXPECT_LT(brightness[0], brightness[1]) << b->describe();
  EXPECT_LT(brightness[1], brightness[2]) << b->describe();
}

TEST(Optics, TheLooksParametersReachTheImage) {
  // A scene that names its look renders differently from the default, parameter by parameter.
  hvcast::v1::Effects all = builtin_scene()->spec.effects();
  all.set_isosurface_highlight(true);  // off in the scene by default
  const auto base = render_scene(*make_cpu_backend(), builtin_scene(), all);
  auto differs = [&](auto edit, const char* what) {
    auto scene = builtin_variant(edit);
    const auto img = render_scene(*make_cpu_backend(), scene, all);
    EXPECT_GT(compare_float(base, img, 2.0 / 255.0).share_over, 0.01) << what;
  };
  differs([](auto& s) { s.mutable_look()->mutable_shading()->set_ambient(0.05); }, "k_a");
  differs([](auto& s) { s.mutable_look()->mutable_shading()->set_specular(1.5); }, "k_s");
  differs([](auto& s) { s.mutable_look()->set_depth_k2(4.0); }, "k_2");
  differs([](auto& s) { s.mutable_look()->set_albedo(0.2); }, "albedo");
  differs([](auto& s) { s.mutable_look()->set_phase_g(0.8); }, "phase g");
  differs(
      [](auto& s) {
        s.mutable_look()->set_near_atoms_radius_bohr(4.0);  // the surface lies 2-3 bohr out
        s.mutable_look()->mutable_near_atoms()->set_ambient(1.0);
      },
      "near-atom k_a");
  differs([](auto& s) { s.mutable_look()->set_highlight_formula(hvcast::v1::Look::PRINTED); },
          "printed highlight");
  differs(
      [](auto& s) {
        s.mutable_light()->clear_colour();
        for (double c : {1.0, 0.6, 0.3}) s.mutable_light()->add_colour(c);
      },
      "light colour");
}

// The overlay's contribution through the shell in front of it: rendering the same frame with
// a white and a black atom gives P = S + T L c for the overlay's own lit colour L c, so the
// difference over the overlay alone is the transmittance T left in front of it.
struct Composite {
  float in_front;       // S: what the volume in front of the overlay adds (black atom)
  float transmittance;  // T
};

Composite composite_at_centre(Backend& b, const std::shared_ptr<NodeVolume>& shell, Vec3f atom) {
  auto esp = volume(41, 0.15f, [](Vec3f) { return 0.0f; });
  auto balls = volume(41, 0.15f, [&](Vec3f p) { return length(p - atom) - 0.5f; });
  auto empty = volume(41, 0.15f, [](Vec3f) { return 5.0f; });
  auto centre_pixel = [&](const std::shared_ptr<NodeVolume>& sdf, Vec3f colour) {
    RenderFrame f = frame_of(sdf, esp, 25, 25);
    f.params.effects = {
        .single_scattering = false, .shading = true, .highlight = false, .overlay = true};
    f.params.camera.eye = {atom.x, atom.y, 12.0f};
    f.overlay = balls;
    f.atoms = {{atom, colour}};
    RenderOutput out;
    EXPECT_TRUE(b.render(f, {.rgb8 = true, .rgb_float = true}, out).ok());
    return out.rgb[(12 * 25 + 12) * 3 + 1];  // green: the ESP's white has it, the atom too
  };
  const Vec3f white{1, 1, 1}, black{0, 0, 0};
  const float alone = centre_pixel(empty, white) - centre_pixel(empty, black);
  const float dark = centre_pixel(shell, black);
  return {dark, (centre_pixel(shell, white) - dark) / alone};
}

class DepthOrder : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_BACKEND(DepthOrder);

TEST_P(DepthOrder, BallsAndSticksInFrontOfInsideAndBehindTheShellCompositeInOrder) {
  Backend* b = &backend();
  // A shell 0.6 bohr thick under a sphere of radius 1.5: hollow within 0.9 bohr.
  auto shell = volume(41, 0.15f, [](Vec3f p) { return length(p) - 1.5f; });
  const Composite front = composite_at_centre(*b, shell, {0.2f, 0.3f, 2.3f});
  const Composite inside = composite_at_centre(*b, shell, {0.2f, 0.3f, 0.0f});
  const Composite behind = composite_at_centre(*b, shell, {0.2f, 0.3f, -2.3f});
  const std::string on = b->describe();
  // In front: nothing of the shell over it, all of it seen.
  EXPECT_NEAR(front.in_front, 0.0f, 1e-4f) << on;
  EXPECT_NEAR(front.transmittance, 1.0f, 1e-3f) << on;
  // Inside: the near half of the shell over it.
  EXPECT_GT(inside.in_front, 0.02f) << on;
  EXPECT_GT(inside.transmittance, 0.05f) << on;
  EXPECT_LT(inside.transmittance, 0.95f) << on;
  // Behind: both halves, each as thick along the axis: T behind = T inside squared.
  EXPECT_GT(behind.in_front, inside.in_front) << on;
  EXPECT_NEAR(behind.transmittance, inside.transmittance * inside.transmittance,
              0.1f * inside.transmittance)
      << on;
}

// Energy of the image's rings: the mean squared difference between neighbouring pixels along
// the rows, over a region of smooth shell. Rings from a fixed step are low-frequency bands;
// the jitter replaces them by pixel-to-pixel noise of similar energy but no structure.
double row_autocorrelation(const std::vector<float>& rgb, int w, int h, int lag) {
  double s = 0, n = 0, mean_v = 0;
  for (int y = h / 4; y < 3 * h / 4; ++y)
    for (int x = w / 4; x < 3 * w / 4; ++x) mean_v += rgb[(y * w + x) * 3 + 1], ++n;
  mean_v /= n;
  n = 0;
  for (int y = h / 4; y < 3 * h / 4; ++y)
    for (int x = w / 4; x + lag < 3 * w / 4; ++x) {
      s += (rgb[(y * w + x) * 3 + 1] - mean_v) * (rgb[(y * w + x + lag) * 3 + 1] - mean_v);
      ++n;
    }
  return s / n;
}

class JitterOnEachBackend : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_BACKEND(JitterOnEachBackend);

TEST_P(JitterOnEachBackend, TheSameFrameGivesTheSameImageAndOtherFramesAnotherPattern) {
  Backend* b = &backend();
  auto sdf = volume(25, 0.2f, [](Vec3f p) { return length(p) - 1.6f; });
  auto esp = volume(25, 0.2f, [](Vec3f p) { return p.x * 0.05f; });
  RenderFrame f = frame_of(sdf, esp, 48, 36);
  f.params.march.step = 0.15f;  // coarse: rings without the jitter
  f.params.march.jitter = true;
  RenderOutput a, again, other;
  ASSERT_TRUE(b->render(f, {.rgb8 = true, .rgb_float = true}, a).ok());
  ASSERT_TRUE(b->render(f, {.rgb8 = true, .rgb_float = true}, again).ok());
  f.params.march.jitter_frame = 1;
  ASSERT_TRUE(b->render(f, {.rgb8 = true, .rgb_float = true}, other).ok());
  EXPECT_EQ(a.rgb, again.rgb) << b->describe();
  EXPECT_NE(a.rgb, other.rgb) << b->describe();
}

TEST(Jitter, ItsNoiseStaysWithinAStepsErrorOfTheFineMarch) {
  // The jittered image is no farther from a fine march than the plain one at the same step.
  auto b = make_cpu_backend();
  auto sdf = volume(25, 0.2f, [](Vec3f p) { return length(p) - 1.6f; });
  auto esp = volume(25, 0.2f, [](Vec3f p) { return p.x * 0.05f; });
  RenderFrame f = frame_of(sdf, esp, 48, 36);
  auto render = [&](float step, bool jitter) {
    f.params.march.step = step;
    f.params.march.jitter = jitter;
    RenderOutput out;
    EXPECT_TRUE(b->render(f, {.rgb8 = true, .rgb_float = true}, out).ok());
    return out.rgb;
  };
  const auto fine = render(0.01f, false);
  const double plain = compare_float(render(0.2f, false), fine, 1.0).rmse;
  const double jittered = compare_float(render(0.2f, true), fine, 1.0).rmse;
  EXPECT_LT(jittered, 1.5 * plain + 1e-3);
  // And its error is uncorrelated from one pixel to the next, where the rings' is not.
  std::vector<float> plain_error = render(0.2f, false), jitter_error = render(0.2f, true);
  for (std::size_t i = 0; i < fine.size(); ++i) {
    plain_error[i] -= fine[i];
    jitter_error[i] -= fine[i];
  }
  const double plain_corr = row_autocorrelation(plain_error, 48, 36, 1) /
                            std::max(1e-12, row_autocorrelation(plain_error, 48, 36, 0));
  const double jitter_corr = row_autocorrelation(jitter_error, 48, 36, 1) /
                             std::max(1e-12, row_autocorrelation(jitter_error, 48, 36, 0));
  EXPECT_LT(jitter_corr, plain_corr);
}

class PreintegrationOnEachBackend : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_BACKEND(PreintegrationOnEachBackend);

// The built-in scene with the highlight's bands on, at the interactive preset's step, marched
// with a fixed start, with and without pre-integration, against the reference preset: the bands'
// sharp nested surfaces are where a point sample's phase draws rings.
std::vector<float> render_builtin(Backend& b, const QualitySettings& q, int w, int h) {
  SceneRenderer renderer(builtin_scene(), b);
  RenderRequest r = framed_request(*builtin_scene(), w, h);
  hvcast::v1::Effects fx = builtin_scene()->spec.effects();
  fx.set_isosurface_highlight(true);
  r.effects = fx;
  r.settings = q;
  auto img = renderer.render(r);
  EXPECT_TRUE(img.ok()) << img.status().to_string();
  return img.ok() ? img->pixels.rgb : std::vector<float>{};
}

// The error's low-frequency part: the RMS of its 3x3 box average (rings survive it).
double smoothed_error(const std::vector<float>& a, const std::vector<float>& ref, int w, int h) {
  double s = 0;
  int n = 0;
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x)
      for (int c = 0; c < 3; ++c) {
        double e = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const std::size_t i = (std::size_t((y + dy) * w + x + dx)) * 3 + c;
            e += a[i] - ref[i];
          }
        s += (e / 9) * (e / 9);
        ++n;
      }
  return std::sqrt(s / n);
}

TEST_P(PreintegrationOnEachBackend,
       TheBandedBuiltInSceneAtACoarseStepHasUnderHalfThePlainErrorAndRings) {
  Backend* b = &backend();
  auto cpu = make_cpu_backend();
  const int w = 128, h = 96;
  const auto reference = render_builtin(*cpu, quality_settings(QualityPreset::kReference), w, h);
  QualitySettings q = quality_settings(QualityPreset::kInteractive);
  q.step_voxels = 1.0f;
  q.jitter = false;
  q.preintegrate = false;
  const auto plain = render_builtin(*b, q, w, h);
  q.preintegrate = true;
  const auto integrated = render_builtin(*b, q, w, h);
  const double plain_rmse = compare_float(plain, reference, 1.0).rmse;
  const double integrated_rmse = compare_float(integrated, reference, 1.0).rmse;
  EXPECT_LT(integrated_rmse, 0.5 * plain_rmse) << b->describe();
  EXPECT_LT(smoothed_error(integrated, reference, w, h),
            0.5 * smoothed_error(plain, reference, w, h))
      << b->describe();
  // Finer steps converge on the reference too.
  q.step_voxels = 0.125f;
  EXPECT_LT(compare_float(render_builtin(*b, q, w, h), reference, 1.0).rmse, 0.5 * integrated_rmse)
      << b->describe();
}

TEST_P(PreintegrationOnEachBackend, AgreesWithTheCpuReferenceWithTheHighlightAndSkipping) {
  Backend* b = &backend();
  auto cpu = make_cpu_backend();
  auto sdf = volume(25, 0.2f, [](Vec3f p) { return length(p) - 1.6f; });
  auto esp = volume(25, 0.2f, [](Vec3f p) { return p.x * 0.05f; });
  RenderFrame f = frame_of(sdf, esp, 48, 36);
  f.params.march.step = 0.15f;
  f.params.march.preintegrate = true;
  f.params.march.jitter = true;
  f.params.tf.band_count = 4;
  for (bool highlight : {false, true}) {
    f.params.effects.highlight = highlight;
    RenderOutput here, reference;
    ASSERT_TRUE(b->render(f, {.rgb8 = true, .rgb_float = true}, here).ok()) << b->describe();
    ASSERT_TRUE(cpu->render(f, {.rgb8 = true, .rgb_float = true}, reference).ok());
    EXPECT_LT(compare_float(here.rgb, reference.rgb, 1.0).rmse, 2e-3)
        << b->describe() << (highlight ? " highlight" : "");
  }
}

}  // namespace
}  // namespace hvc
