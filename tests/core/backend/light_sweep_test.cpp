// The lighting volume's sweep on every backend, against the exact transmittance of a uniform
// medium: T(x) = exp(-sigma * distance from x to the box along the ray toward the light).
#include <gtest/gtest.h>

#include <cmath>

#include "core/field/grid.h"
#include "core/field/volume_layout.h"
#include "tests/core/backend/backends.h"

namespace hvc {
namespace {

VolumeLayout cube_layout(GridDims d, float h) {
  return volume_layout(*Grid::create(d, {0, 0, 0}, {h, 0, 0}, {0, h, 0}, {0, 0, h}));
}

// Distance from p to the box [0, ext] along -dir (toward the light).
float distance_to_box(Vec3f p, Vec3f dir, Vec3f ext) {
  float t = 3e38f;
  for (int a = 0; a < 3; ++a) {
    const float v = -dir[a];
    if (v > 0) t = std::min(t, (ext[a] - p[a]) / v);
    if (v < 0) t = std::min(t, -p[a] / v);
  }
  return t;
}

class LightSweepOnEachBackend : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_BACKEND(LightSweepOnEachBackend);

TEST_P(LightSweepOnEachBackend,
       MatchesTheExactTransmittanceOfAUniformMediumExactlyOnAxisAndCloselyOtherwise) {
  Backend* b = &backend();
  const GridDims d{24, 20, 28};
  const float h = 0.25f, sigma = 0.7f;
  const VolumeLayout l = cube_layout(d, h);
  const Vec3f ext{(d.nx - 1) * h, (d.ny - 1) * h, (d.nz - 1) * h};
  std::vector<float> extinction(d.count(), sigma);
  for (Vec3f dir :
       {Vec3f{0, 0, 1}, Vec3f{-1, 0, 0}, Vec3f{0.3f, -0.5f, 0.8f}, Vec3f{-0.7f, 0.7f, -0.1f}}) {
    const Vec3f n = dir * (1.0f / length(dir));
    std::vector<float> t;
    ASSERT_TRUE(b->light_transmittance(l, extinction, dir, t).ok());
    // Exact for axis-aligned light. For oblique light, bilinear reads of the previous slice smear
    // the steep edge where light enters a side face at a grazing angle, and that error travels
    // along the rays: bounded on average, up to 0.2 next to grazing faces (measured here).
    double sum = 0, worst = 0;
    for (int k = 0; k < d.nz; ++k)
      for (int j = 0; j < d.ny; ++j)
        for (int i = 0; i < d.nx; ++i) {
          const Vec3f p{i * h, j * h, k * h};
          const double want = std::exp(-sigma * distance_to_box(p, n, ext));
          const double err = std::fabs(t[voxel_index(d, i, j, k)] - want);
          sum += err;
          worst = std::max(worst, err);
        }
    const double mean = sum / static_cast<double>(d.count());
    const bool axis_aligned = (n.x == 0) + (n.y == 0) + (n.z == 0) == 2;
    std::printf("[ measure  ] %s dir (%.1f %.1f %.1f): mean error %.2e, max %.2e\n",
                b->describe().c_str(), dir.x, dir.y, dir.z, mean, worst);
    EXPECT_LT(axis_aligned ? worst : mean, axis_aligned ? 1e-5 : 0.03);
  }
}

TEST_P(LightSweepOnEachBackend, StaysInZeroToOneUnderHugeExtinctionAndRefusesAZeroDirection) {
  Backend* b = &backend();
  const GridDims d{8, 8, 8};
  const VolumeLayout l = cube_layout(d, 0.5f);
  std::vector<float> extinction(d.count(), 1e30f);  // transmittance underflows to 0
  std::vector<float> t;
  ASSERT_TRUE(b->light_transmittance(l, extinction, {1, 1, 1}, t).ok());
  for (float v : t) ASSERT_TRUE(v >= 0.0f && v <= 1.0f && std::isfinite(v));
  EXPECT_FALSE(b->light_transmittance(l, extinction, {0, 0, 0}, t).ok());
  EXPECT_FALSE(b->light_transmittance(l, extinction, {NAN, 0, 1}, t).ok());
}

}  // namespace
}  // namespace hvc

namespace hvc {
namespace {

// The CUDA graph is captured per call and updated or instantiated again when the slice count
// changes; every call, in any order of shapes and lights, must give what a launch per slice gives,
// and so must the tiles of several slices per launch, graph or not, each launch overlapping the
// one before or not (the schedules differ, the values may not: each voxel reads only the slice
// before it).
TEST(LightSweep, CudaTilesAndGraphsGiveWhatALaunchPerSliceGivesAcrossShapesAndLights) {
  if (cuda_device_count() == 0) GTEST_SKIP() << "no CUDA device: the graph runs on the GPU machine";
  auto loop =
      make_backend(BackendKind::kCuda, {.cuda_graphs = false, .cuda_sweep_slices_per_launch = 0});
  ASSERT_TRUE(loop.ok());
  std::vector<std::unique_ptr<Backend>> others;
  for (bool graphs : {true, false})
    for (int per_launch : {0, 1, 5, 8, 16})
      for (bool overlap : {true, false}) {
        if (!graphs && per_launch == 0) continue;   // the baseline itself
        if (per_launch == 0 && !overlap) continue;  // a launch per slice never overlaps
        auto b = make_backend(BackendKind::kCuda, {.cuda_graphs = graphs,
                                                   .cuda_sweep_slices_per_launch = per_launch,
                                                   .cuda_sweep_overlap = overlap});
        ASSERT_TRUE(b.ok());
        others.push_back(std::move(b).value());
      }
  int calls = 0;
  for (GridDims d :
       {GridDims{16, 12, 20}, GridDims{30, 9, 11}, GridDims{16, 12, 20}, GridDims{37, 41, 19}}) {
    const VolumeLayout l = cube_layout(d, 0.3f);
    std::vector<float> extinction(d.count());
    for (std::size_t i = 0; i < extinction.size(); ++i) extinction[i] = 0.1f * float(i % 17);
    for (Vec3f dir : {Vec3f{0, 0, 1}, Vec3f{1, 0, 0}, Vec3f{0.3f, -0.5f, 0.8f}, Vec3f{0, -1, 0},
                      Vec3f{1, 1, -1}}) {
      std::vector<float> want;
      ASSERT_TRUE((*loop)->light_transmittance(l, extinction, dir, want).ok());
      for (std::size_t o = 0; o < others.size(); ++o) {
        std::vector<float> got;
        ASSERT_TRUE(others[o]->light_transmittance(l, extinction, dir, got).ok());
        EXPECT_EQ(got, want) << "schedule " << o << ", " << d.nx << "x" << d.ny << "x" << d.nz
                             << " light " << dir.x << "," << dir.y << "," << dir.z;
      }
      ++calls;
    }
  }
  EXPECT_EQ(calls, 20);
}

}  // namespace
}  // namespace hvc
