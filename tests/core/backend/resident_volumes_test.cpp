// Node volumes where the backend computes them: a backend with a device keeps each node
// operation's result there and chains the next operation on it, giving exactly what the same
// operations give through host copies; the host gets the values on demand, once, from any
// thread; renders read resident volumes as they read host ones; and a copy that cannot be
// brought back is reported, not a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "core/backend/backends.h"
#include "core/backend/node_volumes.h"
#include "core/field/grid.h"
#include "core/field/volume_layout.h"
#include "core/render/render_support.h"
#include "core/scene/evaluator.h"
#include "kernels/sdf/sdf_ops.h"
#include "kernels/sdf/sdf_primitives.h"

namespace hvc {
namespace {

using testing::small_layout;
using testing::two_centre_density;

class ResidentVolumes : public testing::OnEveryRenderPath {
 protected:
  bool has_device() const { return GetParam() == "cuda"; }
  // Where the backend computes: resident on a device, on the host for the CPU.
  void expect_where_computed(const NodeVolume& v, const char* what) const {
    EXPECT_EQ(v.resident() != nullptr, has_device()) << what;
  }
};
HVC_ON_EVERY_BACKEND(ResidentVolumes);

TEST_P(ResidentVolumes, ANodeChainRunsWhereTheBackendComputesAndGivesWhatHostCopiesGive) {
  Backend& b = backend();
  const VolumeLayout l = small_layout();
  const std::vector<float> field = two_centre_density(l);
  DistanceTransformSettings settings;
  settings.seeds.isovalue = 0.05f;
  settings.seeds.log_space = true;
  const std::vector<SdfPrimitive> atoms = {{{-0.6f, 0, 0}, {-0.6f, 0, 0}, 0.4f},
                                           {{-0.6f, 0, 0}, {0.7f, 0.2f, 0}, 0.1f}};
  TransferFunctionParams tf;
  tf.surface_extinction = 6.0f;
  const Vec3f light{0.3f, -0.4f, 0.87f};
  const Vec3f ratio{1, 1, 1};

  // Device to device (on a device): surface, balls and sticks, their union, its light.
  auto surface = b.make_signed_distance(NodeVolume(l, field), settings);
  ASSERT_TRUE(surface.ok()) << surface.status().to_string();
  auto overlay = b.make_primitives(l, atoms, grid_diagonal(l));
  ASSERT_TRUE(overlay.ok());
  auto both = b.make_combination(SdfCombine::kSmoothUnion, 0.3f, **surface, **overlay);
  ASSERT_TRUE(both.ok());
  auto sigma = b.make_extinction(**both, l, ratio, tf);
  ASSERT_TRUE(sigma.ok());
  auto lit = b.make_transmittance(**sigma, light);
  ASSERT_TRUE(lit.ok()) << lit.status().to_string();
  for (const auto& [v, what] : {std::pair{&*surface, "surface"},
                                {&*overlay, "overlay"},
                                {&*both, "union"},
                                {&*sigma, "extinction"},
                                {&*lit, "light"}}) {
    expect_where_computed(**v, what);
  }

  // The same chain with every result brought to the host and sent back.
  std::vector<float> h_surface, h_overlay, h_both, h_sigma, h_lit;
  ASSERT_TRUE(b.signed_distance(l, field, settings, h_surface).ok());
  ASSERT_TRUE(b.voxelise_primitives(l, atoms, grid_diagonal(l), h_overlay).ok());
  ASSERT_TRUE(b.combine_sdf(SdfCombine::kSmoothUnion, 0.3f, h_surface, h_overlay, h_both).ok());
  ASSERT_TRUE(b.extinction_volume(l, h_both, l, ratio, tf, h_sigma).ok());
  ASSERT_TRUE(b.light_transmittance(l, h_sigma, light, h_lit).ok());
  EXPECT_EQ((*surface)->values(), h_surface);
  EXPECT_EQ((*overlay)->values(), h_overlay);
  EXPECT_EQ((*both)->values(), h_both);
  EXPECT_EQ((*sigma)->values(), h_sigma);
  EXPECT_EQ((*lit)->values(), h_lit);
}

TEST_P(ResidentVolumes, AResidentCopyHasTheHostValuesAndMixesWithHostInputs) {
  Backend& b = backend();
  const VolumeLayout l = small_layout();
  const std::vector<float> field = two_centre_density(l);
  auto host = std::make_shared<const NodeVolume>(l, field);
  auto resident = b.make_resident(host);
  ASSERT_TRUE(resident.ok());
  expect_where_computed(**resident, "resident copy");
  if (!has_device()) {
    EXPECT_EQ(resident->get(), host.get()) << "the CPU keeps the volume itself";
  }
  EXPECT_EQ((*resident)->values(), field);
  // Twice resident is the same volume.
  auto again = b.make_resident(*resident);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->get(), resident->get());
  // One input resident, the other on the host.
  auto diff = b.make_combination(SdfCombine::kDifference, 0.0f, **resident, *host);
  ASSERT_TRUE(diff.ok());
  for (std::size_t i = 0; i < field.size(); ++i) {
    ASSERT_EQ((*diff)->values()[i], combine_sdf(SdfCombine::kDifference, field[i], field[i], 0.0f));
  }
}

TEST_P(ResidentVolumes, ValuesComeToTheHostOnceWhicheverThreadsAsk) {
  Backend& b = backend();
  const VolumeLayout l = small_layout();
  auto made = b.make_primitives(l, {{{0, 0, 0}, {0.5f, 0, 0}, 0.3f}}, 9.0f);
  ASSERT_TRUE(made.ok());
  const NodeVolume& v = **made;
  std::vector<const float*> seen(8, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < seen.size(); ++t)
    threads.emplace_back([&, t] { seen[t] = v.values().data(); });
  for (auto& t : threads) t.join();
  for (const float* p : seen) EXPECT_EQ(p, seen[0]) << "one host copy";
  ASSERT_EQ(v.values().size(), l.dims.count());
  EXPECT_TRUE(v.wait_ready().ok());
  const Vec3f p = l.geometry.world_from_index({3, 4, 5});
  EXPECT_NEAR(v.values()[voxel_index(l.dims, 3, 4, 5)],
              sdf_capsule(p, {0, 0, 0}, {0.5f, 0, 0}, 0.3f), 1e-5f);
}

TEST_P(ResidentVolumes, TheEvaluatorsNodesStayWhereTheBackendComputesThem) {
  Backend& b = backend();
  auto scene = testing::builtin_scene();
  SceneEvaluator evaluator(scene, b);
  EvalRequest r;
  r.time = 0.45;  // between frames: the fields are warped by the backend
  auto out = evaluator.evaluate(r);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  for (const char* node : {"density", "surface"}) {
    const NodeVolume* v = out->volume(scene->find(node));
    ASSERT_NE(v, nullptr) << node;
    expect_where_computed(*v, node);
  }
  expect_where_computed(*out->volume(scene->lighting), "lighting");
}

// On CUDA both ways of reading volumes: the software filter over global memory (the fixture's)
// and hardware-filtered textures (the default), whose arrays are filled from the device copy.
TEST_P(ResidentVolumes, ARenderOfResidentVolumesEqualsARenderOfTheirHostCopies) {
  std::vector<Backend*> backends{&backend()};
  std::unique_ptr<Backend> textured;
  if (has_device()) {
    auto made = make_backend(BackendKind::kCuda);
    ASSERT_TRUE(made.ok());
    textured = std::move(made).value();
    backends.push_back(textured.get());
  }
  auto scene = testing::builtin_scene();
  for (Backend* b : backends) {
    SceneRenderer renderer(scene, *b);
    RenderRequest request = testing::framed_request(*scene, 96, 72);
    request.time = 0.45;
    auto frame = renderer.prepare(request);
    ASSERT_TRUE(frame.ok()) << frame.status().to_string();
    RenderFrame copied = *frame;
    for (auto* v : {&copied.geometry, &copied.colour, &copied.overlay, &copied.lighting}) {
      if (*v) *v = std::make_shared<const NodeVolume>(**v);  // a host copy
    }
    ASSERT_EQ(copied.geometry->resident(), nullptr);
    RenderOutput a, c;
    ASSERT_TRUE(b->render(*frame, {}, a).ok());
    ASSERT_TRUE(b->render(copied, {}, c).ok());
    EXPECT_EQ(a.rgb8, c.rgb8) << b->describe();
    EXPECT_EQ(a.samples, c.samples) << b->describe();
  }
}

// A storage whose device has gone: its download fails.
class LostDeviceStorage final : public VolumeStorage {
 public:
  Status download(float*, std::size_t) const override { return internal_error("device lost"); }
  Status wait() const override { return internal_error("device lost"); }
};

TEST(NodeVolume, AValueDownloadThatFailsGivesNaNValuesAndAnErrorNotACrash) {
  VolumeLayout l;
  l.dims = {4, 3, 2};
  const NodeVolume v(l, std::make_unique<LostDeviceStorage>());
  EXPECT_EQ(v.size(), 24u);
  EXPECT_FALSE(v.wait_ready().ok());
  ASSERT_EQ(v.values().size(), 24u);
  for (float x : v.values()) EXPECT_TRUE(std::isnan(x));
}

TEST(NodeVolume, ACopyIsAHostVolumeWithTheSameValuesAndLayout) {
  VolumeLayout l;
  l.dims = {2, 2, 1};
  const NodeVolume v(l, std::vector<float>{1, 2, 3, 4});
  EXPECT_TRUE(v.wait_ready().ok());
  const NodeVolume copy(v);
  EXPECT_EQ(copy.resident(), nullptr);
  EXPECT_EQ(copy.values(), v.values());
  EXPECT_TRUE(same_layout(copy.layout, v.layout));
  EXPECT_EQ(copy.bytes(), 4 * sizeof(float));
}

}  // namespace
}  // namespace hvc
