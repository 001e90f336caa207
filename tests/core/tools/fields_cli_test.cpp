// hvcast-fields as a user runs it: a Molden or FCHK file in, a density cube out on another
// program's grid or on a box of its own; wrong input refused by name.
#include <gtest/gtest.h>

#include <cmath>

#include "core/field/cube_io.h"
#include "tool_runner.h"

namespace hvc {
namespace {

using testing::run_tool;

TEST(FieldsCli, WritesTheDensityOnTheGridOfPsi4sCubeAndSaysHowLongItTook) {
  testing::TempDir dir;
  const std::string base = testing::test_data("wavefunctions/oh-uhf-ccpvdz");
  const auto r = run_tool("hvcast-fields", base + ".molden --like " + base +
                                               ".density.cube.gz --out " + dir.file("oh.cube"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("points/s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("9 in the orbitals"), std::string::npos) << r.out;
  auto ours = read_cube_file(dir.file("oh.cube"));
  auto psi4 = read_cube_file(base + ".density.cube.gz");
  ASSERT_TRUE(ours.ok() && psi4.ok());
  ASSERT_TRUE(ours->grid.same_as(psi4->grid));
  EXPECT_EQ(ours->atoms.size(), 2u);
  double worst = 0;
  for (std::size_t i = 0; i < ours->fields[0].values.size(); ++i) {
    const double p = psi4->fields[0].values[i];
    if (p > 1e-4) worst = std::max(worst, std::abs(ours->fields[0].values[i] - p) / p);
  }
  EXPECT_LT(worst, 1e-5);
}

TEST(FieldsCli, MakesABoxAroundTheAtomsAndRefusesWhatItCannotDo) {
  testing::TempDir dir;
  const std::string fchk = testing::test_data("wavefunctions/water-631gs.fchk");
  auto box =
      run_tool("hvcast-fields", fchk + " --margin 3 --spacing 0.25 --out " + dir.file("w.cube.gz"));
  ASSERT_EQ(box.exit_code, 0) << box.err;
  auto cube = read_cube_file(dir.file("w.cube.gz"));
  ASSERT_TRUE(cube.ok()) << cube.status().to_string();
  EXPECT_NEAR(cube->grid.axis(0).x, 0.25, 1e-12);
  auto esp = run_tool("hvcast-fields", fchk + " --quantity esp --spacing 1.0 --margin 2 --out " +
                                           dir.file("e.cube"));
  ASSERT_EQ(esp.exit_code, 0) << esp.err;
  auto potential = read_cube_file(dir.file("e.cube"));
  ASSERT_TRUE(potential.ok());
  EXPECT_NE(potential->comment2.find("ESP"), std::string::npos);
  EXPECT_GT(potential->fields[0].stats().max, 0.1) << "positive near the nuclei";
  for (double v : potential->fields[0].values) ASSERT_TRUE(std::isfinite(v));
  EXPECT_NE(esp.out.find("esp of"), std::string::npos) << esp.out;
  auto quantity =
      run_tool("hvcast-fields", fchk + " --quantity orbital --out " + dir.file("o.cube"));
  EXPECT_EQ(quantity.exit_code, 2);
  EXPECT_NE(quantity.err.find("--quantity"), std::string::npos) << quantity.err;
  auto text = run_tool("hvcast-fields", testing::test_data("uploads/psi4-water/path.xyz") +
                                            " --out " + dir.file("x.cube"));
  EXPECT_EQ(text.exit_code, 1);
  EXPECT_NE(text.err.find("path.xyz: neither a Molden file"), std::string::npos) << text.err;
  auto no_out = run_tool("hvcast-fields", fchk);
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_NE(no_out.err.find("--out"), std::string::npos);
  auto spacing = run_tool("hvcast-fields", fchk + " --spacing 0 --out " + dir.file("y.cube"));
  EXPECT_EQ(spacing.exit_code, 2);
  EXPECT_NE(spacing.err.find("--spacing"), std::string::npos);
}

}  // namespace
}  // namespace hvc
