// The CPU backend's packet renderer (32 rays in two AVX-512 registers) against one ray at a time:
// the same per-sample math, so the same image and nearly the same samples, over cameras, times,
// effects, gradient methods and image sizes that are not multiples of the 8x4 tile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>

#include "core/backend/backend.h"
#include "core/render/render_support.h"

namespace hvc {
namespace {

using testing::builtin_scene;
using testing::compare_float;
using testing::framed_request;

struct Pair {
  std::unique_ptr<Backend> packets, scalar;
};

// Both paths of the CPU backend, or none where this CPU has no AVX-512.
bool make_pair(Pair& p) {
  BackendOptions one_ray;
  one_ray.cpu_packets = false;
  p.packets = make_cpu_backend();
  p.scalar = make_cpu_backend(one_ray);
  return p.packets->describe().find("packets") != std::string::npos;
}

struct Rendered {
  std::vector<float> rgb;
  std::uint64_t samples = 0;
};

Rendered render(Backend& backend, const RenderRequest& r) {
  SceneRenderer renderer(builtin_scene(), backend);
  auto img = renderer.render(r);
  EXPECT_TRUE(img.ok()) << img.status().message();
  if (!img.ok()) return {};
  return {img->pixels.rgb, img->pixels.samples};
}

// Same math with polynomial exp, exp2 and pow instead of libm's (a few ulps apart): colours
// within 1e-4 (3e-6 measured over these cases), the samples within a thousandth (termination
// rests on the transmittance, which may cross the threshold one step apart).
void expect_same_image(const RenderRequest& r, Pair& p, const std::string& what) {
  const Rendered a = render(*p.packets, r);
  const Rendered b = render(*p.scalar, r);
  ASSERT_EQ(a.rgb.size(), b.rgb.size()) << what;
  const auto d = compare_float(a.rgb, b.rgb, 1e-4);
  EXPECT_EQ(d.share_over, 0.0) << what << " max " << d.max;
  EXPECT_NEAR(double(a.samples), double(b.samples), 1e-3 * double(b.samples) + 1) << what;
  EXPECT_GT(b.samples, 0u) << what;
}

TEST(PacketRenderer, MatchesOneRayAtATimeOverCamerasTimesAndEffects) {
  Pair p;
  if (!make_pair(p)) GTEST_SKIP() << "this CPU has no AVX-512: the packet renderer is not used";
  int cases = 0;
  for (double time : {0.0, 0.6})
    for (double az : {0.0, 130.0, 250.0})
      for (int fx_case = 0; fx_case < testing::kEffectVariants; ++fx_case) {
        RenderRequest r = framed_request(*builtin_scene(), 83, 61, az, 20);
        r.time = time;
        r.effects = testing::effects_variant(fx_case);
        expect_same_image(r, p,
                          "t=" + std::to_string(time) + " az=" + std::to_string(az) + " effects " +
                              std::to_string(fx_case));
        ++cases;
      }
  EXPECT_EQ(cases, 6 * testing::kEffectVariants);
}

TEST(PacketRenderer, MatchesOneRayAtATimeAtEveryQualityPreset) {
  Pair p;
  if (!make_pair(p)) GTEST_SKIP() << "this CPU has no AVX-512: the packet renderer is not used";
  // Draft and interactive: the interpolant's derivative; final: stored central differences;
  // reference: no skipping, central differences on the fly.
  for (QualityPreset q : {QualityPreset::kDraft, QualityPreset::kInteractive, QualityPreset::kFinal,
                          QualityPreset::kReference}) {
    RenderRequest r = framed_request(*builtin_scene(), 37, 29, 70, 35);
    r.time = 0.3;
    r.quality = q;
    expect_same_image(r, p, quality_name(q));
  }
}

TEST(PacketRenderer, FillsImagesSmallerThanOneTile) {
  Pair p;
  if (!make_pair(p)) GTEST_SKIP() << "this CPU has no AVX-512: the packet renderer is not used";
  for (int w : {1, 3, 5})
    for (int h : {1, 2, 7}) {
      RenderRequest r = framed_request(*builtin_scene(), w, h, 10, 10);
      // A narrow field of view, so that even a 1x1 image looks at the molecule.
      r.camera.fov_deg = 4;
      expect_same_image(r, p, std::to_string(w) + "x" + std::to_string(h));
    }
}

}  // namespace
}  // namespace hvc
