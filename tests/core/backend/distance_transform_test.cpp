// The signed distance transform on every backend: accuracy against analytic distances, hard
// cases, and CUDA against the CPU reference.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "core/backend/backend.h"
#include "core/field/grid.h"
#include "core/field/volume_layout.h"
#include "core/scene/evaluator.h"
#include "kernels/sdf/sdf_ops.h"
#include "kernels/sdf/sdf_primitives.h"
#include "tests/core/backend/backends.h"
#include "tests/core/render/render_support.h"

namespace hvc {
namespace {

VolumeLayout layout(GridDims d, Vec3f origin, Vec3f ax, Vec3f ay, Vec3f az) {
  return volume_layout(*Grid::create(d, vec_cast<double>(origin), vec_cast<double>(ax),
                                     vec_cast<double>(ay), vec_cast<double>(az)));
}

// A density-like field whose isosurface at `iso` is the zero set of `sdf`: it decays
// exponentially with distance, as electron densities do.
std::vector<float> density_from_sdf(const VolumeLayout& l, const std::function<float(Vec3f)>& sdf,
                                    float iso, float decay = 2.0f) {
  std::vector<float> f(l.dims.count());
  for (int k = 0; k < l.dims.nz; ++k)
    for (int j = 0; j < l.dims.ny; ++j)
      for (int i = 0; i < l.dims.nx; ++i) {
        const Vec3f p = l.geometry.world_from_index({float(i), float(j), float(k)});
        f[voxel_index(l.dims, i, j, k)] = iso * std::exp(-decay * sdf(p));
      }
  return f;
}

struct ErrorStats {
  double near_mean = 0, near_max = 0, far_mean = 0, far_max = 0;
  double over = 0;  // the largest overestimate anywhere (what empty-space skipping must cover)
};

// Errors in voxels (of the smallest spacing); "near" is within two voxels of the surface.
ErrorStats measure(const VolumeLayout& l, const std::vector<float>& sdf,
                   const std::function<float(Vec3f)>& exact, bool outside_only = false) {
  float h = 1e30f;
  for (int a = 0; a < 3; ++a) h = std::min(h, length(l.geometry.axes.col(a)));
  ErrorStats s;
  int nn = 0, nf = 0;
  for (int k = 0; k < l.dims.nz; ++k)
    for (int j = 0; j < l.dims.ny; ++j)
      for (int i = 0; i < l.dims.nx; ++i) {
        const float e = exact(l.geometry.world_from_index({float(i), float(j), float(k)}));
        if (outside_only && e < 0) continue;
        const double signed_err = (sdf[voxel_index(l.dims, i, j, k)] - e) / h;
        const double err = std::fabs(signed_err);
        s.over = std::max(s.over, signed_err);
        if (std::fabs(e) < 2 * h) {
          s.near_mean += err;
          s.near_max = std::max(s.near_max, err);
          ++nn;
        } else {
          s.far_mean += err;
          s.far_max = std::max(s.far_max, err);
          ++nf;
        }
      }
  s.near_mean /= std::max(nn, 1);
  s.far_mean /= std::max(nf, 1);
  return s;
}

DistanceTransformSettings settings(float iso, bool subvoxel = true) {
  DistanceTransformSettings s;
  s.seeds.isovalue = iso;
  s.seeds.log_space = true;
  s.seeds.subvoxel = subvoxel;
  return s;
}

class DistanceTransform : public ::testing::Test {
 protected:
  void SetUp() override {
    backends_ = hvc::testing::available_backends();
    if (backends_.size() == 1) std::printf("[ note     ] no CUDA device: CPU backend only\n");
  }
  std::vector<std::unique_ptr<Backend>> backends_;
};

class DistanceTransformOnEachBackend : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_BACKEND(DistanceTransformOnEachBackend);

TEST_P(DistanceTransformOnEachBackend,
       MatchesASphereWithinAFewHundredthsOfAVoxelOnANonCubicAnisotropicGrid) {
  Backend* b = &backend();
  const VolumeLayout l =
      layout({48, 40, 36}, {-4.8f, -4.0f, -4.5f}, {0.2f, 0, 0}, {0, 0.22f, 0}, {0, 0, 0.25f});
  const Vec3f c{0.13f, -0.21f, 0.07f};
  auto exact = [&](Vec3f p) { return sdf_sphere(p, c, 2.3f); };
  const auto field = density_from_sdf(l, exact, 1e-3f);
  std::vector<float> sdf;
  ASSERT_TRUE(b->signed_distance(l, field, settings(1e-3f), sdf).ok());
  const ErrorStats e = measure(l, sdf, exact);
  std::printf("[ measure  ] %s sphere: near mean %.4f max %.4f voxel, far mean %.4f max %.4f\n",
              b->describe().c_str(), e.near_mean, e.near_max, e.far_mean, e.far_max);
  EXPECT_LT(e.near_mean, 0.05) << b->describe();
  EXPECT_LT(e.near_max, 0.45);
  EXPECT_LT(e.far_max, 0.5);
}

// Two settings' distances on the correction tests' case, a sphere of 1.6 bohr a little off the
// centre of a 64^3 grid of 0.1 bohr, with many voxels far beyond the correction band: their
// largest overestimates (voxels), how many voxels differ within 4 voxels of the surface and
// beyond, and their mean errors beyond 10 voxels.
struct SettingsCompared {
  double over[2] = {0, 0}, far_mean[2] = {0, 0};
  int near_differ = 0, far_differ = 0;
};
SettingsCompared compare_on_band_case(Backend& b, const DistanceTransformSettings& first,
                                      const DistanceTransformSettings& second) {
  constexpr float h = 0.1f;
  const VolumeLayout l =
      layout({64, 64, 64}, {-3.2f, -3.2f, -3.2f}, {h, 0, 0}, {0, h, 0}, {0, 0, h});
  const Vec3f c{0.037f, -0.061f, 0.023f};
  auto exact = [&](Vec3f p) { return sdf_sphere(p, c, 1.6f); };
  const auto field = density_from_sdf(l, exact, 1e-3f);
  std::vector<float> sdf[2];
  SettingsCompared r;
  if (!b.signed_distance(l, field, first, sdf[0]).ok() ||
      !b.signed_distance(l, field, second, sdf[1]).ok()) {
    ADD_FAILURE() << "signed_distance failed on " << b.describe();
    return r;
  }
  int far = 0;
  for (int k = 0; k < 64; ++k)
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        const std::size_t idx = voxel_index(l.dims, i, j, k);
        const float e = exact(l.geometry.world_from_index({float(i), float(j), float(k)}));
        for (int s = 0; s < 2; ++s) r.over[s] = std::max(r.over[s], double(sdf[s][idx] - e) / h);
        const bool differ = sdf[0][idx] != sdf[1][idx];
        // Within the band less the two passes' reach and the seed voxels' offset: the same.
        if (std::fabs(e) < 4 * h) {
          r.near_differ += differ;
          continue;
        }
        r.far_differ += differ;
        if (std::fabs(e) > 10 * h) {
          for (int s = 0; s < 2; ++s) r.far_mean[s] += std::fabs(sdf[s][idx] - e) / h;
          ++far;
        }
      }
  for (double& m : r.far_mean) m /= std::max(far, 1);
  return r;
}

// The correction band: within it the 26 neighbours, as when they are taken everywhere; beyond
// it the 6 face neighbours, which must keep the largest overestimate (what empty-space skipping's
// margin covers) of taking the 26 everywhere.
TEST_P(DistanceTransformOnEachBackend,
       CorrectsNearTheSurfaceAsEverywhereAndKeepsTheLargestOverestimateFarFromIt) {
  DistanceTransformSettings banded = settings(1e-3f), everywhere = banded;
  ASSERT_EQ(banded.correction_band_voxels, 8.0f);  // the default
  everywhere.correction_band_voxels = 0.0f;
  const SettingsCompared r = compare_on_band_case(backend(), banded, everywhere);
  std::printf(
      "[ measure  ] %s: largest overestimate %.4f voxel in the band, %.4f everywhere; %d far "
      "voxels differ\n",
      backend().describe().c_str(), r.over[0], r.over[1], r.far_differ);
  EXPECT_EQ(r.near_differ, 0);
  EXPECT_GT(r.far_differ, 0);  // the band is in force
  EXPECT_LE(r.over[0], r.over[1] + 0.02);
  EXPECT_LT(r.over[0], 0.45);  // within the skip margin (QualitySettings::skip_margin_voxels)
}

// One correction pass beyond the band where the default makes two: the band's voxels as with
// two, the largest overestimate kept, the far error a small fraction of a voxel.
TEST_P(DistanceTransformOnEachBackend,
       CorrectingOnceBeyondTheBandKeepsTheBandAndTheLargestOverestimate) {
  DistanceTransformSettings twice = settings(1e-3f), once = twice;
  ASSERT_EQ(twice.correction_passes, 2);
  ASSERT_EQ(twice.far_correction_passes, 2);
  once.far_correction_passes = 1;
  const SettingsCompared r = compare_on_band_case(backend(), once, twice);
  std::printf(
      "[ measure  ] %s: largest overestimate %.4f voxel once beyond the band, %.4f twice; far "
      "mean error %.4f against %.4f, %d far voxels differ\n",
      backend().describe().c_str(), r.over[0], r.over[1], r.far_mean[0], r.far_mean[1],
      r.far_differ);
  EXPECT_EQ(r.near_differ, 0);
  EXPECT_GT(r.far_differ, 0);  // the setting is in force
  EXPECT_LE(r.over[0], r.over[1] + 0.02);
  EXPECT_LT(r.over[0], 0.45);
  // Far from the surface, where empty-space skipping reads the distance (the bound above is what
  // it needs), the mean error grows (0.055 against 0.045 voxel on the CPU) but stays a small
  // fraction of a voxel.
  EXPECT_LT(r.far_mean[0], 0.1);
}

TEST_F(DistanceTransform, SubVoxelSeedsBeatTheBinaryMask) {
  const VolumeLayout l =
      layout({40, 40, 40}, {-4, -4, -4}, {0.2f, 0, 0}, {0, 0.2f, 0}, {0, 0, 0.2f});
  auto exact = [](Vec3f p) { return sdf_sphere(p, Vec3f{0.05f, 0.11f, -0.07f}, 2.0f); };
  const auto field = density_from_sdf(l, exact, 1e-3f);
  auto& b = backends_.front();
  std::vector<float> sub, bin;
  ASSERT_TRUE(b->signed_distance(l, field, settings(1e-3f, true), sub).ok());
  ASSERT_TRUE(b->signed_distance(l, field, settings(1e-3f, false), bin).ok());
  const ErrorStats es = measure(l, sub, exact), eb = measure(l, bin, exact);
  std::printf("[ measure  ] near-surface mean error: sub-voxel %.4f, binary mask %.4f voxel\n",
              es.near_mean, eb.near_mean);
  EXPECT_LT(es.near_mean * 4, eb.near_mean);
}

TEST_P(DistanceTransformOnEachBackend, MatchesATorusInsideAndOut) {
  Backend* b = &backend();
  const VolumeLayout l =
      layout({50, 50, 30}, {-5, -5, -3}, {0.2f, 0, 0}, {0, 0.2f, 0}, {0, 0, 0.2f});
  auto exact = [](Vec3f p) {
    const float q = std::sqrt(p.x * p.x + p.y * p.y) - 3.0f;
    return std::sqrt(q * q + p.z * p.z) - 1.0f;
  };
  const auto field = density_from_sdf(l, exact, 1e-3f);
  std::vector<float> sdf;
  ASSERT_TRUE(b->signed_distance(l, field, settings(1e-3f), sdf).ok());
  const ErrorStats e = measure(l, sdf, exact);
  std::printf("[ measure  ] %s torus: near mean %.4f max %.4f voxel, far mean %.4f max %.4f\n",
              b->describe().c_str(), e.near_mean, e.near_max, e.far_mean, e.far_max);
  EXPECT_LT(e.near_mean, 0.05);
  EXPECT_LT(e.far_max, 0.5);
}

TEST_P(DistanceTransformOnEachBackend, MatchesAUnionOfSpheresOutside) {
  Backend* b = &backend();
  const VolumeLayout l =
      layout({44, 36, 36}, {-4.4f, -3.6f, -3.6f}, {0.2f, 0, 0}, {0, 0.2f, 0}, {0, 0, 0.2f});
  auto exact = [](Vec3f p) {
    return sdf_union(sdf_sphere(p, Vec3f{-1.1f, 0, 0}, 1.5f),
                     sdf_sphere(p, Vec3f{1.2f, 0.1f, 0}, 1.2f));
  };
  const auto field = density_from_sdf(l, exact, 1e-3f);
  std::vector<float> sdf;
  ASSERT_TRUE(b->signed_distance(l, field, settings(1e-3f), sdf).ok());
  const ErrorStats e = measure(l, sdf, exact, /*outside_only=*/true);  // min is exact outside only
  std::printf("[ measure  ] %s union: near mean %.4f max %.4f voxel\n", b->describe().c_str(),
              e.near_mean, e.near_max);
  EXPECT_LT(e.near_mean, 0.06);
}

TEST_P(DistanceTransformOnEachBackend, StaysCloseOnANonOrthogonalGrid) {
  Backend* b = &backend();
  const VolumeLayout l =
      layout({40, 40, 40}, {-5, -4.5f, -4}, {0.2f, 0, 0}, {0.06f, 0.2f, 0}, {0.03f, 0.04f, 0.2f});
  auto exact = [](Vec3f p) { return sdf_sphere(p, Vec3f{0.3f, 0.2f, 0.1f}, 2.0f); };
  const auto field = density_from_sdf(l, exact, 1e-3f);
  std::vector<float> sdf;
  ASSERT_TRUE(b->signed_distance(l, field, settings(1e-3f), sdf).ok());
  const ErrorStats e = measure(l, sdf, exact);
  // The separable passes are exact on orthogonal axes only; the corrections bring a skewed grid
  // this close, its largest error an overestimate far from the surface.
  std::printf(
      "[ measure  ] %s skewed sphere: near mean %.4f max %.4f voxel, far max %.4f, largest "
      "overestimate %.4f\n",
      b->describe().c_str(), e.near_mean, e.near_max, e.far_max, e.over);
  EXPECT_LT(e.near_mean, 0.1);
  EXPECT_LT(e.far_max, 1.0);
}

TEST_F(DistanceTransform, IsOneLipschitzBetweenNeighbouringVoxels) {
  const VolumeLayout l =
      layout({30, 34, 26}, {-3, -3.4f, -2.6f}, {0.2f, 0, 0}, {0, 0.2f, 0}, {0, 0, 0.2f});
  auto exact = [](Vec3f p) {
    return sdf_smooth_union(sdf_sphere(p, Vec3f{-0.8f, 0, 0}, 1.0f),
                            sdf_sphere(p, Vec3f{0.9f, 0.2f, 0}, 0.8f), 0.5f);
  };
  const auto field = density_from_sdf(l, exact, 1e-3f);
  std::vector<float> sdf;
  ASSERT_TRUE(backends_.front()->signed_distance(l, field, settings(1e-3f), sdf).ok());
  const GridDims d = l.dims;
  double worst = 0;
  for (int k = 0; k + 1 < d.nz; ++k)
    for (int j = 0; j + 1 < d.ny; ++j)
      for (int i = 0; i + 1 < d.nx; ++i) {
        const float v = sdf[voxel_index(d, i, j, k)];
        worst = std::max(worst, std::fabs(sdf[voxel_index(d, i + 1, j, k)] - v) / 0.2);
        worst = std::max(worst, std::fabs(sdf[voxel_index(d, i, j + 1, k)] - v) / 0.2);
        worst = std::max(worst, std::fabs(sdf[voxel_index(d, i, j, k + 1)] - v) / 0.2);
      }
  std::printf("[ measure  ] largest neighbour slope %.4f\n", worst);
  // 1-Lipschitz up to the seed error at both ends (at most 0.45 voxel each, measured above):
  // the sphere tracer's margin covers it.
  EXPECT_LT(worst, 1.0 + 2 * 0.45);
}

TEST(SdfOperations, StayOneLipschitzOnRandomPairs) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  const Vec3f a{-0.5f, 0, 0}, b{0.7f, 0.3f, 0};
  auto ops = std::vector<std::function<float(Vec3f)>>{
      [&](Vec3f p) { return sdf_union(sdf_sphere(p, a, 1.0f), sdf_capsule(p, a, b, 0.3f)); },
      [&](Vec3f p) { return sdf_intersection(sdf_sphere(p, a, 1.0f), sdf_sphere(p, b, 1.0f)); },
      [&](Vec3f p) { return sdf_difference(sdf_sphere(p, a, 1.0f), sdf_sphere(p, b, 0.6f)); },
      [&](Vec3f p) {
        return sdf_smooth_union(sdf_sphere(p, a, 1.0f), sdf_sphere(p, b, 0.6f), 0.8f);
      }};
  for (const auto& f : ops) {
    for (int n = 0; n < 20000; ++n) {
      const Vec3f p{u(rng), u(rng), u(rng)}, q{u(rng), u(rng), u(rng)};
      ASSERT_LE(std::fabs(f(p) - f(q)), length(p - q) * 1.0001f + 1e-6f);
    }
  }
  // The smooth union lies below the plain union by at most k / 4.
  EXPECT_NEAR(sdf_smooth_union(0.0f, 0.0f, 0.8f), -0.2f, 1e-6f);
}

