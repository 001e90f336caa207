#include <gtest/gtest.h>
#include <zlib.h>

#include <chrono>

#include "core/chem/elements.h"
#include "core/data/builtin.h"
#include "core/field/cube_io.h"
#include "test_support.h"

namespace hvc {
namespace {

using hvc::testing::TempDir;
using hvc::testing::test_data;

// A 2x3x4 grid whose value encodes its index: 100 i + 10 j + k, written z fastest, six a line
// with no regard to rows (as psi4 does).
std::string indexed_cube(const std::string& counts_sign = "") {
  std::string s = "title one\ntitle two\n    2    0.0 0.0 0.0\n";
  s += "    " + counts_sign + "2    0.5 0.0 0.0\n";
  s += "    " + counts_sign + "3    0.0 0.5 0.0\n";
  s += "    " + counts_sign + "4    0.0 0.0 0.5\n";
  s += "    6    6.0   0.1 0.2 0.3\n    1    1.0   1.0 0.0 0.0\n";
  int n = 0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 4; ++k) {
        s += " " + std::to_string(100 * i + 10 * j + k) + ".0";
        if (++n % 6 == 0) s += "\n";
      }
  return s + "\n";
}

std::string error_of(const std::string& text) {
  auto r = read_cube_text(text, "test.cube");
  EXPECT_FALSE(r.ok());
  return r.ok() ? "" : r.status().message();
}

TEST(CubeReader, ReordersZFastestFileDataToXFastestStorage) {
  auto cube = read_cube_text(indexed_cube(), "indexed.cube");
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  const ScalarField& f = cube->fields.at(0);
  ASSERT_EQ(f.grid.dims, (GridDims{2, 3, 4}));
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 4; ++k) EXPECT_EQ(f.at(i, j, k), 100 * i + 10 * j + k) << i << j << k;
  EXPECT_EQ(f.values[1], 100.0);  // x fastest: the second stored value is i = 1
}

TEST(CubeReader, ReadsBohrByDefault) {
  auto cube = read_cube_text(indexed_cube(), "indexed.cube");
  ASSERT_TRUE(cube.ok());
  EXPECT_EQ(cube->file_unit, LengthUnit::kBohr);
  EXPECT_DOUBLE_EQ(cube->grid.axis(0).x, 0.5);
  EXPECT_DOUBLE_EQ(cube->atoms[0].pos_bohr.z, 0.3);
  EXPECT_EQ(cube->atoms[0].z, 6);
  EXPECT_EQ(cube->atoms[1].z, 1);
}

TEST(CubeReader, NegativeCountsMeanAngstromForOriginAxesAndAtoms) {
  std::string text = indexed_cube("-");
  text.replace(text.find("0.0 0.0 0.0"), 11, "1.0 0.0 0.0");  // origin x = 1 angstrom
  auto cube = read_cube_text(text, "angstrom.cube");
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  EXPECT_EQ(cube->file_unit, LengthUnit::kAngstrom);
  EXPECT_NEAR(cube->grid.origin().x, kBohrPerAngstrom, 1e-12);
  EXPECT_NEAR(cube->grid.axis(0).x, 0.5 * kBohrPerAngstrom, 1e-12);
  EXPECT_NEAR(cube->atoms[0].pos_bohr.z, 0.3 * kBohrPerAngstrom, 1e-12);
  EXPECT_EQ(cube->grid.dims, (GridDims{2, 3, 4}));
}

TEST(CubeReader, RejectsCountsThatDisagreeInUnitSign) {
  std::string text = indexed_cube();
  text.replace(text.find("    3    0.0 0.5"), 5, "   -3");
  EXPECT_NE(error_of(text).find("disagree in sign"), std::string::npos);
}

