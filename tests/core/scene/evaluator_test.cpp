// Proves each "only what is needed, only when it changed" sentence with the counters.
#include "core/scene/evaluator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "kernels/field/trilinear.h"

namespace hvc {
namespace {

std::shared_ptr<const Scene> builtin() {
  static std::shared_ptr<const Scene> scene = [] {
    auto s = load_builtin_scene("hcn-hnc");
    EXPECT_TRUE(s.ok()) << s.status().to_string();
    return std::make_shared<const Scene>(std::move(s).value());
  }();
  return scene;
}

// The built-in scene on a one-frame series (the HCN frame): nothing in it depends on time.
std::shared_ptr<const Scene> static_scene() {
  std::vector<SeriesFrame> frames = {builtin()->series->frame(0)};
  auto series = std::make_shared<const FieldSeries>(*FieldSeries::create(std::move(frames)));
  auto s = compile_scene(builtin()->spec, series);
  EXPECT_TRUE(s.ok()) << s.status().to_string();
  return std::make_shared<const Scene>(std::move(s).value());
}

std::uint64_t evals(const SceneEvaluator& e, const std::string& node) {
  const auto& m = e.counters().evaluations_by_node;
  const auto it = m.find(node);
  return it == m.end() ? 0 : it->second;
}

TEST(SceneEvaluator, EvaluatesOnlyThePlannedNodes) {
  auto cpu = make_cpu_backend();
  SceneEvaluator e(builtin(), *cpu);
  EvalRequest r;
  r.time = 0.3;
  auto out = e.evaluate(r);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  for (const char* n : {"density", "esp", "surface", "balls", "sticks", "overlay", "light"})
    EXPECT_EQ(evals(e, n), 1u) << n;
  EXPECT_EQ(e.counters().evaluations, 7u);
  EXPECT_EQ(e.counters().bytes_resident,
            7 * builtin()->series->grid().dims.count() * sizeof(float));
}

TEST(SceneEvaluator, MovingTheCameraReEvaluatesNothing) {
  auto cpu = make_cpu_backend();
  SceneEvaluator e(builtin(), *cpu);
  EvalRequest r;
  r.time = 0.5;
  ASSERT_TRUE(e.evaluate(r).ok());
  const auto before = e.counters().evaluations;
  ASSERT_TRUE(e.evaluate(r).ok());  // a camera change is not an input of any node
  EXPECT_EQ(e.counters().evaluations, before);
  EXPECT_EQ(e.counters().cache_hits, 7u);
}

TEST(SceneEvaluator, ChangingTimeReEvaluatesOnlyTimeDependentNodes) {
  auto cpu = make_cpu_backend();
  SceneEvaluator moving(builtin(), *cpu);
  EvalRequest r;
  r.time = 0.1;
  ASSERT_TRUE(moving.evaluate(r).ok());
  r.time = 0.2;
  ASSERT_TRUE(moving.evaluate(r).ok());
  EXPECT_EQ(moving.counters().evaluations, 14u);  // every volume node here follows the path
  EXPECT_EQ(evals(moving, "surface"), 2u);

  SceneEvaluator still(static_scene(), *cpu);
  r.time = 0.1;
  ASSERT_TRUE(still.evaluate(r).ok());
  r.time = 0.9;
  ASSERT_TRUE(still.evaluate(r).ok());
  EXPECT_EQ(still.counters().evaluations, 7u);  // a one-frame series: nothing depends on time
  for (int i = 0; i < static_cast<int>(still.scene().nodes.size()); ++i)
    EXPECT_FALSE(still.time_dependent(i));
}

TEST(SceneEvaluator, ChangingTheLightReEvaluatesOnlyTheLightingVolume) {
  auto cpu = make_cpu_backend();
  SceneEvaluator e(builtin(), *cpu);
  EvalRequest r;
  r.time = 0.4;
  ASSERT_TRUE(e.evaluate(r).ok());
  r.light_direction = Vec3f{1.0f, 0.2f, 0.1f};
  ASSERT_TRUE(e.evaluate(r).ok());
  EXPECT_EQ(evals(e, "light"), 2u);
  EXPECT_EQ(evals(e, "surface"), 1u);
  EXPECT_EQ(e.counters().evaluations, 8u);
}

TEST(SceneEvaluator, WithoutScatteringNeverBuildsALightingVolume) {
  auto cpu = make_cpu_backend();
  SceneEvaluator e(builtin(), *cpu);
  EvalRequest r;
  hvcast::v1::Effects fx = builtin()->spec.effects();
  fx.set_optical_model(hvcast::v1::Effects::EMISSION_ABSORPTION);
  fx.set_balls_and_sticks(false);
  r.effects = fx;
  ASSERT_TRUE(e.evaluate(r).ok());
  EXPECT_EQ(evals(e, "light"), 0u);
  EXPECT_EQ(evals(e, "balls"), 0u);
  EXPECT_EQ(e.counters().evaluations, 3u);  // density, esp, surface
}

TEST(SceneEvaluator, AnAudioOnlyRequestBuildsNoOpticalVolumes) {
  auto cpu = make_cpu_backend();
  SceneEvaluator e(builtin(), *cpu);
  EvalRequest r;
  r.image = false;
  r.audio = true;
  auto out = e.evaluate(r);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(e.counters().evaluations, 0u);
  EXPECT_EQ(e.counters().bytes_resident, 0u);
  EXPECT_EQ(out->atoms.size(), 3u);  // the molecule the probes are measured on
}

TEST(SceneEvaluator, BoundsResidentVolumesByEvictingTheOldest) {
  auto cpu = make_cpu_backend();
  const std::size_t one = builtin()->series->grid().dims.count() * sizeof(float);
  SceneEvaluator e(builtin(), *cpu, 8 * one);
  EvalRequest r;
  for (double t : {0.1, 0.2, 0.3}) {
    r.time = t;
    ASSERT_TRUE(e.evaluate(r).ok());
    EXPECT_LE(e.counters().bytes_resident, 8 * one);
  }
  EXPECT_GE(e.counters().evictions, 12u);
}

TEST(SceneEvaluator, RefusesARequestThatCannotFitWithAClearError) {
  auto cpu = make_cpu_backend();
  SceneEvaluator e(builtin(), *cpu, 1000);
  auto out = e.evaluate(EvalRequest{});
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(out.status().message().find("over its bound of 1000 bytes"), std::string::npos);
}

TEST(SceneEvaluator, RefusesTimesOutsideThePath) {
  auto cpu = make_cpu_backend();
  SceneEvaluator e(builtin(), *cpu);
  EvalRequest r;
  r.time = 1.5;
  auto out = e.evaluate(r);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), StatusCode::kOutOfRange);
}

