#include "core/backend/backend.h"

#include <gtest/gtest.h>

#include <random>

namespace hvc {
namespace {

TEST(Backend, ParsesKindsAndNamesABadOne) {
  EXPECT_EQ(*parse_backend_kind("cuda"), BackendKind::kCuda);
  auto bad = parse_backend_kind("gpu");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("'gpu'"), std::string::npos);
}

TEST(Backend, AsksForCudaWithoutADeviceIsAClearError) {
  if (cuda_device_count() > 0) GTEST_SKIP() << "a CUDA device is present";
  auto b = make_backend(BackendKind::kCuda);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.status().code(), StatusCode::kFailedPrecondition);
  auto fallback = make_backend(BackendKind::kAuto);
  ASSERT_TRUE(fallback.ok());
  EXPECT_EQ((*fallback)->kind(), BackendKind::kCpu);
}

TEST(Backend, RefusesARenderRegisterCapItHasNoKernelForWithOrWithoutADevice) {
  if (!cuda_compiled()) GTEST_SKIP() << "this build has no CUDA backend";
  for (int blocks : {-1, 1, 5, 7, 12}) {
    auto b = make_backend(BackendKind::kCuda, {.cuda_render_min_blocks = blocks});
    ASSERT_FALSE(b.ok()) << blocks;
    EXPECT_EQ(b.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(b.status().message().find("cuda_render_min_blocks must be 0, 4, 6 or 8, not " +
                                        std::to_string(blocks)),
              std::string::npos)
        << b.status().message();
  }
  if (cuda_device_count() == 0) return;  // the accepted values need a device to be made
  for (int blocks : kCudaRenderMinBlocksChoices) {
    auto b = make_backend(BackendKind::kCuda, {.cuda_render_min_blocks = blocks});
    EXPECT_TRUE(b.ok()) << blocks << ": " << b.status().message();
  }
}

std::vector<float> random_volume(GridDims d, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(d.count());
  for (float& x : v) x = u(rng);
  return v;
}

TEST(Backend, CudaSamplesMatchTheCpuReference) {
  if (cuda_device_count() == 0)
    GTEST_SKIP() << "no CUDA device: the CUDA comparison runs on the GPU machine";
  auto cuda = make_backend(BackendKind::kCuda);
  ASSERT_TRUE(cuda.ok()) << cuda.status().to_string();
  auto cpu = make_cpu_backend();
  std::mt19937 rng(3);
  const GridDims d{17, 9, 31};  // non-cubic on purpose
  const auto volume = random_volume(d, rng);
  std::uniform_real_distribution<float> u(-2.0f, 33.0f);  // inside, outside and on the border
  std::vector<Vec3f> points(5000);
  for (Vec3f& p : points) p = {u(rng) * 0.5f, u(rng) * 0.3f, u(rng)};
  points.push_back({0.0f, 0.0f, 0.0f});
  points.push_back({16.0f, 8.0f, 30.0f});
  std::vector<float> a, b;
  ASSERT_TRUE(cpu->sample_points(volume, d, points, a).ok());
  ASSERT_TRUE((*cuda)->sample_points(volume, d, points, b).ok());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-6f) << i;
}

TEST(Backend, CpuSamplingReproducesVoxelValuesAtVoxelCentres) {
  auto cpu = make_cpu_backend();
  std::mt19937 rng(5);
  const GridDims d{4, 5, 6};
  const auto volume = random_volume(d, rng);
  std::vector<Vec3f> points = {{3, 4, 5}, {1, 2, 3}};
  std::vector<float> out;
  ASSERT_TRUE(cpu->sample_points(volume, d, points, out).ok());
  EXPECT_EQ(out[0], volume[voxel_index(d, 3, 4, 5)]);
  EXPECT_EQ(out[1], volume[voxel_index(d, 1, 2, 3)]);
  EXPECT_FALSE(cpu->sample_points(std::vector<float>(3), d, points, out).ok());
}

}  // namespace
}  // namespace hvc
