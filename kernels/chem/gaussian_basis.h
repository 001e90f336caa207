// Contracted Gaussian basis functions at a point, written once for host and device: the values
// of one shell's functions (s to g, Cartesian or real spherical). The evaluators of the density
// (and later the ESP) run it over a grid on either backend.
//
// Conventions (one place for all formats): each Cartesian function x^a y^b z^c e^(-alpha r^2) is
// normalised on its own (Molden's and Gaussian's convention); the real solid harmonics are the
// standard ones (m = 0, +1, -1, +2, -2, ...), each normalised; the contraction coefficients of a
// shell are those of normalised primitives, renormalised so that the contracted x^l function has
// unit norm (core/chem/basis_evaluation.h folds both into the coefficients given here).
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

struct BasisShell {
  Vec3d centre;             // bohr
  int l = 0;                // 0..4
  int pure = 0;             // 1: 2l+1 spherical functions; 0: Cartesian
  int first_primitive = 0;  // into the exponent and coefficient arrays
  int primitive_count = 0;
  int first_function = 0;    // into the function values
  int gaussian_g_order = 0;  // 1: a Cartesian g shell in Gaussian's order (FCHK), else Molden's
  int axial =
      0;  // 1: the Cartesian functions share x^l's normalisation (Wavefunction::axial_cartesian)
};

HVC_HD inline int shell_function_count(const BasisShell& s) {
  return s.pure ? 2 * s.l + 1 : (s.l + 1) * (s.l + 2) / 2;
}

// The powers (a, b, c) of Cartesian component k of a shell (Molden's order; Gaussian's for g).
HVC_HD inline void cartesian_powers(int l, int k, int gaussian_g, int& a, int& b, int& c) {
  // Packed as 100 a + 10 b + c.
  constexpr int kP[] = {0, 100, 10, 1, 200, 20, 2, 110, 101, 11};
  constexpr int kF[] = {300, 30, 3, 120, 210, 201, 102, 12, 21, 111};
  constexpr int kGMolden[] = {400, 40, 4, 310, 301, 130, 31, 103, 13, 220, 202, 22, 211, 121, 112};
  constexpr int kGGaussian[] = {4,   13,  22,  31,  40,  103, 112, 121,
                                130, 202, 211, 220, 301, 310, 400};
  const int packed = l == 0   ? 0
                     : l == 1 ? kP[1 + k]
                     : l == 2 ? kP[4 + k]
                     : l == 3 ? kF[k]
                              : (gaussian_g ? kGGaussian[k] : kGMolden[k]);
  a = packed / 100;
  b = (packed / 10) % 10;
  c = packed % 10;
}

// (2n - 1)!! for n >= 0 (1 for n = 0).
HVC_HD inline double double_factorial_odd(int n) {
  double f = 1;
  for (int k = 2 * n - 1; k > 1; k -= 2) f *= k;
  return f;
}

// The values of shell `s`'s functions at `p`, into out[0 .. shell_function_count(s)).
// `coefficients` already hold each primitive's normalisation and the contraction's.
HVC_HD inline void shell_values(const BasisShell& s, const double* exponents,
                                const double* coefficients, Vec3d p, double* out) {
  const double x = p.x - s.centre.x, y = p.y - s.centre.y, z = p.z - s.centre.z;
  const double r2 = x * x + y * y + z * z;
  double radial = 0;
  for (int i = 0; i < s.primitive_count; ++i) {
    const double a = exponents[s.first_primitive + i] * r2;
    // e^-46 < 1e-20: below anything a density or an orbital shows.
    if (a < 46.0) radial += coefficients[s.first_primitive + i] * exp(-a);
  }
  if (s.l == 0) {
    out[0] = radial;
    return;
  }
  if (!s.pure) {
    const int n = (s.l + 1) * (s.l + 2) / 2;
    const double axial = double_factorial_odd(s.l);
    for (int k = 0; k < n; ++k) {
      int a, b, c;
      cartesian_powers(s.l, k, s.gaussian_g_order, a, b, c);
      double v = s.axial
                     ? radial
                     : radial * sqrt(axial / (double_factorial_odd(a) * double_factorial_odd(b) *
                                              double_factorial_odd(c)));
      for (int i = 0; i < a; ++i) v *= x;
      for (int i = 0; i < b; ++i) v *= y;
      for (int i = 0; i < c; ++i) v *= z;
      out[k] = v;
    }
    return;
  }
  const double x2 = x * x, y2 = y * y, z2 = z * z;
  switch (s.l) {
    case 1:  // p: x, y, z (the spherical p functions are the Cartesian ones, in this order)
      out[0] = radial * x;
      out[1] = radial * y;
      out[2] = radial * z;
      return;
    case 2: {
      const double r3 = sqrt(3.0);
      out[0] = radial * (2 * z2 - x2 - y2) * 0.5;
      out[1] = radial * r3 * x * z;
      out[2] = radial * r3 * y * z;
      out[3] = radial * r3 * 0.5 * (x2 - y2);
      out[4] = radial * r3 * x * y;
      return;
    }
    case 3: {
      const double c1 = sqrt(3.0 / 8.0), c2 = sqrt(15.0), c3 = sqrt(5.0 / 8.0);
      out[0] = radial * z * (2 * z2 - 3 * x2 - 3 * y2) * 0.5;
      out[1] = radial * c1 * x * (4 * z2 - x2 - y2);
      out[2] = radial * c1 * y * (4 * z2 - x2 - y2);
      out[3] = radial * c2 * 0.5 * z * (x2 - y2);
      out[4] = radial * c2 * x * y * z;
      out[5] = radial * c3 * x * (x2 - 3 * y2);
      out[6] = radial * c3 * y * (3 * x2 - y2);
      return;
    }
    default: {  // g
      const double c1 = sqrt(5.0 / 8.0), c2 = sqrt(5.0), c3 = sqrt(35.0 / 8.0), c4 = sqrt(35.0);
      out[0] = radial * (35 * z2 * z2 - 30 * z2 * r2 + 3 * r2 * r2) / 8.0;
      out[1] = radial * c1 * x * z * (7 * z2 - 3 * r2);
      out[2] = radial * c1 * y * z * (7 * z2 - 3 * r2);
      out[3] = radial * c2 * 0.25 * (x2 - y2) * (7 * z2 - r2);
      out[4] = radial * c2 * 0.5 * x * y * (7 * z2 - r2);
      out[5] = radial * c3 * x * z * (x2 - 3 * y2);
      out[6] = radial * c3 * y * z * (3 * x2 - y2);
      out[7] = radial * c4 / 8.0 * (x2 * x2 - 6 * x2 * y2 + y2 * y2);
      out[8] = radial * c4 * 0.5 * x * y * (x2 - y2);
      return;
    }
  }
}

}  // namespace hvc
