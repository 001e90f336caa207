// The electrostatic potential from a wavefunction against psi4's (oeprop GRID_ESP: exact
// one-electron integrals) at 200 points per calculation, from the Molden and the FCHK file alike;
// the Boys function against closed forms; the solid harmonics' monomial expansions against the
// evaluator that the density tests hold to psi4.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "core/chem/basis_evaluation.h"
#include "kernels/chem/nuclear_attraction.h"
#include "psi4_wavefunctions.h"
#include "test_support.h"

namespace hvc {
namespace {

using testing::WavefunctionCase;

class EspFromWavefunction : public ::testing::TestWithParam<WavefunctionCase> {};

TEST_P(EspFromWavefunction, MatchesPsi4sExactGridEspWithin1e6) {
  const WavefunctionCase c = GetParam();
  const std::string base = c.base();
  auto w = c.read();
  ASSERT_TRUE(w.ok()) << w.status().to_string();
  auto basis = prepare_evaluation(*w);
  ASSERT_TRUE(basis.ok()) << basis.status().to_string();
  std::ifstream in(base + ".esp-points.txt");
  std::string line;
  double worst = 0;
  int points = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    Vec3d p;
    double psi4 = 0;
    row >> p.x >> p.y >> p.z >> psi4;
    worst = std::max(worst, std::abs(esp_at(*basis, p) - psi4));
    ++points;
  }
  std::printf("%s (%s): %d points, largest |difference| %.2e hartree/e\n", c.name, c.format, points,
              worst);
  EXPECT_EQ(points, 200);
  // psi4 prints 10 decimals; the issue asks for 1e-5 away from the nuclei.
  EXPECT_LT(worst, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Psi4, EspFromWavefunction, testing::psi4_wavefunction_cases(),
                         testing::wavefunction_case_name);

TEST(BoysFunction, MatchesItsClosedFormsAcrossTheSeriesAndAsymptoticBranches) {
  double f[kMaxBoysOrder + 1];
  boys_function(kMaxBoysOrder, 0.0, f);
  for (int n = 0; n <= kMaxBoysOrder; ++n) EXPECT_NEAR(f[n], 1.0 / (2 * n + 1), 1e-15);
  for (double t : {1e-12, 1e-6, 0.01, 0.5, 1.0, 5.0, 17.3, 39.99, 40.01, 55.0, 200.0, 1e4}) {
    boys_function(kMaxBoysOrder, t, f);
    const double f0 = 0.5 * std::sqrt(M_PI / t) * std::erf(std::sqrt(t));
    EXPECT_NEAR(f[0], f0, 1e-14 * f0) << "T=" << t;
    // F_1 = (F_0 - e^-T) / (2T), exact for any T.
    const double f1 = (f0 - std::exp(-t)) / (2 * t);
    if (t > 0.5) {
      EXPECT_NEAR(f[1], f1, 1e-13 * f1) << "T=" << t;
    }
  }
  // Either side of the switch at T = 40 the orders agree smoothly.
  double below[kMaxBoysOrder + 1], above[kMaxBoysOrder + 1];
  boys_function(kMaxBoysOrder, std::nextafter(40.0, 0.0), below);  // the series
  boys_function(kMaxBoysOrder, 40.0, above);                       // erf and upward
  for (int n = 0; n <= kMaxBoysOrder; ++n) EXPECT_NEAR(below[n], above[n], 1e-12 * below[n]) << n;
}

TEST(SolidHarmonics, TheirMonomialExpansionsAreTheEvaluatorsFunctions) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  const double exponent = 0.7, coefficient = 1.3;
  for (int l = 0; l <= 4; ++l) {
    for (int pure = 0; pure <= 1; ++pure) {
      for (int order = 0; order <= 1; ++order) {
        BasisShell s;
        s.centre = {0.1, -0.2, 0.3};
        s.l = l;
        s.pure = pure;
        s.primitive_count = 1;
        s.gaussian_g_order = order;
        const auto t = monomial_transform(s);
        const int cart = (l + 1) * (l + 2) / 2, functions = shell_function_count(s);
        for (int trial = 0; trial < 20; ++trial) {
          const Vec3d p{u(rng), u(rng), u(rng)};
          double values[15];
          shell_values(s, &exponent, &coefficient, p, values);
          const Vec3d d = p - s.centre;
          const double radial = coefficient * std::exp(-exponent * dot(d, d));
          for (int f = 0; f < functions; ++f) {
            double v = 0;
            for (int k = 0; k < cart; ++k) {
              int a, b, c;
              cartesian_powers(l, k, order, a, b, c);
              v += t[f * cart + k] * std::pow(d.x, a) * std::pow(d.y, b) * std::pow(d.z, c);
            }
            EXPECT_NEAR(v * radial, values[f], 1e-12)
                << "l=" << l << " pure=" << pure << " f=" << f;
          }
        }
      }
    }
  }
}

TEST(EspHardCases, ANucleusIsInfiniteAFarPointIsTheMoleculesChargeOverR) {
  auto w = read_fchk_file(testing::test_data("wavefunctions/oh-uhf-ccpvdz.fchk"));
  ASSERT_TRUE(w.ok());
  auto basis = prepare_evaluation(*w);
  ASSERT_TRUE(basis.ok());
  EXPECT_TRUE(std::isinf(esp_at(*basis, w->atoms[0].pos_bohr)));
  // A neutral radical far away: the dipole's 1/r^2 is all that is left.
  const double far = esp_at(*basis, Vec3d{0, 0, 1000});
  EXPECT_LT(std::abs(far), 1e-5);
  // A grid whose first point is the oxygen nucleus: finite there (the value 1e-3 bohr beside it).
  const Vec3d o = w->atoms[0].pos_bohr;
  auto grid = Grid::create({2, 2, 2}, o, {0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 0.5});
  ASSERT_TRUE(grid.ok());
  const ScalarField field = esp_on_grid(*basis, *grid, 1);
  EXPECT_TRUE(std::isfinite(field.values[0]));
  EXPECT_NEAR(field.values[0], esp_at(*basis, o + Vec3d{1e-3, 0, 0}), 1e-9);
  // Just beside a nucleus: large, positive and finite.
  const double near = esp_at(*basis, w->atoms[0].pos_bohr + Vec3d{1e-6, 0, 0});
  EXPECT_TRUE(std::isfinite(near));
  EXPECT_GT(near, 1e5);
}

}  // namespace
}  // namespace hvc