TEST(CubeReader, KeepsNonOrthogonalAxesAndTheirInverse) {
  std::string text = indexed_cube();
  text.replace(text.find("    3    0.0 0.5 0.0"), 20, "    3    0.25 0.5 0.0");
  text.replace(text.find("    4    0.0 0.0 0.5"), 20, "    4    0.1 0.2 0.5");
  auto cube = read_cube_text(text, "skew.cube");
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  EXPECT_FALSE(cube->grid.is_orthogonal());
  const GridGeometry& g = cube->grid.geometry;
  const Vec3d ijk{1.0, 2.0, 3.0};
  const Vec3d p = g.world_from_index(ijk);
  EXPECT_NEAR(p.x, 0.5 + 0.5 + 0.3, 1e-12);
  EXPECT_NEAR(p.y, 1.0 + 0.6, 1e-12);
  const Vec3d back = g.index_from_world(p);
  EXPECT_NEAR(back.x, 1.0, 1e-12);
  EXPECT_NEAR(back.y, 2.0, 1e-12);
  EXPECT_NEAR(back.z, 3.0, 1e-12);
  // Sampling goes through the inverse: the voxel (1,2,3) is read back at its world position.
  EXPECT_NEAR(cube->fields[0].sample_world(p), 123.0, 1e-9);
}

TEST(CubeReader, NegativeAtomCountReadsAWrappedIdLineAndSeparateFields) {
  std::string s = "orbitals\nMO values\n   -1    0.0 0.0 0.0\n";
  s += "    2 1.0 0.0 0.0\n    1 0.0 1.0 0.0\n    1 0.0 0.0 1.0\n";
  s += "    8    8.0  0.0 0.0 0.0\n";
  s += "    3    5    6\n    7\n";      // three ids wrapped over two lines
  s += " 1.0 2.0 3.0\n 4.0 5.0 6.0\n";  // voxel 0: 1 2 3, voxel 1: 4 5 6
  auto cube = read_cube_text(s, "orbitals.cube");
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  ASSERT_EQ(cube->values_per_voxel(), 3);
  EXPECT_EQ(cube->dataset_ids, (std::vector<int>{5, 6, 7}));
  EXPECT_EQ(cube->fields[0].values, (std::vector<double>{1.0, 4.0}));
  EXPECT_EQ(cube->fields[2].values, (std::vector<double>{3.0, 6.0}));
  EXPECT_EQ(cube->fields[1].name, "dataset 6");
}

