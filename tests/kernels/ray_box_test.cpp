// Ray/box intersection against axis-aligned and non-orthogonal grid bounds, including the cases
// that break naive slab tests: zero direction components, rays in a face plane, rays that start
// inside, grazing rays and rays through an edge or a corner.
#include "kernels/render/ray_box.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace hvc {
namespace {

GridGeometryT<float> unit_geometry() {
  GridGeometryT<float> g;
  g.axes = mat3_from_columns(Vec3f{1, 0, 0}, Vec3f{0, 1, 0}, Vec3f{0, 0, 1});
  g.inverse_axes = inverse(g.axes);
  return g;
}

const GridDims kDims{5, 4, 3};  // box [0,4]x[0,3]x[0,2]

TEST(RayBox, AxisParallelRayThroughTheBoxGetsTheSlabSpan) {
  const RaySpan s = ray_grid_span(unit_geometry(), kDims, {{-2, 1.5f, 1}, {1, 0, 0}}, 0.0f);
  ASSERT_TRUE(s.hit());
  EXPECT_FLOAT_EQ(s.t_enter, 2.0f);
  EXPECT_FLOAT_EQ(s.t_exit, 6.0f);
}

TEST(RayBox, AxisParallelRayBesideTheBoxMisses) {
  EXPECT_FALSE(ray_grid_span(unit_geometry(), kDims, {{-2, 3.5f, 1}, {1, 0, 0}}, 0.0f).hit());
}

TEST(RayBox, RayLyingExactlyInAFacePlaneIsInsideNotNaN) {
  // y = 0 is the lower face: origin component equals the slab bound with a zero direction
  // component. A division-based slab test computes 0 * inf = NaN here.
  const RaySpan s = ray_grid_span(unit_geometry(), kDims, {{-1, 0, 0}, {1, 0, 0}}, 0.0f);
  ASSERT_TRUE(s.hit());
  EXPECT_FLOAT_EQ(s.t_enter, 1.0f);
  EXPECT_FLOAT_EQ(s.t_exit, 5.0f);
  const RaySpan top = ray_grid_span(unit_geometry(), kDims, {{2, 3, 2}, {0, 0, -1}}, 0.0f);
  ASSERT_TRUE(top.hit());  // an edge of the box, along z
  EXPECT_FLOAT_EQ(top.t_enter, 0.0f);
  EXPECT_FLOAT_EQ(top.t_exit, 2.0f);
}

TEST(RayBox, RayStartingInsideEntersAtItsOrigin) {
  const Vec3f d = Vec3f{1, 2, 0.5f} * (1.0f / length(Vec3f{1, 2, 0.5f}));
  const RaySpan s = ray_grid_span(unit_geometry(), kDims, {{2, 1, 1}, d}, 0.0f);
  ASSERT_TRUE(s.hit());
  EXPECT_FLOAT_EQ(s.t_enter, 0.0f);
  EXPECT_GT(s.t_exit, 0.0f);
}

TEST(RayBox, RayThroughACornerExactlyHitsAPoint) {
  const Vec3f d = Vec3f{1, 1, 1} * (1.0f / std::sqrt(3.0f));
  const RaySpan s = ray_grid_span(unit_geometry(), kDims, {{-1, -1, -1}, d}, 0.0f);
  ASSERT_TRUE(s.hit());
  EXPECT_NEAR(s.t_enter, std::sqrt(3.0f), 1e-5f);
}

TEST(RayBox, GrazingRayJustOutsideMissesAndJustInsideHits) {
  EXPECT_FALSE(ray_grid_span(unit_geometry(), kDims, {{-1, 3.0001f, 1}, {1, 0, 0}}, 0.0f).hit());
  EXPECT_TRUE(ray_grid_span(unit_geometry(), kDims, {{-1, 2.9999f, 1}, {1, 0, 0}}, 0.0f).hit());
}

TEST(RayBox, RandomRaysAgreeWithPointMembershipOnANonOrthogonalGrid) {
  GridGeometryT<float> g;
  g.origin = {-1, 2, 0.5f};
  g.axes = mat3_from_columns(Vec3f{0.3f, 0.05f, 0}, Vec3f{0.1f, 0.25f, 0}, Vec3f{0, 0.07f, 0.4f});
  g.inverse_axes = inverse(g.axes);
  const GridDims dims{11, 7, 9};
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-4.0f, 6.0f);
  // Inside the box grown (margin > 0) or shrunk (margin < 0) by `margin` voxels.
  auto inside = [&](Vec3f p, float margin) {
    const Vec3f q = g.index_from_world(p);
    return q.x >= -margin && q.y >= -margin && q.z >= -margin && q.x <= dims.nx - 1 + margin &&
           q.y <= dims.ny - 1 + margin && q.z <= dims.nz - 1 + margin;
  };
  int hits = 0;
  for (int n = 0; n < 2000; ++n) {
    Vec3f o{u(rng), u(rng), u(rng)}, d{u(rng), u(rng), u(rng)};
    if (n % 5 == 0) d[n % 3] = 0.0f;  // many with a zero component
    if (length(d) < 1e-3f) continue;
    d = d * (1.0f / length(d));
    const RaySpan s = ray_grid_span(g, dims, {o, d}, 0.0f);
    if (s.hit()) {
      ASSERT_TRUE(std::isfinite(s.t_enter) && std::isfinite(s.t_exit));
    }
    if (s.hit()) {
      ++hits;
      for (float w : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) {
        EXPECT_TRUE(inside(o + d * (s.t_enter + w * (s.t_exit - s.t_enter)), 1e-3f));
      }
    } else {
      for (float t = 0.0f; t < 20.0f; t += 0.005f) ASSERT_FALSE(inside(o + d * t, -1e-2f));
    }
  }
  EXPECT_GT(hits, 100);
}

