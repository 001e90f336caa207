// The density evaluated from psi4's wavefunctions against psi4's own (cubeprop's Dt on the same
// grid), from the Molden and the FCHK file alike: spherical and Cartesian d, an open shell, f and
// g functions.
#include "core/chem/basis_evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/field/cube_io.h"
#include "psi4_wavefunctions.h"
#include "test_support.h"

namespace hvc {
namespace {

using testing::WavefunctionCase;

class DensityFromWavefunction : public ::testing::TestWithParam<WavefunctionCase> {};

TEST_P(DensityFromWavefunction, MatchesPsi4sCubepropWhereTheDensityIsAbove1e4) {
  const WavefunctionCase c = GetParam();
  const std::string base = c.base();
  auto w = c.read();
  ASSERT_TRUE(w.ok()) << w.status().to_string();
  auto reference = read_cube_file(base + ".density.cube.gz");
  ASSERT_TRUE(reference.ok()) << reference.status().to_string();
  auto basis = prepare_evaluation(*w);
  ASSERT_TRUE(basis.ok()) << basis.status().to_string();
  const ScalarField ours = density_on_grid(*basis, reference->grid);
  const ScalarField& psi4 = reference->fields.front();
  double worst = 0, integral = 0;
  std::size_t compared = 0;
  for (std::size_t i = 0; i < ours.values.size(); ++i) {
    integral += ours.values[i];
    if (psi4.values[i] <= 1e-4) continue;
    ++compared;
    worst = std::max(worst, std::abs(ours.values[i] - psi4.values[i]) / psi4.values[i]);
  }
  std::printf("%s (%s): %zu points above 1e-4 compared, largest relative difference %.2e\n", c.name,
              c.format, compared, worst);
  EXPECT_GT(compared, 1000u);
  // psi4 prints 6 significant digits: 1e-5 is the agreement the print allows.
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(integral, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Psi4, DensityFromWavefunction, testing::psi4_wavefunction_cases(),
                         testing::wavefunction_case_name);

}  // namespace
}  // namespace hvc
