// The light sweep's schedules give one answer: each voxel reads only the slice before it (never
// the one being made), so a slice per pass and tiles of several slices with a halo on the side
// the light comes from (the GPU's schedule, emulated here tile by tile) agree to the bit, for any
// light, grid and tile.
#include "kernels/lighting/light_sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace hvc {
namespace {

struct Case {
  GridDims d;
  LightSweep sweep;
  std::vector<float> sigma;
};

Case make_case(GridDims d, Vec3f direction, unsigned seed) {
  Case c{d, {}, std::vector<float>(d.count())};
  GridGeometryT<float> geom;  // unit index steps
  for (int a = 0; a < 3; ++a) geom.axes.m[a][a] = geom.inverse_axes.m[a][a] = 1.0f;
  EXPECT_TRUE(plan_light_sweep(geom, d, direction, c.sweep));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 3.0f);
  for (float& s : c.sigma) s = u(rng);
  return c;
}

// A slice per pass, as the CPU backend and the CUDA baseline run it.
std::vector<float> by_slices(const Case& c) {
  std::vector<float> t(c.d.count(), NAN);
  const int na = c.d[sweep_axis_a(c.sweep)], nb = c.d[sweep_axis_b(c.sweep)];
  for (int s = 0, slice = c.sweep.first_slice; s < c.d[c.sweep.axis]; ++s, slice += c.sweep.step)
    for (int b = 0; b < nb; ++b)
      for (int a = 0; a < na; ++a)
        light_sweep_voxel(c.sigma.data(), t.data(), c.d, c.sweep, slice, a, b);
  return t;
}

// Tiles of `tile` voxels, `per_launch` slices at a time, as light_tile_kernel runs them (each
// tile of a launch reads the volume only at the slice before the launch's first), through the
// kernel's own pieces, sweep_tile_voxel once per launch and sweep_tile_value per slice.
std::vector<float> by_tiles(const Case& c, int tile, int per_launch) {
  std::vector<float> t(c.d.count(), NAN);
  const int na = c.d[sweep_axis_a(c.sweep)], nb = c.d[sweep_axis_b(c.sweep)];
  const int steps = c.d[c.sweep.axis];
  for (int first = 0; first < steps; first += per_launch)
    for (int b0 = 0; b0 < nb; b0 += tile)
      for (int a0 = 0; a0 < na; a0 += tile) {
        const SweepTile r = sweep_tile(c.sweep, a0, b0, tile, tile, per_launch, na, nb);
        EXPECT_LE(r.rna, sweep_region_extent(c.sweep.du[sweep_axis_a(c.sweep)], tile, per_launch));
        EXPECT_LE(r.rnb, sweep_region_extent(c.sweep.du[sweep_axis_b(c.sweep)], tile, per_launch));
        const std::size_t cells = static_cast<std::size_t>(r.rna) * r.rnb;
        std::vector<float> prev_t(cells, NAN), prev_sigma(cells, NAN), next_t(cells),
            next_sigma(cells);
        std::vector<SweepTileVoxel> voxels;  // made once per launch, as a GPU thread does
        for (std::size_t i = 0; i < cells; ++i)
          voxels.push_back(sweep_tile_voxel(c.d, c.sweep, r, int(i)));
        if (first > 0) {
          const int slice = c.sweep.first_slice + (first - 1) * c.sweep.step;
          for (std::size_t i = 0; i < cells; ++i) {
            const std::size_t at = sweep_region_index(c.d, c.sweep, r, slice, int(i));
            prev_t[i] = t[at];
            prev_sigma[i] = c.sigma[at];
          }
        }
        for (int n = 0; n < per_launch && first + n < steps; ++n) {
          const int slice = c.sweep.first_slice + (first + n) * c.sweep.step;
          for (std::size_t i = 0; i < cells; ++i) {
            const float sigma_here = c.sigma[sweep_region_index(c.d, c.sweep, r, slice, int(i))];
            const SweepTileVoxel& v = voxels[i];
            const float value = sweep_tile_value(v, c.sweep, r, slice, sigma_here, prev_t.data(),
                                                 prev_sigma.data());
            next_t[i] = value;
            next_sigma[i] = sigma_here;
            if (v.own) t[sweep_index(c.d, c.sweep, slice, v.a, v.b)] = value;
          }
          std::swap(prev_t, next_t);
          std::swap(prev_sigma, next_sigma);
        }
      }
  return t;
}

