#include <gtest/gtest.h>

#include <random>

#include "core/data/builtin.h"
#include "core/field/cube_io.h"
#include "test_support.h"

namespace hvc {
namespace {

using hvc::testing::TempDir;
using hvc::testing::test_data;

void expect_same_cube(const CubeFile& a, const CubeFile& b, double tol) {
  ASSERT_EQ(a.grid.dims, b.grid.dims);
  EXPECT_TRUE(a.grid.same_as(b.grid, tol));
  ASSERT_EQ(a.atoms.size(), b.atoms.size());
  for (std::size_t i = 0; i < a.atoms.size(); ++i) {
    EXPECT_EQ(a.atoms[i].z, b.atoms[i].z);
    EXPECT_NEAR(length(a.atoms[i].pos_bohr - b.atoms[i].pos_bohr), 0.0, tol);
  }
  EXPECT_EQ(a.dataset_ids, b.dataset_ids);
  ASSERT_EQ(a.fields.size(), b.fields.size());
  for (std::size_t f = 0; f < a.fields.size(); ++f) {
    if (tol == 0.0) {
      EXPECT_EQ(a.fields[f].values, b.fields[f].values);
    } else {
      for (std::size_t i = 0; i < a.fields[f].values.size(); ++i) {
        ASSERT_NEAR(a.fields[f].values[i], b.fields[f].values[i],
                    tol * std::fabs(a.fields[f].values[i]));
      }
    }
  }
}

TEST(CubeWriter, RoundTripsPsi4AndNwchemFilesExactly) {
  TempDir dir;
  for (const std::string& path : {builtin_data_dir() + "/hcn-hnc/frame03-scan120.esp.cube.gz",
                                  test_data("cube/nwchem-water-density.cube")}) {
    auto original = read_cube_file(path);
    ASSERT_TRUE(original.ok()) << original.status().to_string();
    ASSERT_TRUE(write_cube_file(dir.file("copy.cube"), *original).ok());
    auto copy = read_cube_file(dir.file("copy.cube"));
    ASSERT_TRUE(copy.ok()) << copy.status().to_string();
    expect_same_cube(*original, *copy, 0.0);
    EXPECT_EQ(copy->comment1, original->comment1);
    EXPECT_EQ(copy->comment2, original->comment2);
  }
}

CubeFile random_cube(int nval, bool with_ids) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::lognormal_distribution<double> mag(0.0, 20.0);
  CubeFile c;
  c.comment1 = "random";
  c.comment2 = "non-cubic, skewed";
  c.grid = *Grid::create({3, 4, 5}, {u(rng), u(rng), u(rng)}, {0.3, 0.0, 0.01}, {0.05, 0.27, 0.0},
                         {0.0, 0.02, 0.31});
  c.atoms = {{7, 7.0, {u(rng), u(rng), u(rng)}}, {1, 0.0, {u(rng), u(rng), u(rng)}}};
  for (int v = 0; v < nval; ++v) {
    ScalarField f;
    f.grid = c.grid;
    for (std::size_t i = 0; i < c.grid.dims.count(); ++i) f.values.push_back(u(rng) * mag(rng));
    c.fields.push_back(f);
    if (with_ids) c.dataset_ids.push_back(10 + v);
  }
  return c;
}

TEST(CubeWriter, RoundTripsRandomDoublesBitForBitWithSeveralValuesPerVoxel) {
  TempDir dir;
  for (const bool ids : {false, true}) {
    const CubeFile c = random_cube(ids ? 12 : 3, ids);  // 12 ids wrap over two lines
    ASSERT_TRUE(write_cube_file(dir.file("r.cube.gz"), c).ok());
    auto back = read_cube_file(dir.file("r.cube.gz"));
    ASSERT_TRUE(back.ok()) << back.status().to_string();
    expect_same_cube(c, *back, 0.0);
  }
}

TEST(CubeWriter, WritesAngstromWithNegativeCounts) {
  const CubeFile c = random_cube(1, false);
  CubeWriteOptions opt;
  opt.unit = LengthUnit::kAngstrom;
  const std::string text = write_cube_text(c, opt);
  EXPECT_NE(text.find("\n   -3 "), std::string::npos);
  auto back = read_cube_text(text, "a.cube");
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back->file_unit, LengthUnit::kAngstrom);
  expect_same_cube(c, *back, 1e-12);
}

TEST(CubeWriter, BreaksLinesAfterSixValuesAndAfterEachZRow) {
  CubeFile c = random_cube(1, false);  // nz = 5: each z row is one line of 5
  const std::string text = write_cube_text(c);
  const std::size_t data_start = text.find('\n', text.find("\n    1 ") + 1) + 1;
  int lines = 0;
  for (std::size_t i = data_start; i < text.size(); ++i) lines += text[i] == '\n';
  EXPECT_EQ(lines, 3 * 4);  // one line per (i, j) row
}

}  // namespace
}  // namespace hvc