TEST_P(DistanceTransformOnEachBackend, HandlesEmptyAndFullIsovaluesWithoutNan) {
  Backend* b = &backend();
  const VolumeLayout l = layout({10, 12, 14}, {0, 0, 0}, {0.3f, 0, 0}, {0, 0.3f, 0}, {0, 0, 0.3f});
  auto exact = [](Vec3f p) { return sdf_sphere(p, Vec3f{1.5f, 1.8f, 2.1f}, 1.0f); };
  const auto field = density_from_sdf(l, exact, 1e-3f);
  std::vector<float> empty, full;
  ASSERT_TRUE(b->signed_distance(l, field, settings(1e6f), empty).ok());   // no voxel reaches it
  ASSERT_TRUE(b->signed_distance(l, field, settings(1e-30f), full).ok());  // every voxel is above
  const float diag = grid_diagonal(l);
  for (float v : empty) ASSERT_EQ(v, diag);
  for (float v : full) ASSERT_EQ(v, -diag);
}

TEST_P(DistanceTransformOnEachBackend, HandlesConstantFieldsThinFeaturesAndSurfacesOnTheBorder) {
  Backend* b = &backend();
  const VolumeLayout l =
      layout({16, 16, 16}, {0, 0, 0}, {0.25f, 0, 0}, {0, 0.25f, 0}, {0, 0, 0.25f});
  std::vector<float> constant(l.dims.count(), 0.5f), sdf;
  ASSERT_TRUE(
      b->signed_distance(l, constant, settings(0.5f), sdf).ok());  // exactly the isovalue: outside
  for (float v : sdf) ASSERT_TRUE(std::isfinite(v));

  std::vector<float> spike(l.dims.count(), 1e-6f);
  spike[voxel_index(l.dims, 7, 8, 9)] = 1.0f;  // a one-voxel feature
  ASSERT_TRUE(b->signed_distance(l, spike, settings(1e-3f), sdf).ok());
  EXPECT_LE(sdf[voxel_index(l.dims, 7, 8, 9)], 0.0f);  // inside, or on the surface
  // Two voxels away; the interpolated surface lies 1.5 voxels away (0.375 bohr). A spike is
  // the worst case of the Newton seed (no gradient at its top): within half a voxel.
  EXPECT_NEAR(sdf[voxel_index(l.dims, 7, 8, 11)], 0.375f, 0.13f);
  for (float v : sdf) ASSERT_TRUE(std::isfinite(v));

  // A sphere cut by the grid's border, and a huge dynamic range (1e-12 .. 1e4).
  auto exact = [](Vec3f p) { return sdf_sphere(p, Vec3f{0.0f, 2.0f, 2.0f}, 1.5f); };
  const auto border = density_from_sdf(l, exact, 1e-3f, 8.0f);
  ASSERT_TRUE(b->signed_distance(l, border, settings(1e-3f), sdf).ok());
  const ErrorStats e = measure(l, sdf, exact, /*outside_only=*/true);
  EXPECT_LT(e.near_mean, 0.1);
  for (float v : sdf) ASSERT_TRUE(std::isfinite(v));
}