TEST(SceneEvaluator, ProducesFiniteVolumesWithTheSurfaceWhereTheDensityIsTheIsovalue) {
  auto cpu = make_cpu_backend();
  SceneEvaluator e(builtin(), *cpu);
  EvalRequest r;
  r.time = 0.55;
  auto out = e.evaluate(r);
  ASSERT_TRUE(out.ok());
  for (const auto& [node, v] : out->volumes)
    for (float x : v->values())
      ASSERT_TRUE(std::isfinite(x)) << builtin()->nodes[static_cast<std::size_t>(node)].id;
  const auto& density = out->volume(builtin()->find("density"))->values();
  const auto& sdf = out->volume(builtin()->find("surface"))->values();
  for (std::size_t i = 0; i < sdf.size(); ++i) EXPECT_EQ(sdf[i]<0.0f, density[i]> 0.001f) << i;
  const auto& t = out->volume(builtin()->lighting)->values();
  for (float x : t) ASSERT_TRUE(x >= 0.0f && x <= 1.0f);
  EXPECT_LT(*std::min_element(t.begin(), t.end()), 0.5f);  // the molecule casts a shadow
}

}  // namespace
}  // namespace hvc

namespace hvc {
namespace {

TEST(SceneEvaluator, LightingVolumeAtHalfResolutionCoversTheGridAndAgreesWithFullResolution) {
  auto cpu = make_cpu_backend();
  hvcast::v1::Scene spec = builtin()->spec;
  for (auto& n : *spec.mutable_nodes())
    if (n.has_lighting_volume()) n.mutable_lighting_volume()->set_resolution_scale(0.5);
  auto half_scene = compile_scene(spec, builtin()->series);
  ASSERT_TRUE(half_scene.ok());
  auto half = std::make_shared<const Scene>(std::move(half_scene).value());
  SceneEvaluator full_eval(builtin(), *cpu), half_eval(half, *cpu);
  EvalRequest r;
  r.time = 0.6;
  auto a = full_eval.evaluate(r);
  auto b = half_eval.evaluate(r);
  ASSERT_TRUE(a.ok() && b.ok());
  const NodeVolume& full = *a->volume(builtin()->lighting);
  const NodeVolume& low = *b->volume(half->lighting);
  const GridDims d = full.layout.dims;
  EXPECT_EQ(low.layout.dims.nx, (d.nx + 1) / 2);
  EXPECT_EQ(low.layout.dims.ny, (d.ny + 1) / 2);
  EXPECT_EQ(low.layout.dims.nz, (d.nz + 1) / 2);
  // Same world box: the far corner maps to the same point.
  const Vec3f far_full =
      full.layout.geometry.world_from_index({float(d.nx - 1), float(d.ny - 1), float(d.nz - 1)});
  const Vec3f far_low = low.layout.geometry.world_from_index({float(low.layout.dims.nx - 1),
                                                              float(low.layout.dims.ny - 1),
                                                              float(low.layout.dims.nz - 1)});
  EXPECT_NEAR(length(far_full - far_low), 0.0f, 1e-4f);
  // Transmittance sampled at the same world points differs little (mean under 0.02).
  double sum = 0;
  int count = 0;
  for (int k = 0; k < d.nz; k += 3)
    for (int j = 0; j < d.ny; j += 3)
      for (int i = 0; i < d.nx; i += 3) {
        const Vec3f p = full.layout.geometry.world_from_index({float(i), float(j), float(k)});
        const float t_low = sample_trilinear(low.values().data(), low.layout.dims,
                                             low.layout.geometry.index_from_world(p));
        const float t_full = full.values()[voxel_index(d, i, j, k)];
        ASSERT_GE(t_low, 0.0f);
        ASSERT_LE(t_low, 1.0f);
        sum += std::fabs(t_low - t_full);
        ++count;
      }
  EXPECT_LT(sum / count, 0.02);
  EXPECT_LT(b->volume(half->lighting)->bytes(), full.bytes() / 6);
}

}  // namespace
}  // namespace hvc
