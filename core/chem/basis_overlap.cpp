#include "core/chem/basis_overlap.h"

#include <cmath>

#include "kernels/chem/gaussian_basis.h"

namespace hvc {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The 1D overlap of x^i e^(-a (x-A)^2) with x^j e^(-b (x-B)^2) (Obara-Saika), i, j <= 4.
double overlap_1d(int i, int j, double a, double b, double A, double B) {
  const double p = a + b, P = (a * A + b * B) / p;
  const double xa = P - A, xb = P - B;
  double s[6][6] = {};
  s[0][0] = std::sqrt(kPi / p) * std::exp(-a * b / p * (A - B) * (A - B));
  for (int m = 0; m <= i; ++m) {
    for (int n = 0; n <= j; ++n) {
      if (m == 0 && n == 0) continue;
      if (m > 0) {
        s[m][n] =
            xa * s[m - 1][n] +
            ((m - 1) * (m > 1 ? s[m - 2][n] : 0) + n * (n > 0 ? s[m - 1][n - 1] : 0)) / (2 * p);
      } else {
        s[m][n] = xb * s[m][n - 1] + (n - 1) * (n > 1 ? s[m][n - 2] : 0) / (2 * p);
      }
    }
  }
  return s[i][j];
}

double primitive_norm(double alpha, int l) {
  return std::pow(2 * alpha / kPi, 0.75) * std::pow(4 * alpha, 0.5 * l) /
         std::sqrt(double_factorial_odd(l));
}

}  // namespace

std::vector<double> cartesian_overlap_matrix(const Wavefunction& w, bool axial) {
  struct Function {
    const GaussianShell* shell;
    int a, b, c;
    double scale;
  };
  std::vector<Function> functions;
  for (const GaussianShell& s : w.shells) {
    if (s.pure && s.l >= 2) return {};
    double norm2 = 0;  // the contraction's, as kernels/chem/gaussian_basis.h renormalises it
    for (std::size_t i = 0; i < s.exponents.size(); ++i) {
      for (std::size_t j = 0; j < s.exponents.size(); ++j) {
        const double x = s.exponents[i], y = s.exponents[j];
        norm2 += s.coefficients[i] * s.coefficients[j] *
                 std::pow(2 * std::sqrt(x * y) / (x + y), s.l + 1.5);
      }
    }
    const int n = (s.l + 1) * (s.l + 2) / 2;
    for (int k = 0; k < n; ++k) {
      Function f{&s, 0, 0, 0, 1.0 / std::sqrt(norm2)};
      cartesian_powers(s.l, k, w.cartesian_order == CartesianOrder::kGaussian, f.a, f.b, f.c);
      if (!axial) {
        f.scale *= std::sqrt(
            double_factorial_odd(s.l) /
            (double_factorial_odd(f.a) * double_factorial_odd(f.b) * double_factorial_odd(f.c)));
      }
      functions.push_back(f);
    }
  }
  const std::size_t n = functions.size();
  std::vector<double> out(n * n, 0.0);
  for (std::size_t u = 0; u < n; ++u) {
    for (std::size_t v = 0; v <= u; ++v) {
      const Function& f = functions[u];
      const Function& g = functions[v];
      double sum = 0;
      for (std::size_t i = 0; i < f.shell->exponents.size(); ++i) {
        for (std::size_t j = 0; j < g.shell->exponents.size(); ++j) {
          const double a = f.shell->exponents[i], b = g.shell->exponents[j];
          const Vec3d A = f.shell->centre, B = g.shell->centre;
          sum += f.shell->coefficients[i] * primitive_norm(a, f.shell->l) *
                 g.shell->coefficients[j] * primitive_norm(b, g.shell->l) *
                 overlap_1d(f.a, g.a, a, b, A.x, B.x) * overlap_1d(f.b, g.b, a, b, A.y, B.y) *
                 overlap_1d(f.c, g.c, a, b, A.z, B.z);
        }
      }
      out[u * n + v] = out[v * n + u] = sum * f.scale * g.scale;
    }
  }
  return out;
}

double largest_norm_error(const Wavefunction& w, const std::vector<double>& overlap) {
  const std::size_t n = static_cast<std::size_t>(w.function_count());
  double worst = 0;
  for (const MolecularOrbital& o : w.orbitals) {
    if (o.occupation <= 0 || o.coefficients.size() != n) continue;
    double norm = 0;
    for (std::size_t u = 0; u < n; ++u) {
      double row = 0;
      for (std::size_t v = 0; v < n; ++v) row += overlap[u * n + v] * o.coefficients[v];
      norm += o.coefficients[u] * row;
    }
    worst = std::max(worst, std::abs(norm - 1.0));
  }
  return worst;
}

}  // namespace hvc