// The largest difference between two evaluations' volumes of one node.
double largest_difference(const EvaluatedScene& a, const EvaluatedScene& b, int node) {
  const auto& va = a.volume(node)->values();
  const auto& vb = b.volume(node)->values();
  EXPECT_EQ(va.size(), vb.size());
  double worst = 0;
  for (std::size_t i = 0; i < std::min(va.size(), vb.size()); ++i)
    worst = std::max(worst, double(std::fabs(va[i] - vb[i])));
  return worst;
}

TEST_F(DistanceTransform, CudaMatchesTheCpuReferenceOnTheBuiltInDensity) {
  if (backends_.size() < 2)
    GTEST_SKIP() << "no CUDA device: the CUDA comparison runs on the GPU machine";
  const auto shared = testing::builtin_scene();
  SceneEvaluator cpu(shared, *backends_[0]), gpu(shared, *backends_[1]);
  EvalRequest r;
  r.time = 0.45;
  auto a = cpu.evaluate(r), b = gpu.evaluate(r);
  ASSERT_TRUE(a.ok() && b.ok());
  for (const char* node : {"surface", "light"}) {
    const double worst = largest_difference(*a, *b, shared->find(node));
    std::printf("[ measure  ] %s: largest CPU/CUDA difference %.3g\n", node, worst);
    EXPECT_LT(worst, 2e-3) << node;  // bohr for the SDF, transmittance for the light
  }
}

