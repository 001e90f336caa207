#include "core/chem/basis_evaluation.h"

#include <algorithm>
#include <cmath>
#include <thread>

namespace hvc {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The norm of a primitive's x^l component: (2a/pi)^(3/4) (4a)^(l/2) / sqrt((2l-1)!!).
double primitive_norm(double alpha, int l) {
  return std::pow(2 * alpha / kPi, 0.75) * std::pow(4 * alpha, 0.5 * l) /
         std::sqrt(double_factorial_odd(l));
}

}  // namespace

StatusOr<EvaluationBasis> prepare_evaluation(const Wavefunction& w) {
  EvaluationBasis b;
  for (std::size_t s = 0; s < w.shells.size(); ++s) {
    const GaussianShell& g = w.shells[s];
    const std::string where = w.source + ": shell " + std::to_string(s + 1);
    if (g.exponents.empty() || g.exponents.size() != g.coefficients.size()) {
      return invalid_argument(where + " has no primitive, or exponents and coefficients differ");
    }
    if (g.l < 0 || g.l > 4)
      return invalid_argument(where + ": l=" + std::to_string(g.l) + " (s to g are read)");
    // The contracted x^l function's norm with the coefficients of normalised primitives: the
    // overlap of two such primitives is (2 sqrt(ab) / (a + b))^(l + 3/2).
    double norm2 = 0;
    for (std::size_t i = 0; i < g.exponents.size(); ++i) {
      for (std::size_t j = 0; j < g.exponents.size(); ++j) {
        const double a = g.exponents[i], c = g.exponents[j];
        norm2 += g.coefficients[i] * g.coefficients[j] *
                 std::pow(2 * std::sqrt(a * c) / (a + c), g.l + 1.5);
      }
    }
    if (!(norm2 > 0)) return invalid_argument(where + ": its contraction has no norm");
    BasisShell shell;
    shell.centre = g.centre;
    shell.l = g.l;
    shell.pure = g.pure ? 1 : 0;
    shell.first_primitive = static_cast<int>(b.exponents.size());
    shell.primitive_count = static_cast<int>(g.exponents.size());
    shell.first_function = b.functions;
    shell.gaussian_g_order = w.cartesian_order == CartesianOrder::kGaussian ? 1 : 0;
    shell.axial = w.axial_cartesian ? 1 : 0;
    for (std::size_t i = 0; i < g.exponents.size(); ++i) {
      b.exponents.push_back(g.exponents[i]);
      b.coefficients.push_back(g.coefficients[i] * primitive_norm(g.exponents[i], g.l) /
                               std::sqrt(norm2));
    }
    b.functions += shell_function_count(shell);
    b.shells.push_back(shell);
  }
  for (const MolecularOrbital& o : w.orbitals) {
    if (o.occupation <= 0) continue;
    if (static_cast<int>(o.coefficients.size()) != b.functions) {
      return invalid_argument(w.source + ": an orbital with " +
                              std::to_string(o.coefficients.size()) + " coefficients for " +
                              std::to_string(b.functions) + " functions");
    }
    b.occupation.push_back(o.occupation);
    b.orbital_coefficients.insert(b.orbital_coefficients.end(), o.coefficients.begin(),
                                  o.coefficients.end());
  }
  if (b.occupation.empty()) return invalid_argument(w.source + ": no occupied orbital");
  return b;
}

namespace {

double density_with(const EvaluationBasis& b, Vec3d p, std::vector<double>& phi) {
  for (const BasisShell& s : b.shells) {
    shell_values(s, b.exponents.data(), b.coefficients.data(), p, phi.data() + s.first_function);
  }
  double rho = 0;
  const std::size_t n = static_cast<std::size_t>(b.functions);
  for (std::size_t i = 0; i < b.occupation.size(); ++i) {
    const double* c = b.orbital_coefficients.data() + i * n;
    double psi = 0;
    for (std::size_t f = 0; f < n; ++f) psi += c[f] * phi[f];
    rho += b.occupation[i] * psi * psi;
  }
  return rho;
}

}  // namespace

double density_at(const EvaluationBasis& b, Vec3d p) {
  std::vector<double> phi(static_cast<std::size_t>(b.functions));
  return density_with(b, p, phi);
}

ScalarField density_on_grid(const EvaluationBasis& b, const Grid& grid, int threads) {
  ScalarField out;
  out.grid = grid;
  out.name = "density";
  const GridDims d = grid.dims;
  out.values.assign(static_cast<std::size_t>(d.count()), 0.0);
  const int n =
      threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < n; ++t) {
    pool.emplace_back([&, t] {
      std::vector<double> phi(static_cast<std::size_t>(b.functions));
      for (int k = t; k < d.nz; k += n) {
        for (int j = 0; j < d.ny; ++j) {
          for (int i = 0; i < d.nx; ++i) {
            out.values[voxel_index(d, i, j, k)] =
                density_with(b, grid.world_from_voxel(i, j, k), phi);
          }
        }
      }
    });
  }
  for (auto& th : pool) th.join();
  return out;
}

}  // namespace hvc