TEST(CubeReader, FifthOriginNumberGivesValuesPerVoxel) {
  std::string s = "t\nt\n    0    0.0 0.0 0.0    2\n";
  s += "    1 1.0 0.0 0.0\n    1 0.0 1.0 0.0\n    2 0.0 0.0 1.0\n 1.0 -1.0 2.0 -2.0\n";
  auto cube = read_cube_text(s, "two.cube");
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  ASSERT_EQ(cube->values_per_voxel(), 2);
  EXPECT_EQ(cube->fields[0].values, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(cube->fields[1].values, (std::vector<double>{-1.0, -2.0}));
}

TEST(CubeReader, RejectsIdCountThatContradictsTheFifthNumber) {
  std::string s = "t\nt\n   -1    0.0 0.0 0.0    2\n";
  s += "    1 1.0 0.0 0.0\n    1 0.0 1.0 0.0\n    1 0.0 0.0 1.0\n    1 1.0 0 0 0\n    1 4\n 1.0\n";
  EXPECT_NE(error_of(s).find("id line lists 1"), std::string::npos);
}

TEST(CubeReader, ParsesFortranDExponentsAndDroppedExponentLetters) {
  std::string s = "t\nt\n    0    0.0D+00 0.0 0.0\n";
  s += "    1 1.0D0 0.0 0.0\n    1 0.0 1.0 0.0\n    3 0.0 0.0 1.0\n 1.5D-03 -2.5d+01 1.0-103\n";
  auto cube = read_cube_text(s, "fortran.cube");
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  EXPECT_DOUBLE_EQ(cube->fields[0].values[0], 1.5e-3);
  EXPECT_DOUBLE_EQ(cube->fields[0].values[1], -25.0);
  EXPECT_DOUBLE_EQ(cube->fields[0].values[2], 1.0e-103);
}

TEST(CubeReader, RejectsTruncatedDataWithLineNumberAndCounts) {
  std::string text = indexed_cube();
  text.resize(text.rfind(" 123.0"));  // drop the last value
  const std::string e = error_of(text);
  EXPECT_NE(e.find("test.cube:"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 24 values, found 23"), std::string::npos) << e;
}

TEST(CubeReader, RejectsNonNumberNamingLineAndToken) {
  std::string text = indexed_cube();
  text.replace(text.find(" 12.0"), 5, " 1x2");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("test.cube:10:"), std::string::npos) << e;
  EXPECT_NE(e.find("'1x2'"), std::string::npos) << e;
}

TEST(CubeReader, RejectsMoreValuesThanTheHeaderCounts) {
  const std::string e = error_of(indexed_cube() + " 7.0\n");
  EXPECT_NE(e.find("more values than the header's 2x3x4x1 = 24"), std::string::npos) << e;
}

TEST(CubeReader, RejectsZeroDimensions) {
  std::string text = indexed_cube();
  text.replace(text.find("    3    0.0 0.5"), 5, "    0");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("test.cube:5: voxel count is zero on axis 2"), std::string::npos) << e;
}

TEST(CubeReader, RefusesAbsurdDimensionsBeforeAllocating) {
  std::string s = "t\nt\n    0 0 0 0\n 100000 1 0 0\n 100000 0 1 0\n 100000 0 0 1\n 1.0\n";
  const auto start = std::chrono::steady_clock::now();
  auto r = read_cube_text(s, "huge.cube");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
  EXPECT_NE(r.status().message().find("over the limit"), std::string::npos);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST(CubeReader, HonoursAConfigurableMemoryBound) {
  CubeReadOptions tight;
  tight.max_bytes = 24 * sizeof(double) - 1;
  auto r = read_cube_text(indexed_cube(), "indexed.cube", tight);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kResourceExhausted);
  tight.max_bytes = 24 * sizeof(double);
  EXPECT_TRUE(read_cube_text(indexed_cube(), "indexed.cube", tight).ok());
}

TEST(CubeReader, RejectsNanAndInfiniteValues) {
  for (const char* bad : {"NaN", "inf", "-Infinity"}) {
    std::string text = indexed_cube();
    text.replace(text.find(" 12.0"), 5, std::string(" ") + bad);
    const std::string e = error_of(text);
    EXPECT_NE(e.find("is not finite"), std::string::npos) << e;
  }
  std::string text = indexed_cube();
  text.replace(text.find("0.1 0.2 0.3"), 3, "nan");
  EXPECT_NE(error_of(text).find("atom position is not finite"), std::string::npos);
}

TEST(CubeReader, RejectsDegenerateAxes) {
  std::string zero = indexed_cube();
  zero.replace(zero.find("    3    0.0 0.5 0.0"), 20, "    3    0.0 0.0 0.0");
  EXPECT_NE(error_of(zero).find("zero length"), std::string::npos);
  std::string parallel = indexed_cube();
  parallel.replace(parallel.find("    3    0.0 0.5 0.0"), 20, "    3    1.0 0.0 0.0");
  EXPECT_NE(error_of(parallel).find("linearly dependent"), std::string::npos);
}

TEST(CubeReader, RejectsMalformedHeaderLinesNamingThem) {
  std::string text = indexed_cube();
  text.replace(text.find("    6    6.0   0.1 0.2 0.3"), 26, "    6    6.0   0.1 0.2");
  EXPECT_NE(error_of(text).find("test.cube:7: expected an atom line"), std::string::npos);
  std::string badz = indexed_cube();
  badz.replace(badz.find("    6    6.0"), 5, "  200");
  EXPECT_NE(error_of(badz).find("atomic number 200"), std::string::npos);
  EXPECT_NE(error_of("only one line\n").find("expected the second title line"), std::string::npos);
  EXPECT_NE(error_of("a\nb\n 1 0 0\n").find("found 3 fields"), std::string::npos);
}

TEST(CubeReader, AcceptsWindowsLineEndings) {
  std::string text = indexed_cube();
  std::string crlf;
  for (char c : text) crlf += (c == '\n') ? std::string("\r\n") : std::string(1, c);
  auto cube = read_cube_text(crlf, "crlf.cube");
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  EXPECT_EQ(cube->fields[0].at(1, 2, 3), 123.0);
}

TEST(CubeReader, ReadsGzipTransparentlyByContentNotName) {
  TempDir dir;
  const std::string text = indexed_cube();
  for (const char* name : {"a.cube.gz", "named-plain.cube"}) {
    gzFile f = gzopen(dir.file(name).c_str(), "wb");
    gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    gzclose(f);
    auto cube = read_cube_file(dir.file(name));
    ASSERT_TRUE(cube.ok()) << cube.status().to_string();
    EXPECT_EQ(cube->fields[0].at(1, 2, 3), 123.0);
  }
}

TEST(CubeReader, ReportsAMissingFileAsNotFound) {
  auto r = read_cube_file("/nonexistent/x.cube");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find("/nonexistent/x.cube"), std::string::npos);
}