// A playback: time changes one after another, each uploading its atoms and the overlay's
// primitives through the node stream's pinned chunks (more changes than chunks, so chunks are
// used again), each evaluation equal to the CPU's at the same time.
TEST_F(DistanceTransform, CudaMatchesTheCpuReferenceAtEveryTimeOfAPlayback) {
  if (backends_.size() < 2)
    GTEST_SKIP() << "no CUDA device: the CUDA comparison runs on the GPU machine";
  const auto shared = testing::builtin_scene();
  ASSERT_GE(shared->overlay, 0);
  SceneEvaluator cpu(shared, *backends_[0]), gpu(shared, *backends_[1]);
  hvcast::v1::Effects fx;
  fx.set_optical_model(hvcast::v1::Effects::SINGLE_SCATTERING);
  fx.set_balls_and_sticks(true);
  double worst_surface = 0, worst_overlay = 0;
  for (int step = 0; step < 24; ++step) {
    EvalRequest r;
    r.time = 0.02 + 0.96 * step / 23.0;
    r.effects = fx;
    auto a = cpu.evaluate(r), b = gpu.evaluate(r);
    ASSERT_TRUE(a.ok() && b.ok()) << "time " << r.time;
    worst_surface = std::max(worst_surface, largest_difference(*a, *b, shared->find("surface")));
    worst_overlay = std::max(worst_overlay, largest_difference(*a, *b, shared->overlay));
    EXPECT_LT(largest_difference(*a, *b, shared->find("light")), 2e-3) << "time " << r.time;
  }
  std::printf(
      "[ measure  ] 24 time changes: largest CPU/CUDA difference surface %.3g, overlay %.3g\n",
      worst_surface, worst_overlay);
  EXPECT_LT(worst_surface, 2e-3);
  EXPECT_LT(worst_overlay, 1e-4);  // capsules evaluated by the same function on both
}

}  // namespace
}  // namespace hvc