// Bitwise, NaN included (the grids' NaN-free extinction gives none).
void expect_same_bits(const std::vector<float>& a, const std::vector<float>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))
        << what << ": voxel " << i << " " << a[i] << " vs " << b[i];
  }
}

const Vec3f kLights[] = {{0, 0, 1},           {-1, 0, 0},
                         {0, 1, 0},  // along each axis, both ways
                         {1, 1, 1},           {-1, 1, -1},
                         {1, -1, 0},  // exactly 45 degrees: steps of one voxel
                         {0.3f, -0.5f, 0.8f}, {-0.7f, 0.7f, -0.1f},
                         {0.9f, 0.2f, -0.35f}};

TEST(LightSweepTiles, GiveTheSlicePassesBitsForEveryLightGridAndTile) {
  unsigned seed = 1;
  for (GridDims d :
       {GridDims{23, 17, 19}, GridDims{16, 16, 16}, GridDims{5, 33, 9}, GridDims{1, 12, 7}}) {
    for (Vec3f light : kLights) {
      const Case c = make_case(d, light, seed++);
      const std::vector<float> want = by_slices(c);
      for (float v : want) ASSERT_TRUE(std::isfinite(v) && v >= 0.0f && v <= 1.0f);
      for (auto [tile, per_launch] :
           {std::pair{4, 1}, std::pair{4, 3}, std::pair{16, 8}, std::pair{3, 16}}) {
        SCOPED_TRACE(testing::Message()
                     << d.nx << "x" << d.ny << "x" << d.nz << " light " << light.x << "," << light.y
                     << "," << light.z << " tile " << tile << " slices " << per_launch);
        expect_same_bits(by_tiles(c, tile, per_launch), want, "tiles");
      }
    }
  }
}

TEST(LightSweepTiles, ALightAlongAGridAxisNeedsNoHaloButAVoxelBelowTheUpperBorders) {
  const Case c = make_case({23, 17, 19}, {0, 0, 1}, 3);  // slices are x by y
  const SweepTile inner = sweep_tile(c.sweep, 4, 8, 4, 4, 8, 23, 17);
  EXPECT_EQ(inner.ra0, 4);
  EXPECT_EQ(inner.rna, 4);
  EXPECT_EQ(inner.rb0, 8);
  EXPECT_EQ(inner.rnb, 4);
  // The last tiles (3 and 1 voxels wide): the clamped cell at the border reads one voxel below.
  const SweepTile corner = sweep_tile(c.sweep, 20, 16, 4, 4, 8, 23, 17);
  EXPECT_EQ(corner.ra0, 19);
  EXPECT_EQ(corner.rna, 4);
  EXPECT_EQ(corner.rb0, 15);
  EXPECT_EQ(corner.rnb, 2);
}

TEST(LightSweepTiles, AnObliqueLightsHaloLiesOnTheSideTheLightComesFrom) {
  for (Vec3f light : {Vec3f{0.3f, -0.5f, 0.8f}, Vec3f{-0.3f, 0.5f, 0.8f}}) {
    const Case c = make_case({23, 17, 19}, light, 5);
    const float ga = c.sweep.du[sweep_axis_a(c.sweep)], gb = c.sweep.du[sweep_axis_b(c.sweep)];
    ASSERT_NE(ga, 0.0f);
    ASSERT_NE(gb, 0.0f);
    const SweepTile t = sweep_tile(c.sweep, 8, 8, 4, 4, 3, 23, 17);
    EXPECT_EQ(t.rna, 4 + 3);
    EXPECT_EQ(t.ra0, ga < 0 ? 5 : 8);
    EXPECT_EQ(t.rnb, 4 + 3);
    EXPECT_EQ(t.rb0, gb < 0 ? 5 : 8);
  }
}