// psi4 (cubeprop): six values a line with no row breaks, gzip, no charges.
TEST(CubeReader, ReadsAPsi4DensityCubeFromTheBuiltInPath) {
  auto cube = read_cube_file(builtin_data_dir() + "/hcn-hnc/frame06-ts.density.cube.gz");
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  EXPECT_EQ(cube->grid.dims, (GridDims{57, 49, 45}));
  EXPECT_TRUE(cube->grid.is_orthogonal());
  EXPECT_NEAR(cube->grid.origin().x, -7.0, 1e-6);
  EXPECT_NEAR(cube->grid.axis(1).y, 0.25, 1e-12);
  ASSERT_EQ(cube->atoms.size(), 3u);
  EXPECT_EQ(cube->atoms[0].z, 1);
  EXPECT_EQ(cube->atoms[1].z, 6);
  EXPECT_EQ(cube->atoms[2].z, 7);
  const FieldStats s = cube->fields[0].stats();
  EXPECT_GE(s.min, 0.0);
  EXPECT_GT(s.max, 10.0);  // near the N and C nuclei
  // Integrated density ~ 14 electrons (the box clips a little of the tail).
  const double voxel = 0.25 * 0.25 * 0.25;
  EXPECT_NEAR(s.mean * static_cast<double>(cube->grid.dims.count()) * voxel, 14.0, 0.5);
}

// NWChem (dplot): a row break after each z row, Fortran-style 0.12345E-14 numbers.
TEST(CubeReader, ReadsAnNwchemCubeWithRowBreaks) {
  auto cube = read_cube_file(test_data("cube/nwchem-water-density.cube"));
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  EXPECT_EQ(cube->grid.dims, (GridDims{21, 25, 19}));
  EXPECT_NEAR(cube->grid.origin().y, -6.614043, 1e-9);
  ASSERT_EQ(cube->atoms.size(), 3u);
  EXPECT_EQ(cube->atoms[0].z, 8);
  EXPECT_DOUBLE_EQ(cube->atoms[0].charge, 8.0);
  const ScalarField& f = cube->fields[0];
  EXPECT_DOUBLE_EQ(f.at(0, 0, 0), 0.70439E-14);
  EXPECT_DOUBLE_EQ(f.at(0, 0, 18), 0.10745E-16);  // alone on its line, the end of a z row
  EXPECT_DOUBLE_EQ(f.at(0, 1, 0), 0.40306E-13);   // starts the next line
  const double voxel = 0.566918 * 0.551170 * 0.629909;
  EXPECT_NEAR(f.stats().mean * static_cast<double>(cube->grid.dims.count()) * voxel, 10.0, 1.0);
}

}  // namespace
}  // namespace hvc
