#include "kernels/field/grid_index.h"

#include <gtest/gtest.h>

#include <set>

namespace hvc {
namespace {

TEST(VoxelIndex, IsXFastestAndABijectionOnUnequalDimensions) {
  const GridDims d{3, 5, 7};
  EXPECT_EQ(voxel_index(d, 1, 0, 0), 1u);
  EXPECT_EQ(voxel_index(d, 0, 1, 0), 3u);
  EXPECT_EQ(voxel_index(d, 0, 0, 1), 15u);
  std::set<std::size_t> seen;
  for (int k = 0; k < d.nz; ++k)
    for (int j = 0; j < d.ny; ++j)
      for (int i = 0; i < d.nx; ++i) {
        const std::size_t idx = voxel_index(d, i, j, k);
        EXPECT_LT(idx, d.count());
        seen.insert(idx);
        const VoxelCoord c = voxel_coord(d, idx);
        EXPECT_EQ(c.i, i);
        EXPECT_EQ(c.j, j);
        EXPECT_EQ(c.k, k);
      }
  EXPECT_EQ(seen.size(), d.count());
}

TEST(VoxelIndex, DoesNotOverflowOnLargeGrids) {
  const GridDims d{2048, 2048, 1024};
  EXPECT_EQ(d.count(), std::size_t(1) << 32);
  EXPECT_EQ(voxel_index(d, 2047, 2047, 1023), (std::size_t(1) << 32) - 1);
}

TEST(VoxelInBounds, RejectsEachAxisSeparately) {
  const GridDims d{2, 3, 4};
  EXPECT_TRUE(voxel_in_bounds(d, 1, 2, 3));
  EXPECT_FALSE(voxel_in_bounds(d, 2, 0, 0));
  EXPECT_FALSE(voxel_in_bounds(d, 0, 3, 0));
  EXPECT_FALSE(voxel_in_bounds(d, 0, 0, -1));
}

}  // namespace
}  // namespace hvc
