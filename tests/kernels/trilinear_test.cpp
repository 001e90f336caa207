#include "kernels/field/trilinear.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace hvc {
namespace {

// A linear function is reproduced exactly by trilinear interpolation.
TEST(SampleTrilinear, ReproducesLinearFunctionsOnNonCubicGrids) {
  const GridDims d{4, 7, 3};
  std::vector<double> v(d.count());
  auto f = [](double x, double y, double z) { return 1.0 + 2.0 * x - 3.0 * y + 0.5 * z; };
  for (int k = 0; k < d.nz; ++k)
    for (int j = 0; j < d.ny; ++j)
      for (int i = 0; i < d.nx; ++i) v[voxel_index(d, i, j, k)] = f(i, j, k);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(0, 3), uy(0, 6), uz(0, 2);
  for (int n = 0; n < 1000; ++n) {
    const Vec3d p{ux(rng), uy(rng), uz(rng)};
    EXPECT_NEAR(sample_trilinear(v.data(), d, p), f(p.x, p.y, p.z), 1e-12);
  }
}

TEST(SampleTrilinear, ClampsOutsideAndAtTheBorderAndStaysFinite) {
  const GridDims d{2, 2, 2};
  const std::vector<float> v = {0, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_FLOAT_EQ(sample_trilinear(v.data(), d, Vec3f{-5, -5, -5}), 0.0f);
  EXPECT_FLOAT_EQ(sample_trilinear(v.data(), d, Vec3f{1, 1, 1}), 7.0f);
  EXPECT_FLOAT_EQ(sample_trilinear(v.data(), d, Vec3f{9, 9, 9}), 7.0f);
  EXPECT_TRUE(std::isfinite(sample_trilinear(v.data(), d, Vec3f{NAN, 0.5f, INFINITY})));
}

TEST(SampleTrilinear, HandlesSingleVoxelAxes) {
  const GridDims d{1, 3, 1};
  const std::vector<float> v = {1, 2, 4};
  EXPECT_FLOAT_EQ(sample_trilinear(v.data(), d, Vec3f{0.7f, 1.5f, 0.2f}), 3.0f);
}

}  // namespace
}  // namespace hvc
