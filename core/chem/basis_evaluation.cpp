#include "core/chem/basis_evaluation.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "kernels/chem/nuclear_attraction.h"

namespace hvc {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The norm of a primitive's x^l component: (2a/pi)^(3/4) (4a)^(l/2) / sqrt((2l-1)!!).
double primitive_norm(double alpha, int l) {
  return std::pow(2 * alpha / kPi, 0.75) * std::pow(4 * alpha, 0.5 * l) /
         std::sqrt(double_factorial_odd(l));
}

}  // namespace

std::vector<double> monomial_transform(const BasisShell& s) {
  const int cart = (s.l + 1) * (s.l + 2) / 2;
  const int functions = shell_function_count(s);
  std::vector<double> t(static_cast<std::size_t>(functions * cart), 0.0);
  // The index of monomial x^a y^b z^c in cartesian_powers' order.
  auto at = [&](int a, int b, int c) {
    for (int k = 0; k < cart; ++k) {
      int x, y, z;
      cartesian_powers(s.l, k, s.gaussian_g_order, x, y, z);
      if (x == a && y == b && z == c) return k;
    }
    return -1;
  };
  if (!s.pure || s.l <= 1) {
    const double axial = double_factorial_odd(s.l);
    for (int k = 0; k < cart; ++k) {
      int a, b, c;
      cartesian_powers(s.l, k, s.gaussian_g_order, a, b, c);
      t[static_cast<std::size_t>(k * cart + k)] =
          s.axial || s.l <= 1
              ? 1.0
              : std::sqrt(axial / (double_factorial_odd(a) * double_factorial_odd(b) *
                                   double_factorial_odd(c)));
    }
    return t;
  }
  struct Term {
    int f, a, b, c;
    double w;
  };
  const double r3 = std::sqrt(3.0);
  const double f1 = std::sqrt(3.0 / 8.0), f2 = std::sqrt(15.0), f3 = std::sqrt(5.0 / 8.0);
  const double g1 = std::sqrt(5.0 / 8.0), g2 = std::sqrt(5.0), g3 = std::sqrt(35.0 / 8.0),
               g4 = std::sqrt(35.0);
  // The solid harmonics of kernels/chem/gaussian_basis.h, expanded in monomials.
  const std::vector<Term> d = {{0, 0, 0, 2, 1},       {0, 2, 0, 0, -0.5}, {0, 0, 2, 0, -0.5},
                               {1, 1, 0, 1, r3},      {2, 0, 1, 1, r3},   {3, 2, 0, 0, r3 / 2},
                               {3, 0, 2, 0, -r3 / 2}, {4, 1, 1, 0, r3}};
  const std::vector<Term> f = {
      {0, 0, 0, 3, 1},   {0, 2, 0, 1, -1.5},    {0, 0, 2, 1, -1.5},    {1, 1, 0, 2, 4 * f1},
      {1, 3, 0, 0, -f1}, {1, 1, 2, 0, -f1},     {2, 0, 1, 2, 4 * f1},  {2, 2, 1, 0, -f1},
      {2, 0, 3, 0, -f1}, {3, 2, 0, 1, f2 / 2},  {3, 0, 2, 1, -f2 / 2}, {4, 1, 1, 1, f2},
      {5, 3, 0, 0, f3},  {5, 1, 2, 0, -3 * f3}, {6, 2, 1, 0, 3 * f3},  {6, 0, 3, 0, -f3}};
  const std::vector<Term> g = {
      {0, 0, 0, 4, 1},           {0, 2, 0, 2, -3},      {0, 0, 2, 2, -3},
      {0, 4, 0, 0, 3.0 / 8},     {0, 0, 4, 0, 3.0 / 8}, {0, 2, 2, 0, 3.0 / 4},
      {1, 1, 0, 3, 4 * g1},      {1, 3, 0, 1, -3 * g1}, {1, 1, 2, 1, -3 * g1},
      {2, 0, 1, 3, 4 * g1},      {2, 2, 1, 1, -3 * g1}, {2, 0, 3, 1, -3 * g1},
      {3, 2, 0, 2, 1.5 * g2},    {3, 4, 0, 0, -g2 / 4}, {3, 0, 2, 2, -1.5 * g2},
      {3, 0, 4, 0, g2 / 4},      {4, 1, 1, 2, 3 * g2},  {4, 3, 1, 0, -g2 / 2},
      {4, 1, 3, 0, -g2 / 2},     {5, 3, 0, 1, g3},      {5, 1, 2, 1, -3 * g3},
      {6, 2, 1, 1, 3 * g3},      {6, 0, 3, 1, -g3},     {7, 4, 0, 0, g4 / 8},
      {7, 2, 2, 0, -6 * g4 / 8}, {7, 0, 4, 0, g4 / 8},  {8, 3, 1, 0, g4 / 2},
      {8, 1, 3, 0, -g4 / 2}};
  for (const Term& term : s.l == 2 ? d : s.l == 3 ? f : g) {
    t[static_cast<std::size_t>(term.f * cart + at(term.a, term.b, term.c))] += term.w;
  }
  return t;
}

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
  // The functions over their shell's monomials, for the integrals.
  for (const BasisShell& s : b.shells) {
    b.cartesian_offset.push_back(static_cast<int>(b.cartesian_transform.size()));
    const auto t = monomial_transform(s);
    b.cartesian_transform.insert(b.cartesian_transform.end(), t.begin(), t.end());
  }
  const std::size_t n = static_cast<std::size_t>(b.functions);
  b.density_matrix.assign(n * n, 0.0);
  for (std::size_t i = 0; i < b.occupation.size(); ++i) {
    const double* c = b.orbital_coefficients.data() + i * n;
    for (std::size_t u = 0; u < n; ++u)
      for (std::size_t v = 0; v < n; ++v)
        b.density_matrix[u * n + v] += b.occupation[i] * c[u] * c[v];
  }
  b.atoms = w.atoms;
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