// Sub-boxes of the grid: the renderer's band and overlay boxes (MarchParams).
TEST(RayBox, ClippingToASubBoxKeepsThePartOfTheSpanInsideIt) {
  const Vec3f o{-2, 1.5f, 1}, d{1, 0, 0};
  const RaySpan grid = ray_index_box_span(o, d, grid_index_box(kDims), 0.0f);
  const RaySpan s = clip_span(grid, o, d, IndexBox{{1, 1, 0}, {2, 2, 2}});
  ASSERT_TRUE(s.hit());
  EXPECT_FLOAT_EQ(s.t_enter, 3.0f);
  EXPECT_FLOAT_EQ(s.t_exit, 4.0f);
  // A box reaching past the grid is cut to the grid's span.
  const RaySpan wide = clip_span(grid, o, d, IndexBox{{-5, -5, -5}, {9, 9, 9}});
  EXPECT_FLOAT_EQ(wide.t_enter, grid.t_enter);
  EXPECT_FLOAT_EQ(wide.t_exit, grid.t_exit);
}

TEST(RayBox, UnboundedBoxKeepsTheSpanAndEmptyBoxIsNeverHit) {
  const Vec3f o{-2, 1.5f, 0}, d{0.8f, 0.0f, 0.6f};
  const RaySpan grid = ray_index_box_span(o, d, grid_index_box(kDims), 0.0f);
  ASSERT_TRUE(grid.hit());
  const RaySpan all = clip_span(grid, o, d, IndexBox{});
  EXPECT_FLOAT_EQ(all.t_enter, grid.t_enter);
  EXPECT_FLOAT_EQ(all.t_exit, grid.t_exit);
  const IndexBox empty{{1, 1, 1}, {0, 0, 0}};
  EXPECT_TRUE(empty.empty());
  EXPECT_FALSE(clip_span(grid, o, d, empty).hit());
  // Empty on one axis only, with the ray's zero component on another.
  const IndexBox empty_in_y{{0, 2, 0}, {4, 1, 2}};
  EXPECT_FALSE(clip_span(grid, o, d, empty_in_y).hit());
}

TEST(RayBox, BoxBesideTheRayIsMissedEvenInsideTheGridSpan) {
  const Vec3f o{-2, 1.5f, 1}, d{1, 0, 0};
  const RaySpan grid = ray_index_box_span(o, d, grid_index_box(kDims), 0.0f);
  const IndexBox above{{0, 2, 0}, {4, 3, 2}};
  EXPECT_FALSE(clip_span(grid, o, d, above).hit());
  // Behind the span's start (t_enter is the lower bound).
  const IndexBox behind{{0, 0, 0}, {2, 3, 2}};
  EXPECT_FALSE(clip_span(RaySpan{5.5f, 6.0f}, o, d, behind).hit());
}

}  // namespace
}  // namespace hvc
