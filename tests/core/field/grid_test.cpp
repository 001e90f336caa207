#include "core/field/grid.h"

#include <gtest/gtest.h>

namespace hvc {
namespace {

TEST(Grid, RefusesNonPositiveDimensionsAndNonFiniteGeometry) {
  EXPECT_FALSE(Grid::create({0, 1, 1}, {}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}).ok());
  EXPECT_FALSE(Grid::create({1, 1, 1}, {NAN, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}).ok());
}

TEST(Grid, RefusesNearlyDependentAxesAtAnyScale) {
  // Tiny but independent axes are fine; a sliver of a voxel is degenerate.
  EXPECT_TRUE(Grid::create({2, 2, 2}, {}, {1e-6, 0, 0}, {0, 1e-6, 0}, {0, 0, 1e-6}).ok());
  EXPECT_FALSE(Grid::create({2, 2, 2}, {}, {1, 0, 0}, {1, 1e-10, 0}, {0, 0, 1}).ok());
}

TEST(Grid, ComparesGridsWithinATolerance) {
  const Grid a = *Grid::create({3, 4, 5}, {1, 2, 3}, {0.2, 0, 0}, {0, 0.2, 0}, {0, 0, 0.2});
  const Grid b = *Grid::create({3, 4, 5}, {1, 2, 3 + 1e-8}, {0.2, 0, 0}, {0, 0.2, 0}, {0, 0, 0.2});
  const Grid c = *Grid::create({3, 5, 4}, {1, 2, 3}, {0.2, 0, 0}, {0, 0.2, 0}, {0, 0, 0.2});
  EXPECT_TRUE(a.same_as(b));
  EXPECT_FALSE(a.same_as(c));
  EXPECT_FALSE(a.same_as(b, 1e-10));
}

}  // namespace
}  // namespace hvc
