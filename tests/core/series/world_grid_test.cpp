#include "core/series/world_grid.h"

#include <gtest/gtest.h>

#include "core/field/sampled_field.h"

namespace hvc {
namespace {

Grid box(Vec3d origin, double h, GridDims d) {
  return *Grid::create(d, origin, {h, 0, 0}, {0, h, 0}, {0, 0, h});
}

ScalarField linear_field(const Grid& g) {
  return testing::sampled_field(g, "linear",
                                [](Vec3d p) { return 1.0 + 0.5 * p.x - 0.25 * p.y + 2.0 * p.z; });
}

TEST(WorldGrid, IsTheUnionOfTheBoxesAtTheFinestSpacing) {
  const Grid a = box({0, 0, 0}, 0.2, {11, 11, 11});     // [0, 2]^3
  const Grid b = box({1, -1, 0.5}, 0.3, {11, 11, 11});  // [1, 4] x [-1, 2] x [0.5, 3.5]
  auto w = choose_world_grid({&a, &b}, 0);
  ASSERT_TRUE(w.ok());
  EXPECT_DOUBLE_EQ(w->spacing_bohr, 0.2);
  EXPECT_FALSE(w->coarsened);
  EXPECT_NEAR(w->grid.origin().x, 0, 1e-12);
  EXPECT_NEAR(w->grid.origin().y, -1, 1e-12);
  const Vec3d top =
      w->grid.world_from_voxel(w->grid.dims.nx - 1, w->grid.dims.ny - 1, w->grid.dims.nz - 1);
  EXPECT_GE(top.x, 4 - 1e-9);
  EXPECT_GE(top.y, 2 - 1e-9);
  EXPECT_GE(top.z, 3.5 - 1e-9);
}

TEST(WorldGrid, ABoundOnPointsCoarsensItAndSaysSo) {
  const Grid a = box({0, 0, 0}, 0.1, {101, 101, 101});
  auto w = choose_world_grid({&a}, 100000);
  ASSERT_TRUE(w.ok());
  EXPECT_TRUE(w->coarsened);
  EXPECT_LE(w->grid.dims.count(), 100000u);
  EXPECT_GT(w->spacing_bohr, 0.1);
  EXPECT_DOUBLE_EQ(w->finest_spacing_bohr, 0.1);
}

TEST(WorldGrid, ResamplingKeepsAFieldInsideItsBoxAndPadsOutsideWithItsFarValue) {
  const Grid source = box({0, 0, 0}, 0.25, {9, 9, 9});         // [0, 2]^3
  const Grid world = box({-1, 0.1, 0.05}, 0.2, {16, 10, 10});  // reaches out to x = -1
  const ScalarField f = linear_field(source);
  const ResampleResult r = resample_field(f, world);
  EXPECT_DOUBLE_EQ(r.far_value, far_value_of(f));
  EXPECT_GT(r.padded_share, 0.2);
  EXPECT_LT(r.padded_share, 0.6);
  std::size_t n = 0, checked = 0;
  for (int k = 0; k < world.dims.nz; ++k)
    for (int j = 0; j < world.dims.ny; ++j)
      for (int i = 0; i < world.dims.nx; ++i, ++n) {
        const Vec3d p = world.world_from_voxel(i, j, k);
        const bool inside = p.x >= 0 && p.x <= 2 && p.y <= 2 && p.z <= 2;
        if (inside) {
          EXPECT_NEAR(r.field.values[n], 1.0 + 0.5 * p.x - 0.25 * p.y + 2.0 * p.z, 1e-9);
          ++checked;
        } else if (p.x < -1e-9) {
          EXPECT_DOUBLE_EQ(r.field.values[n], r.far_value);
        }
      }
  EXPECT_GT(checked, 100u);
}

}  // namespace
}  // namespace hvc
