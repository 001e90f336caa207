#include "core/chem/atom_centres.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/data/builtin.h"
#include "core/field/cube_io.h"
#include "core/field/sampled_field.h"
#include "test_support.h"

namespace hvc {
namespace {

// Every atom the file states has exactly one density maximum near it. Hydrogen gets a looser
// bound: a Gaussian basis set gives the density no nuclear cusp, and the small H peak sits on
// the slope of its neighbour's density, so the density maximum itself lies off the nucleus.
void expect_maxima_match_atoms(const CubeFile& cube, double heavy_tolerance, double h_tolerance) {
  const auto maxima = find_density_maxima(cube.fields.at(0));
  ASSERT_EQ(maxima.size(), cube.atoms.size());
  for (const Atom& atom : cube.atoms) {
    double best = 1e9;
    for (const DensityMaximum& m : maxima)
      best = std::min(best, length(m.pos_bohr - atom.pos_bohr));
    EXPECT_LT(best, atom.z == 1 ? h_tolerance : heavy_tolerance) << "atom Z=" << atom.z;
  }
}

TEST(FindDensityMaxima, FindsEveryAtomOfEveryBuiltInFrameWithinAFractionOfAVoxel) {
  // The frames on psi4's own grids, as read (the series resamples them onto its world grid).
  auto contents = FieldSeries::read_manifest(builtin_reaction_path_manifest());
  ASSERT_TRUE(contents.ok()) << contents.status().to_string();
  for (const SeriesFrame& frame : contents->frames) {
    CubeFile cube;
    cube.atoms = frame.atoms;
    cube.fields = {frame.density};
    SCOPED_TRACE(frame.name);
    expect_maxima_match_atoms(cube, 0.05, 0.16);  // grid spacing 0.25 bohr
  }
}

TEST(FindDensityMaxima, FindsEveryAtomOfTheAlignedResampledSeriesWithinHalfAVoxel) {
  auto series = load_builtin_reaction_path();
  ASSERT_TRUE(series.ok()) << series.status().to_string();
  for (int f = 0; f < series->frame_count(); ++f) {
    CubeFile cube;
    cube.atoms = series->frame(f).atoms;
    cube.fields = {series->frame(f).density};
    SCOPED_TRACE(series->frame(f).name);
    expect_maxima_match_atoms(cube, 0.125, 0.3);  // resampled once: up to half a voxel more
  }
}

// On a coarse grid (0.55 to 0.63 bohr) the H peaks merge into the O slope: only O is resolved.
TEST(FindDensityMaxima, FindsTheOxygenOfACoarseNwchemWaterCube) {
  auto cube = read_cube_file(hvc::testing::test_data("cube/nwchem-water-density.cube"));
  ASSERT_TRUE(cube.ok());
  const auto maxima = find_density_maxima(cube->fields.at(0));
  ASSERT_EQ(maxima.size(), 1u);
  EXPECT_LT(length(maxima[0].pos_bohr - cube->atoms[0].pos_bohr), 0.2);  // a third of a voxel
}

TEST(FindDensityMaxima, RecoversGaussianPeaksAtRandomSubVoxelPositionsOnASkewedGrid) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const Grid grid =
      *Grid::create({20, 24, 28}, {0, 0, 0}, {0.3, 0, 0}, {0.05, 0.3, 0}, {0.02, 0.04, 0.3});
  for (int trial = 0; trial < 10; ++trial) {
    const Vec3d centre = grid.geometry.world_from_index({10 + u(rng), 12 + u(rng), 14 + u(rng)});
    const ScalarField f = testing::sampled_field(grid, "", [&](Vec3d p) {
      const Vec3d r = p - centre;
      return 2.0 * std::exp(-4.0 * dot(r, r));
    });
    const auto maxima = find_density_maxima(f);
    ASSERT_EQ(maxima.size(), 1u);
    // One Newton step on ln(density) is exact for a Gaussian, on a skewed grid too.
    EXPECT_LT(length(maxima[0].pos_bohr - centre), 1e-6);
  }
}

TEST(FindDensityMaxima, IgnoresFlatAndLowFields) {
  ScalarField f;
  f.grid = *Grid::create({5, 5, 5}, {}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  f.values.assign(125, 1.0);  // a plateau is one maximum at most
  EXPECT_LE(find_density_maxima(f).size(), 1u);
  f.values.assign(125, 1e-6);
  f.at(2, 2, 2) = 1e-3;  // below the default threshold
  EXPECT_TRUE(find_density_maxima(f).empty());
}

}  // namespace
}  // namespace hvc