namespace {

template <typename Value>
ScalarField on_grid(const Grid& grid, const char* name, int threads, Value value) {
  ScalarField out;
  out.grid = grid;
  out.name = name;
  const GridDims d = grid.dims;
  out.values.assign(static_cast<std::size_t>(d.count()), 0.0);
  const int n =
      threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 0; t < n; ++t) {
    pool.emplace_back([&, t] {
      auto at = value();  // each thread's own evaluator (its scratch)
      for (int k = t; k < d.nz; k += n) {
        for (int j = 0; j < d.ny; ++j) {
          for (int i = 0; i < d.nx; ++i) {
            out.values[voxel_index(d, i, j, k)] = at(grid.world_from_voxel(i, j, k));
          }
        }
      }
    });
  }
  for (auto& th : pool) th.join();
  return out;
}

}  // namespace

ScalarField density_on_grid(const EvaluationBasis& b, const Grid& grid, int threads) {
  return on_grid(grid, "density", threads, [&b] {
    return [&b, phi = std::vector<double>(static_cast<std::size_t>(b.functions))](Vec3d p) mutable {
      return density_with(b, p, phi);
    };
  });
}

ScalarField esp_on_grid(const EvaluationBasis& b, const Grid& grid, int threads) {
  // A grid point on a nucleus would hold +inf, which no cube reader takes: it gets the value
  // 1e-3 bohr beside the nucleus instead (large and finite, as the field is there).
  return on_grid(grid, "esp", threads, [&b] {
    return [&b](Vec3d p) {
      const double v = esp_at(b, p);
      return std::isfinite(v) ? v : esp_at(b, p + Vec3d{1e-3, 0, 0});
    };
  });
}

double esp_at(const EvaluationBasis& b, Vec3d c) {
  double nuclear = 0;
  for (const Atom& a : b.atoms) {
    const double r = length(a.pos_bohr - c);
    if (r == 0) return INFINITY;
    nuclear += a.z / r;
  }
  const std::size_t n = static_cast<std::size_t>(b.functions);
  double electronic = 0;
  std::vector<double> w;
  for (std::size_t si = 0; si < b.shells.size(); ++si) {
    for (std::size_t sj = si; sj < b.shells.size(); ++sj) {
      const BasisShell& s = b.shells[si];
      const BasisShell& t = b.shells[sj];
      const int cs = (s.l + 1) * (s.l + 2) / 2, ct = (t.l + 1) * (t.l + 2) / 2;
      // W(m, n) = sum over primitive pairs of c_i c_j <m_i| 1/r_C |n_j>.
      w.assign(static_cast<std::size_t>(cs * ct), 0.0);
      for (int i = 0; i < s.primitive_count; ++i) {
        for (int j = 0; j < t.primitive_count; ++j) {
          const double alpha = b.exponents[s.first_primitive + i];
          const double beta = b.exponents[t.first_primitive + j];
          const double cij =
              b.coefficients[s.first_primitive + i] * b.coefficients[t.first_primitive + j];
          for (int m = 0; m < cs; ++m) {
            int pa[3];
            cartesian_powers(s.l, m, s.gaussian_g_order, pa[0], pa[1], pa[2]);
            for (int q = 0; q < ct; ++q) {
              int pb[3];
              cartesian_powers(t.l, q, t.gaussian_g_order, pb[0], pb[1], pb[2]);
              w[static_cast<std::size_t>(m * ct + q)] +=
                  cij * nuclear_attraction(pa, alpha, s.centre, pb, beta, t.centre, c);
            }
          }
        }
      }
      const double* ts = b.cartesian_transform.data() + b.cartesian_offset[si];
      const double* tt = b.cartesian_transform.data() + b.cartesian_offset[sj];
      const int fs = shell_function_count(s), ft = shell_function_count(t);
      double pair = 0;
      for (int u = 0; u < fs; ++u) {
        for (int v = 0; v < ft; ++v) {
          double integral = 0;
          for (int m = 0; m < cs; ++m) {
            if (ts[u * cs + m] == 0) continue;
            for (int q = 0; q < ct; ++q)
              integral += ts[u * cs + m] * tt[v * ct + q] * w[m * ct + q];
          }
          pair += b.density_matrix[(s.first_function + u) * n + t.first_function + v] * integral;
        }
      }
      electronic += si == sj ? pair : 2 * pair;
    }
  }
  return nuclear - electronic;
}

}  // namespace hvc
