// The scene tree's geometric nodes on every backend: voxelised primitives are the analytic
// distance at each voxel, set operations combine voxel by voxel, the extinction resample is the
// transfer function of the sampled shape, the stored gradient is the world gradient (exact for a
// linear field, skewed grids included; zero, not NaN, for a constant one), and CUDA gives the
// CPU's values.
#include <gtest/gtest.h>

#include <cmath>

#include "core/field/grid.h"
#include "core/field/volume_layout.h"
#include "tests/core/backend/backends.h"

namespace hvc {
namespace {

VolumeLayout skewed_layout() {
  return volume_layout(*Grid::create({21, 17, 13}, {-2.0, -1.6, -1.2}, {0.2, 0.0, 0.0},
                                     {0.03, 0.2, 0.0}, {0.0, 0.02, 0.2}));
}

class NodeOps : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_BACKEND(NodeOps);

TEST_P(NodeOps, VoxelisedPrimitivesAreTheAnalyticDistanceOnEveryBackend) {
  Backend* b = &backend();
  const VolumeLayout l = skewed_layout();
  const std::vector<SdfPrimitive> prims = {{{0.1f, 0.2f, 0.0f}, {0.1f, 0.2f, 0.0f}, 0.7f},
                                           {{-1.0f, 0.0f, 0.3f}, {0.8f, 0.4f, -0.2f}, 0.25f}};
  std::vector<float> out;
  ASSERT_TRUE(b->voxelise_primitives(l, prims, 99.0f, out).ok());
  ASSERT_EQ(out.size(), l.dims.count());
  for (int k = 0; k < l.dims.nz; k += 3)
    for (int j = 0; j < l.dims.ny; j += 2)
      for (int i = 0; i < l.dims.nx; ++i) {
        const Vec3f p = l.geometry.world_from_index({float(i), float(j), float(k)});
        const float exact = std::min(sdf_sphere(p, prims[0].a, prims[0].radius),
                                     sdf_capsule(p, prims[1].a, prims[1].b, prims[1].radius));
        EXPECT_NEAR(out[voxel_index(l.dims, i, j, k)], exact, 1e-5f) << b->describe();
      }
  ASSERT_TRUE(b->voxelise_primitives(l, {}, 99.0f, out).ok());
  for (float v : out) ASSERT_EQ(v, 99.0f) << "no primitives: the empty distance";
}

TEST_P(NodeOps, SetOperationsCombineVoxelByVoxelAndRefuseMismatchedInputs) {
  Backend* be = &backend();
  const std::vector<float> a = {-1.0f, 0.5f, 2.0f, 0.0f}, b = {0.25f, 0.4f, -3.0f, 0.1f};
  std::vector<float> out;
  for (SdfCombine op : {SdfCombine::kUnion, SdfCombine::kIntersection, SdfCombine::kDifference,
                        SdfCombine::kSmoothUnion}) {
    ASSERT_TRUE(be->combine_sdf(op, 0.5f, a, b, out).ok());
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_FLOAT_EQ(out[i], combine_sdf(op, a[i], b[i], 0.5f)) << be->describe();
  }
  EXPECT_FLOAT_EQ(out[1], 0.4f - 0.25f * 0.5f * 0.8f * 0.8f);  // smooth union of 0.5 and 0.4
  const Status s = be->combine_sdf(SdfCombine::kUnion, 0.0f, a, {1.0f}, out);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("4 and 1"), std::string::npos) << s.message();
}

TEST_P(NodeOps, ExtinctionIsTheTransferFunctionOfTheResampledShapeOnEveryBackend) {
  Backend* b = &backend();
  const VolumeLayout shape_layout = skewed_layout();
  std::vector<float> shape(shape_layout.dims.count());
  for (std::size_t i = 0; i < shape.size(); ++i) shape[i] = -1.2f + 0.013f * float(i % 190);
  VolumeLayout lit = shape_layout;
  lit.dims = {11, 9, 7};
  const Vec3f ratio{2.0f, 2.0f, 2.0f};
  TransferFunctionParams tf;
  std::vector<std::vector<float>> results;
  std::vector<float> sigma;
  ASSERT_TRUE(b->extinction_volume(shape_layout, shape, lit, ratio, tf, sigma).ok());
  ASSERT_EQ(sigma.size(), lit.dims.count());
  // Every other voxel of the shape: the resample hits voxel centres exactly.
  for (int k = 0; k < lit.dims.nz; ++k)
    for (int j = 0; j < lit.dims.ny; ++j)
      for (int i = 0; i < lit.dims.nx; ++i) {
        const float d = shape[voxel_index(shape_layout.dims, 2 * i, 2 * j, 2 * k)];
        EXPECT_NEAR(sigma[voxel_index(lit.dims, i, j, k)], tf_extinction(tf, d), 1e-5f);
      }
  results.push_back(sigma);
  VolumeLayout too_big = lit;
  too_big.dims = {12, 9, 7};
  EXPECT_FALSE(b->extinction_volume(shape_layout, shape, too_big, ratio, tf, sigma).ok());
  // CUDA against the CPU where a device exists (the GPU machine); the CPU part above runs always.
  if (results.size() == 2) {
    for (std::size_t i = 0; i < results[0].size(); ++i)
      EXPECT_NEAR(results[0][i], results[1][i], 1e-6f);
  }
}

// A linear field on a skewed grid: its world gradient is `slope` at every voxel.
NodeVolume linear_field(Vec3f slope) {
  const VolumeLayout l = volume_layout(*Grid::create({9, 7, 6}, {-1.0, -0.5, 0.25}, {0.3, 0.0, 0.0},
                                                     {0.08, 0.25, 0.0}, {0.05, -0.04, 0.35}));
  std::vector<float> values(l.dims.count());
  for (int k = 0; k < l.dims.nz; ++k)
    for (int j = 0; j < l.dims.ny; ++j)
      for (int i = 0; i < l.dims.nx; ++i) {
        const Vec3f p = l.geometry.world_from_index(Vec3f{float(i), float(j), float(k)});
        values[voxel_index(l.dims, i, j, k)] = dot(slope, p) - 0.2f;
      }
  return NodeVolume(l, std::move(values));
}

TEST_P(NodeOps, TheStoredGradientIsTheExactWorldGradientOfALinearFieldOnASkewedGrid) {
  const Vec3f slope{0.6f, -0.3f, 0.74f};
  const NodeVolume sdf = linear_field(slope);
  const GridDims d = sdf.layout.dims;
  auto g = backend().make_gradient(sdf);
  ASSERT_TRUE(g.ok()) << g.status().to_string();
  for (const auto& v : *g) {
    ASSERT_EQ(v->size(), d.count());
    EXPECT_TRUE(same_layout(v->layout, sdf.layout));
  }
  // Inside (the border's differences are one-sided, halved by the clamp).
  for (int k = 1; k + 1 < d.nz; ++k)
    for (int j = 1; j + 1 < d.ny; ++j)
      for (int i = 1; i + 1 < d.nx; ++i)
        for (std::size_t a = 0; a < 3; ++a) {
          EXPECT_NEAR((*g)[a]->values()[voxel_index(d, i, j, k)], slope[static_cast<int>(a)], 1e-4f)
              << "voxel " << i << "," << j << "," << k << " axis " << a;
        }
  if (GetParam() == "cuda") {  // the CPU's values, border included
    auto cpu = make_cpu_backend()->make_gradient(sdf);
    ASSERT_TRUE(cpu.ok());
    for (std::size_t a = 0; a < 3; ++a)
      for (std::size_t n = 0; n < d.count(); ++n)
        ASSERT_NEAR((*g)[a]->values()[n], (*cpu)[a]->values()[n], 1e-6f) << "axis " << a;
  }
}

TEST_P(NodeOps, TheStoredGradientOfAConstantFieldIsZeroNotNaN) {
  const VolumeLayout l =
      volume_layout(*Grid::create({4, 4, 4}, {0, 0, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 0.5}));
  auto g = backend().make_gradient(NodeVolume(l, std::vector<float>(l.dims.count(), 1.5f)));
  ASSERT_TRUE(g.ok());
  for (const auto& v : *g)
    for (float x : v->values()) EXPECT_EQ(x, 0.0f);
  EXPECT_FALSE(backend().make_gradient(NodeVolume(l, std::vector<float>(3, 1.0f))).ok())
      << "values that do not fill the grid";
}

}  // namespace
}  // namespace hvc
