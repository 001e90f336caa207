// The CPU backend's packet renderers (32 rays in AVX-512 or AVX2 registers) against one ray at
// a time: the same per-sample math, so the same image and nearly the same samples, over
// cameras, times, effects, gradient methods and image sizes that are not multiples of the 8x4
// tile.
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

// The CPU backend one ray at a time, and its packet renderers this CPU runs (the best, and
// AVX2 where the best is AVX-512): none where the CPU has neither.
struct Paths {
  std::unique_ptr<Backend> scalar;
  std::vector<std::unique_ptr<Backend>> packets;
};

bool make_paths(Paths& p) {
  BackendOptions one_ray, avx2;
  one_ray.cpu_packets = CpuPackets::kOff;
  avx2.cpu_packets = CpuPackets::kAvx2;
  p.scalar = make_cpu_backend(one_ray);
  for (auto options : {BackendOptions{}, avx2}) {
    auto b = make_cpu_backend(options);
    const bool distinct = p.packets.empty() || b->describe() != p.packets.front()->describe();
    if (b->describe().find("packets") != std::string::npos && distinct)
      p.packets.push_back(std::move(b));
  }
  return !p.packets.empty();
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
void expect_same_image(const RenderRequest& r, Paths& p, const std::string& what) {
  const Rendered b = render(*p.scalar, r);
  EXPECT_GT(b.samples, 0u) << what;
  for (auto& packets : p.packets) {
    const Rendered a = render(*packets, r);
    const std::string where = what + ", " + packets->describe();
    ASSERT_EQ(a.rgb.size(), b.rgb.size()) << where;
    const auto d = compare_float(a.rgb, b.rgb, 1e-4);
    EXPECT_EQ(d.share_over, 0.0) << where << " max " << d.max;
    EXPECT_NEAR(double(a.samples), double(b.samples), 1e-3 * double(b.samples) + 1) << where;
  }
}

TEST(PacketRenderer, MatchesOneRayAtATimeOverCamerasTimesAndEffects) {
  Paths p;
  if (!make_paths(p)) GTEST_SKIP() << "this CPU has neither AVX-512 nor AVX2: no packets here";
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
  Paths p;
  if (!make_paths(p)) GTEST_SKIP() << "this CPU has neither AVX-512 nor AVX2: no packets here";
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
  Paths p;
  if (!make_paths(p)) GTEST_SKIP() << "this CPU has neither AVX-512 nor AVX2: no packets here";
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