TEST(LightSweepTiles, ALaunchHoldsItsLargestRegionInTheSharedMemoryItIsPlannedFor) {
  for (GridDims d : {GridDims{23, 17, 19}, GridDims{256, 256, 256}, GridDims{5, 33, 9}}) {
    for (Vec3f light : kLights) {
      const Case c = make_case(d, light, 11);
      const int na = d[sweep_axis_a(c.sweep)], nb = d[sweep_axis_b(c.sweep)];
      const bool leans =
          c.sweep.du[sweep_axis_a(c.sweep)] != 0.0f || c.sweep.du[sweep_axis_b(c.sweep)] != 0.0f;
      for (int asked : {1, 5, 8, 16}) {
        const SweepLaunchPlan p = plan_sweep_launch(c.sweep, asked);
        SCOPED_TRACE(testing::Message() << "light " << light.x << "," << light.y << "," << light.z
                                        << " slices asked " << asked << " planned " << p.slices);
        EXPECT_LE(p.shared_bytes, kSweepSharedLimit);
        EXPECT_LE(p.region_cells, 1024);  // a GPU thread per region voxel
        EXPECT_EQ(p.shared_bytes, sweep_launch_shared_bytes(p.slices, p.region_cells));
        EXPECT_GE(p.slices, 1);
        // Fewer slices only where the memory runs out; a light along an axis takes more.
        EXPECT_LE(p.slices, leans ? asked : 4 * asked);
        if (!leans) {
          EXPECT_GT(p.slices, asked);
        }
        EXPECT_FALSE(leans && asked <= 8 && p.slices != asked);
        for (int b0 = 0; b0 < nb; b0 += kSweepTile)
          for (int a0 = 0; a0 < na; a0 += kSweepTile) {
            const SweepTile t =
                sweep_tile(c.sweep, a0, b0, kSweepTile, kSweepTile, p.slices, na, nb);
            ASSERT_LE(t.rna * t.rnb, p.region_cells) << "tile at " << a0 << "," << b0;
          }
      }
    }
  }
  // The memory, not the slices asked, caps an oblique light's launch.
  const Case oblique = make_case({64, 64, 64}, {0.3f, -0.5f, 0.8f}, 2);
  const SweepLaunchPlan p = plan_sweep_launch(oblique.sweep, 16);
  EXPECT_LT(p.slices, 16);
  EXPECT_GT(sweep_launch_shared_bytes(p.slices + 1,
                                      (kSweepTile + p.slices + 1) * (kSweepTile + p.slices + 1)),
            kSweepSharedLimit);
}

TEST(LightSweepTiles, AVoxelNeverReadsTheSliceBeingMade) {
  // The slice being made filled with NaN first: a voxel that read it (even at weight 0) would
  // turn NaN; an exact 45-degree light and the grid's upper borders are the cases at risk.
  for (Vec3f light : kLights) {
    const Case c = make_case({12, 10, 9}, light, 7);
    const std::vector<float> want = by_slices(c);
    std::vector<float> t(c.d.count(), NAN);
    const int na = c.d[sweep_axis_a(c.sweep)], nb = c.d[sweep_axis_b(c.sweep)];
    for (int s = 0, slice = c.sweep.first_slice; s < c.d[c.sweep.axis];
         ++s, slice += c.sweep.step) {
      for (int b = 0; b < nb; ++b)
        for (int a = 0; a < na; ++a) t[sweep_index(c.d, c.sweep, slice, a, b)] = NAN;
      // The slice's voxels in reverse order: none may depend on another of its own.
      for (int b = nb - 1; b >= 0; --b)
        for (int a = na - 1; a >= 0; --a)
          light_sweep_voxel(c.sigma.data(), t.data(), c.d, c.sweep, slice, a, b);
    }
    expect_same_bits(t, want, "reverse order over NaN");
  }
}

}  // namespace
}  // namespace hvc
