// The precomputed normal method: the stored gradient is the central difference of the SDF in
// world space (exact for a linear field, skewed grids included), and images drawn with it match
// those drawn with central differences at the sample, on every backend, from fewer samples.
#include "core/render/gradient_volume.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "core/backend/backends.h"
#include "core/field/grid.h"
#include "core/field/volume_layout.h"
#include "core/render/render_support.h"
#include "test_support.h"

namespace hvc {
namespace {

TEST(GradientVolume, IsTheExactWorldGradientOfALinearFieldOnASkewedGrid) {
  auto grid = Grid::create({9, 7, 6}, {-1.0, -0.5, 0.25}, {0.3, 0.0, 0.0}, {0.08, 0.25, 0.0},
                           {0.05, -0.04, 0.35});
  ASSERT_TRUE(grid.ok());
  NodeVolume sdf;
  sdf.layout = volume_layout(*grid);
  const Vec3f slope{0.6f, -0.3f, 0.74f};
  const GridDims d = sdf.layout.dims;
  sdf.mutable_values().resize(d.count());
  for (int k = 0; k < d.nz; ++k)
    for (int j = 0; j < d.ny; ++j)
      for (int i = 0; i < d.nx; ++i) {
        const Vec3f p = sdf.layout.geometry.world_from_index(Vec3f{float(i), float(j), float(k)});
        sdf.mutable_values()[voxel_index(d, i, j, k)] = dot(slope, p) - 0.2f;
      }
  const auto g = precompute_gradient(sdf);
  for (int k = 1; k + 1 < d.nz; ++k)
    for (int j = 1; j + 1 < d.ny; ++j)
      for (int i = 1; i + 1 < d.nx; ++i)
        for (int a = 0; a < 3; ++a) {
          EXPECT_NEAR(g[a]->values()[voxel_index(d, i, j, k)], slope[a], 1e-4f)
              << "voxel " << i << "," << j << "," << k << " axis " << a;
        }
  for (const auto& v : g) EXPECT_EQ(v->layout.dims.count(), d.count());
}

TEST(GradientVolume, ZeroGradientOfAConstantFieldIsZeroNotNaN) {
  auto grid = Grid::create({4, 4, 4}, {0, 0, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 0.5});
  ASSERT_TRUE(grid.ok());
  NodeVolume sdf;
  sdf.layout = volume_layout(*grid);
  sdf.mutable_values().assign(sdf.layout.dims.count(), 1.5f);
  for (const auto& v : precompute_gradient(sdf))
    for (float x : v->values()) EXPECT_EQ(x, 0.0f);
}

class GradientVolumeOnEachBackend : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_RENDER_PATH(GradientVolumeOnEachBackend);

TEST_P(GradientVolumeOnEachBackend,
       PrecomputedNormalsDrawTheCentralDifferenceImageFromFewerSamples) {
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

}  // namespace
}  // namespace hvc
