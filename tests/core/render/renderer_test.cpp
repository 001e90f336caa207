// The visual renderer on the built-in scene: golden images, convergence as the step shrinks,
// CPU/CUDA agreement, precomputed normals drawing the central-difference image from fewer
// samples, and what moving the camera costs (nothing but the ray cast).
#include "core/render/renderer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/backend/backends.h"
#include "core/image/image_io.h"
#include "core/render/render_support.h"
#include "test_support.h"

namespace hvc {
namespace {

using testing::builtin_scene;
using testing::builtin_variant;
using testing::compare_float;
using testing::framed_request;
using testing::ImageDifference;
using testing::test_data;

struct GoldenCase {
  const char* name;
  double time;
  double azimuth, elevation;
  bool single_scattering;
};

// Small images of the built-in scene; the references are the CPU backend at the reference
// preset (step 1/16 voxel, no skipping). HVCAST_UPDATE_GOLDEN=1 rewrites them.
constexpr GoldenCase kGolden[] = {
    {"hcn-t0-ss", 0.0, 20, 25, true},
    {"mid-t05-orbit-ss", 0.5, 75, -10, true},
    {"hnc-t1-ea", 1.0, -30, 40, false},
};

RenderRequest golden_request(const GoldenCase& g) {
  RenderRequest r = framed_request(*builtin_scene(), 96, 72, g.azimuth, g.elevation);
  r.time = g.time;
  hvcast::v1::Effects fx = builtin_scene()->spec.effects();
  fx.set_optical_model(g.single_scattering ? hvcast::v1::Effects::SINGLE_SCATTERING
                                           : hvcast::v1::Effects::EMISSION_ABSORPTION);
  r.effects = fx;
  return r;
}

std::string golden_path(const GoldenCase& g) {
  return test_data(std::string("golden/") + g.name + ".png");
}

class RendererOnEachBackend : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_RENDER_PATH(RendererOnEachBackend);

TEST_P(RendererOnEachBackend, GoldenImagesOfTheBuiltInSceneMatchOnEveryBackend) {
  Backend* backend = &this->backend();
  if (std::getenv("HVCAST_UPDATE_GOLDEN") != nullptr) {
    auto cpu = make_cpu_backend();
    SceneRenderer reference(builtin_scene(), *cpu);
    std::filesystem::create_directories(test_data("golden"));
    for (const GoldenCase& g : kGolden) {
      RenderRequest r = golden_request(g);
      r.quality = QualityPreset::kReference;
      auto img = reference.render(r);
      ASSERT_TRUE(img.ok()) << img.status().to_string();
      ASSERT_TRUE(
          write_png_file(golden_path(g), {img->pixels.width, img->pixels.height, img->pixels.rgb8})
              .ok());
    }
  }
  SceneRenderer renderer(builtin_scene(), *backend);
  for (const GoldenCase& g : kGolden) {
    auto golden = read_png_file(golden_path(g));
    ASSERT_TRUE(golden.ok()) << golden.status().to_string();
    // Stated tolerances per preset: no channel off by more than 8/255 on all but `share` of
    // the pixels, and an RMSE bound (the interactive preset marches 0.75 voxel steps,
    // pre-integrated, with trilinear-derivative normals; final 0.25 voxel with precomputed central
    // differences).
    const struct {
      QualityPreset preset;
      double share, rmse;
    } tolerances[] = {{QualityPreset::kInteractive, 0.03, 0.015},
                      {QualityPreset::kFinal, 0.01, 0.008}};
    for (const auto& tol : tolerances) {
      RenderRequest r = golden_request(g);
      r.quality = tol.preset;
      auto img = renderer.render(r);
      ASSERT_TRUE(img.ok()) << img.status().to_string();
      ASSERT_EQ(img->pixels.width, golden->width);
      const auto d = compare_float(testing::to_float(img->pixels.rgb8),
                                   testing::to_float(golden->pixels), 8.0 / 255.0);
      EXPECT_LT(d.share_over, tol.share) << g.name << " " << quality_name(tol.preset) << " on "
                                         << backend->describe() << ": max " << d.max;
      EXPECT_LT(d.rmse, tol.rmse) << g.name << " " << quality_name(tol.preset) << " on "
                                  << backend->describe();
    }
  }
}

TEST_P(RendererOnEachBackend, PrecomputedNormalsDrawTheCentralDifferenceImageFromFewerSamples) {
  Backend* backend = &this->backend();
  SceneRenderer renderer(testing::builtin_scene(), *backend);
  RenderRequest r = testing::framed_request(*testing::builtin_scene(), 80, 60, 35, 15);
  r.time = 0.4;
  QualitySettings q = quality_settings(QualityPreset::kFinal);
  q.gradient = GradientMethod::kCentralDifference;
  r.settings = q;
  auto central = renderer.render(r);
  q.gradient = GradientMethod::kPrecomputed;
  r.settings = q;
  auto stored = renderer.render(r);
  ASSERT_TRUE(central.ok() && stored.ok()) << backend->describe();
  testing::expect_finite_in_range(stored->pixels, "precomputed normals");
  // Trilinear interpolation commutes with a shift of one voxel, so interpolated stored
  // differences equal differences of the interpolant away from the border: the same image up
  // to float rounding, from half the samples.
  const auto d = testing::compare_float(stored->pixels.rgb, central->pixels.rgb, 1.0 / 255.0);
  std::printf("[ measure  ] %s: precomputed vs central rmse %.2g max %.2g, samples x%.3f\n",
              backend->describe().c_str(), d.rmse, d.max,
              double(stored->pixels.samples) / double(central->pixels.samples));
  EXPECT_EQ(d.share_over, 0.0) << backend->describe() << ": max " << d.max;
  EXPECT_LT(d.rmse, 1e-4) << backend->describe();
  EXPECT_LT(stored->pixels.samples, central->pixels.samples) << backend->describe();
}

TEST(Renderer, ImageConvergesAsTheStepShrinks) {
  auto cpu = make_cpu_backend();
  SceneRenderer renderer(builtin_scene(), *cpu);
  RenderRequest r = framed_request(*builtin_scene(), 64, 48);
  r.time = 0.5;
  QualitySettings q = quality_settings(QualityPreset::kReference);
  q.step_voxels = 1.0f / 32.0f;
  r.settings = q;
  auto reference = renderer.render(r);
  ASSERT_TRUE(reference.ok());
  double previous = 1e9;
  for (float step : {2.0f, 1.0f, 0.5f, 0.25f, 0.125f}) {
    q.step_voxels = step;
    r.settings = q;
    auto img = renderer.render(r);
    ASSERT_TRUE(img.ok());
    const double e = compare_float(img->pixels.rgb, reference->pixels.rgb, 1.0).rmse;
    EXPECT_LT(e, previous) << "step " << step << " voxel";
    previous = e;
  }
  EXPECT_LT(previous, 0.004);  // at 1/8 voxel, well under one 8-bit level on average
}

TEST(Renderer, SkippingEmptySpaceKeepsTheErrorOfPlainMarchingWithFewerSamples) {
  auto cpu = make_cpu_backend();
  SceneRenderer renderer(builtin_scene(), *cpu);
  RenderRequest r = framed_request(*builtin_scene(), 64, 48);
  r.quality = QualityPreset::kReference;
  auto reference = renderer.render(r);
  ASSERT_TRUE(reference.ok());
  for (QualityPreset preset : {QualityPreset::kInteractive, QualityPreset::kFinal}) {
    QualitySettings q = quality_settings(preset);
    q.skip_empty = false;
    r.settings = q;
    auto plain = renderer.render(r);
    q.skip_empty = true;
    r.settings = q;
    auto skipping = renderer.render(r);
    ASSERT_TRUE(plain.ok() && skipping.ok());
    const double e_plain = compare_float(plain->pixels.rgb, reference->pixels.rgb, 1.0).rmse;
    const double e_skip = compare_float(skipping->pixels.rgb, reference->pixels.rgb, 1.0).rmse;
    // Equal error: skipping moves the sample lattice, which is all that may differ.
    EXPECT_LT(e_skip, 1.15 * e_plain + 1e-4) << quality_name(preset);
    EXPECT_LT(skipping->pixels.samples, plain->pixels.samples * 0.8) << quality_name(preset);
  }
}

TEST(Renderer, BandAndOverlayBoxesSaveSamplesAtTheSameError) {
  auto cpu = make_cpu_backend();
  SceneRenderer renderer(builtin_scene(), *cpu);
  RenderRequest r = framed_request(*builtin_scene(), 96, 72);
  r.time = 0.5;
  for (double az : {0.0, 70.0, 200.0}) {
    r.camera = orbit(r.camera, az, 15);
    RenderRequest fine = r;
    fine.quality = QualityPreset::kReference;
    auto reference = renderer.render(fine);
    auto frame = renderer.prepare(r);
    ASSERT_TRUE(reference.ok() && frame.ok());
    const MarchParams& m = frame->params.march;
    ASSERT_FALSE(m.band_box.empty());
    ASSERT_FALSE(m.overlay_box.empty());
    // Narrower than the grid: the molecule does not fill its box.
    const GridDims d = frame->geometry->layout.dims;
    EXPECT_GT(m.overlay_box.lo.x + m.overlay_box.lo.y + m.overlay_box.lo.z, 0.0f);
    EXPECT_LT(m.overlay_box.hi.x, float(d.nx - 1));
    RenderOutput bounded, overlay_unbounded, unbounded;
    ASSERT_TRUE(cpu->render(*frame, r.outputs, bounded).ok());
    frame->params.march.overlay_box = IndexBox{};
    ASSERT_TRUE(cpu->render(*frame, r.outputs, overlay_unbounded).ok());
    frame->params.march.band_box = IndexBox{};
    ASSERT_TRUE(cpu->render(*frame, r.outputs, unbounded).ok());
    // The overlay box is exact: tracing from it finds the same hits (within trace epsilon).
    const ImageDifference overlay = compare_float(bounded.rgb, overlay_unbounded.rgb, 2.0 / 255);
    EXPECT_LT(overlay.share_over, 0.002) << "azimuth " << az;
    // The band box starts the march at the box, which moves the sample lattice along the ray:
    // the image changes by up to the step's own error, and that error stays the same.
    const double e_bounded = compare_float(bounded.rgb, reference->pixels.rgb, 1.0).rmse;
    const double e_unbounded = compare_float(unbounded.rgb, reference->pixels.rgb, 1.0).rmse;
    EXPECT_LT(e_bounded, 1.1 * e_unbounded + 1e-4) << "azimuth " << az;
    EXPECT_LT(bounded.samples, unbounded.samples * 0.95) << "azimuth " << az;
  }
}

TEST(Renderer, SceneWithNoSurfaceMarchesNoBandAtAll) {
  // An isovalue above every density: the geometry SDF is +diagonal everywhere.
  auto scene = builtin_variant([](hvcast::v1::Scene& spec) {
    for (auto& n : *spec.mutable_nodes())
      if (n.has_distance_transform()) n.mutable_distance_transform()->set_isovalue(1e6);
  });
  auto cpu = make_cpu_backend();
  SceneRenderer renderer(scene, *cpu);
  RenderRequest r = framed_request(*scene, 32, 24);
  hvcast::v1::Effects fx = scene->spec.effects();
  fx.set_balls_and_sticks(false);
  r.effects = fx;
  auto frame = renderer.prepare(r);
  ASSERT_TRUE(frame.ok());
  EXPECT_TRUE(frame->params.march.band_box.empty());
  auto img = renderer.render(r);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img->pixels.samples, 0u);  // every ray misses the (empty) band
  for (float c : img->pixels.rgb) ASSERT_TRUE(std::isfinite(c));
}

TEST(Renderer, MovingTheCameraReevaluatesNothing) {
  auto cpu = make_cpu_backend();
  SceneRenderer renderer(builtin_scene(), *cpu);
  RenderRequest r = framed_request(*builtin_scene(), 16, 12);
  ASSERT_TRUE(renderer.render(r).ok());
  const auto before = renderer.counters().evaluations;
  for (double az : {10.0, 50.0, 120.0}) {
    r.camera = orbit(r.camera, az, 5);
    ASSERT_TRUE(renderer.render(r).ok());
  }
  EXPECT_EQ(renderer.counters().evaluations, before);
}

TEST(Renderer, CudaMatchesTheCpuReferenceOverCamerasTimesAndEffects) {
  if (cuda_device_count() == 0)
    GTEST_SKIP() << "no CUDA device: the comparison runs on the GPU machine";
  auto cuda_backend = make_backend(BackendKind::kCuda, testing::cuda_software_filter());
  ASSERT_TRUE(cuda_backend.ok()) << cuda_backend.status().message();
  auto cpu_backend = make_cpu_backend();
  SceneRenderer cpu(builtin_scene(), *cpu_backend);
  SceneRenderer cuda(builtin_scene(), **cuda_backend);
  int cases = 0;
  for (double time : {0.0, 0.35, 1.0})
    for (double az : {0.0, 90.0, 200.0})
      for (int fx_case = 0; fx_case < testing::kEffectVariants; ++fx_case) {
        RenderRequest r = framed_request(*builtin_scene(), 80, 60, az, 20);
        r.time = time;
        r.effects = testing::effects_variant(fx_case);
        auto a = cpu.render(r);
        auto b = cuda.render(r);
        ASSERT_TRUE(a.ok() && b.ok());
        // Same math, different FMA contraction and libm: within 2/255 on 99.5% of the pixels.
        const auto d = compare_float(a->pixels.rgb, b->pixels.rgb, 2.0 / 255.0);
        EXPECT_LT(d.share_over, 0.005)
            << "t=" << time << " az=" << az << " effects " << fx_case << " max " << d.max;
        ++cases;
      }
  EXPECT_EQ(cases, 9 * testing::kEffectVariants);
}

TEST(Renderer, CudaTexturesMatchTheCpuReferenceWithinTheirFilterPrecision) {
  if (cuda_device_count() == 0)
    GTEST_SKIP() << "no CUDA device: the comparison runs on the GPU machine";
  auto cpu_backend = make_cpu_backend();
  SceneRenderer cpu(builtin_scene(), *cpu_backend);
  // The default 32-bit texels, and 16-bit ones: their rounding (1/2048 of a value) is well
  // inside the weights' 1/512 of a step, so the same bounds hold.
  for (bool half : {false, true}) {
    auto tex = make_backend(BackendKind::kCuda, {.cuda_half_texels = half});
    ASSERT_TRUE(tex.ok()) << tex.status().message();
    const std::string described = (*tex)->describe();
    EXPECT_NE(described.find("hardware-filtered textures"), std::string::npos)
        << "textures are the CUDA backend's default";
    EXPECT_EQ(described.find("16-bit texels") != std::string::npos, half) << described;
    SceneRenderer cuda(builtin_scene(), **tex);
    for (double time : {0.0, 0.6})
      for (double az : {30.0, 160.0}) {
        RenderRequest r = framed_request(*builtin_scene(), 80, 60, az, 15);
        r.time = time;
        auto a = cpu.render(r);
        auto b = cuda.render(r);
        ASSERT_TRUE(a.ok() && b.ok());
        // The texture unit's 8-bit weights move a value by up to 1/512 of its neighbours' step:
        // within 4/255 on 99% of the pixels, RMSE under 1/255.
        const auto d = compare_float(a->pixels.rgb, b->pixels.rgb, 4.0 / 255.0);
        EXPECT_LT(d.share_over, 0.01)
            << described << " t=" << time << " az=" << az << " max " << d.max;
        EXPECT_LT(d.rmse, 1.0 / 255.0) << described << " t=" << time << " az=" << az;
      }
  }
}

TEST(Renderer, RefusesBadRequestsNamingTheField) {
  auto cpu = make_cpu_backend();
  SceneRenderer renderer(builtin_scene(), *cpu);
  RenderRequest r = framed_request(*builtin_scene(), 16, 12);
  r.time = 1.5;
  EXPECT_NE(renderer.render(r).status().message().find("1.5"), std::string::npos);
  r = framed_request(*builtin_scene(), 0, 12);
  EXPECT_NE(renderer.render(r).status().message().find("image size"), std::string::npos);
  r = framed_request(*builtin_scene(), 16, 12);
  r.camera.eye.x = std::nan("");
  EXPECT_NE(renderer.render(r).status().message().find("eye"), std::string::npos);
  r = framed_request(*builtin_scene(), 16, 12);
  QualitySettings q;
  q.step_voxels = 20;
  r.settings = q;
  EXPECT_NE(renderer.render(r).status().message().find("step"), std::string::npos);
}

}  // namespace
}  // namespace hvc
