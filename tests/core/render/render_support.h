// Shared pieces of the renderer tests: the built-in scene (loaded once), variants of it, and
// image comparison with an explicit per-pixel tolerance and share of differing pixels.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/field/volume_layout.h"
#include "core/render/renderer.h"
#include "core/scene/scene.h"

namespace hvc::testing {

inline std::shared_ptr<const Scene> builtin_scene() {
  static const std::shared_ptr<const Scene> scene = [] {
    auto s = load_builtin_scene("hcn-hnc");
    EXPECT_TRUE(s.ok()) << s.status().to_string();
    return std::make_shared<const Scene>(std::move(s).value());
  }();
  return scene;
}

// The built-in scene with its spec edited by `edit` (and validated again).
template <typename Edit>
std::shared_ptr<const Scene> builtin_variant(Edit&& edit) {
  hvcast::v1::Scene spec = builtin_scene()->spec;
  edit(spec);
  auto s = compile_scene(spec, builtin_scene()->series);
  EXPECT_TRUE(s.ok()) << s.status().to_string();
  return std::make_shared<const Scene>(std::move(s).value());
}

inline hvcast::v1::SceneNode* find_node(hvcast::v1::Scene& spec, const std::string& id) {
  for (auto& n : *spec.mutable_nodes())
    if (n.id() == id) return &n;
  return nullptr;
}

inline RenderRequest framed_request(const Scene& scene, int w, int h, double azimuth = 20,
                                    double elevation = 25) {
  RenderRequest r;
  r.width = w;
  r.height = h;
  r.camera = framing_camera(volume_layout(scene.series->grid()), azimuth, elevation);
  r.outputs.rgb_float = true;
  return r;
}

// The built-in scene's effects with changes, for comparisons over effects: 0 all of them (the
// scene's, with the highlight it leaves off by default), 1 emission-absorption, 2 no shading,
// 3 no overlay or highlight, 4 the bare integral (emission-absorption with none of them).
constexpr int kEffectVariants = 5;
inline hvcast::v1::Effects effects_variant(int variant) {
  hvcast::v1::Effects fx = builtin_scene()->spec.effects();
  fx.set_isosurface_highlight(true);
  if (variant == 1) fx.set_optical_model(hvcast::v1::Effects::EMISSION_ABSORPTION);
  if (variant == 2) fx.set_shading(false);
  if (variant == 3) {
    fx.set_balls_and_sticks(false);
    fx.set_isosurface_highlight(false);
  }
  if (variant == 4) {
    fx.set_optical_model(hvcast::v1::Effects::EMISSION_ABSORPTION);
    fx.set_shading(false);
    fx.set_balls_and_sticks(false);
    fx.set_isosurface_highlight(false);
  }
  return fx;
}

struct ImageDifference {
  double rmse = 0;        // over channels, in [0, 1] units
  double max = 0;         // largest channel difference
  double share_over = 0;  // share of pixels with a channel difference over the tolerance
};

inline ImageDifference compare_float(const std::vector<float>& a, const std::vector<float>& b,
                                     double tolerance) {
  ImageDifference d;
  EXPECT_EQ(a.size(), b.size());
  std::size_t over = 0;
  for (std::size_t p = 0; p + 2 < a.size(); p += 3) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) {
      const double e = std::fabs(double(a[p + c]) - double(b[p + c]));
      d.rmse += e * e;
      worst = std::max(worst, e);
    }
    d.max = std::max(d.max, worst);
    if (worst > tolerance) ++over;
  }
  d.rmse = std::sqrt(d.rmse / double(a.size()));
  d.share_over = double(over) / double(a.size() / 3);
  return d;
}

inline std::vector<float> to_float(const std::vector<std::uint8_t>& rgb8) {
  std::vector<float> f(rgb8.size());
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = float(rgb8[i]) / 255.0f;
  return f;
}

inline void expect_finite_in_range(const RenderOutput& out, const std::string& what) {
  ASSERT_FALSE(out.rgb.empty()) << what;
  for (float v : out.rgb) {
    ASSERT_TRUE(std::isfinite(v)) << what;
    ASSERT_GE(v, 0.0f) << what;
    ASSERT_LE(v, 1.5f) << what;  // specular may exceed 1 before the 8-bit clamp, within reason
  }
}

}  // namespace hvc::testing
