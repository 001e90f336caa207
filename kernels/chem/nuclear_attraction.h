// The electrostatic potential's one-electron integrals, written once for host and device:
// <a| 1/|r - C| |b> for two Cartesian Gaussian primitives (unnormalised monomials) by
// McMurchie and Davidson's Hermite expansion, with the Boys function it needs.
//
// Precision: double throughout. The Boys function F_n(T): for T < 40 the series of its highest
// order (terms until they fall below 1e-17 of the sum), recursed downward, which is stable; for
// T >= 40, F_0 from erf and the recursion upward, where e^-T (< 4e-18) cancels nothing.
#pragma once

#include <cmath>

#include "kernels/hd.h"
#include "kernels/math/vec3.h"

namespace hvc {

// The highest angular momentum of a primitive the integrals take (g), and so the Boys orders.
constexpr int kMaxPrimitiveL = 4;
constexpr int kMaxBoysOrder = 4 * kMaxPrimitiveL;

// F_0(T) .. F_nmax(T) into f[0 .. nmax].
HVC_HD inline void boys_function(int nmax, double t, double* f) {
  const double e = exp(-t);
  if (t < 40.0) {
    // F_n(T) = e^-T sum_k (2T)^k / ((2n+1)(2n+3)...(2n+2k+1)), then downward, which is stable.
    double term = 1.0 / (2 * nmax + 1), sum = term;
    for (int k = 1; k < 500; ++k) {
      term *= 2 * t / (2 * nmax + 2 * k + 1);
      sum += term;
      if (term < 1e-17 * sum) break;
    }
    f[nmax] = e * sum;
    for (int n = nmax - 1; n >= 0; --n) f[n] = (2 * t * f[n + 1] + e) / (2 * n + 1);
    return;
  }
  // F_0(T) = sqrt(pi/T) erf(sqrt(T)) / 2, then upward: with e^-T below 4e-18 nothing cancels.
  f[0] = 0.5 * sqrt(3.14159265358979323846 / t) * erf(sqrt(t));
  for (int n = 0; n < nmax; ++n) f[n + 1] = ((2 * n + 1) * f[n] - e) / (2 * t);
}

// Hermite expansion coefficients E^{ij}_t (t = 0..i+j) of one Cartesian direction, the Gaussian
// product's exponential factor left out (nuclear_attraction multiplies it in once).
HVC_HD inline void hermite_coefficients(int i, int j, double p, double xpa, double xpb,
                                        double* e /* [i + j + 1] */) {
  double table[kMaxPrimitiveL + 1][kMaxPrimitiveL + 1][2 * kMaxPrimitiveL + 2] = {};
  table[0][0][0] = 1.0;
  const double half = 0.5 / p;
  for (int a = 0; a <= i; ++a) {
    for (int b = 0; b <= j; ++b) {
      if (a == 0 && b == 0) continue;
      const bool from_a = a > 0;
      const int pa = from_a ? a - 1 : a, pb = from_a ? b : b - 1;
      const double x = from_a ? xpa : xpb;
      for (int t = 0; t <= a + b; ++t) {
        double v = x * table[pa][pb][t];
        if (t > 0) v += half * table[pa][pb][t - 1];
        if (t + 1 <= pa + pb) v += (t + 1) * table[pa][pb][t + 1];
        table[a][b][t] = v;
      }
    }
  }
  for (int t = 0; t <= i + j; ++t) e[t] = table[i][j][t];
}

// <a| 1/|r - C| |b> for x^a e^(-alpha |r-A|^2) and x^b e^(-beta |r-B|^2) (powers pa, pb).
HVC_HD inline double nuclear_attraction(const int pa[3], double alpha, Vec3d A, const int pb[3],
                                        double beta, Vec3d B, Vec3d C) {
  const double p = alpha + beta;
  const Vec3d P = (A * alpha + B * beta) * (1.0 / p);
  const Vec3d ab = A - B, pc = P - C;
  const double k = exp(-alpha * beta / p * dot(ab, ab));
  double ex[2 * kMaxPrimitiveL + 1], ey[2 * kMaxPrimitiveL + 1], ez[2 * kMaxPrimitiveL + 1];
  hermite_coefficients(pa[0], pb[0], p, P.x - A.x, P.x - B.x, ex);
  hermite_coefficients(pa[1], pb[1], p, P.y - A.y, P.y - B.y, ey);
  hermite_coefficients(pa[2], pb[2], p, P.z - A.z, P.z - B.z, ez);
  const int tx = pa[0] + pb[0], ty = pa[1] + pb[1], tz = pa[2] + pb[2];
  const int nmax = tx + ty + tz;
  double f[kMaxBoysOrder + 1];
  boys_function(nmax, p * dot(pc, pc), f);
  // R^n_{tuv} by the recursion R^n_{t+1,u,v} = t R^{n+1}_{t-1,u,v} + X_PC R^{n+1}_{t,u,v}: the
  // table holds, for each n, the R's with t + u + v <= nmax - n.
  constexpr int D = 2 * kMaxPrimitiveL + 1;
  double r[D][D][D];
  double next[D][D][D];
  double minus2p = 1.0;
  for (int n = 0; n < nmax; ++n) minus2p *= -2 * p;
  // n = nmax: only R_000.
  r[0][0][0] = minus2p * f[nmax];
  for (int n = nmax - 1; n >= 0; --n) {
    minus2p /= -2 * p;
    const int top = nmax - n;
    for (int t = 0; t <= top; ++t) {
      for (int u = 0; t + u <= top; ++u) {
        for (int v = 0; t + u + v <= top; ++v) {
          double value;
          if (t == 0 && u == 0 && v == 0) {
            value = minus2p * f[n];
          } else if (t > 0) {
            value = pc.x * r[t - 1][u][v] + (t > 1 ? (t - 1) * r[t - 2][u][v] : 0.0);
          } else if (u > 0) {
            value = pc.y * r[t][u - 1][v] + (u > 1 ? (u - 1) * r[t][u - 2][v] : 0.0);
          } else {
            value = pc.z * r[t][u][v - 1] + (v > 1 ? (v - 1) * r[t][u][v - 2] : 0.0);
          }
          next[t][u][v] = value;
        }
      }
    }
    for (int t = 0; t <= top; ++t)
      for (int u = 0; t + u <= top; ++u)
        for (int v = 0; t + u + v <= top; ++v) r[t][u][v] = next[t][u][v];
  }
  double sum = 0;
  for (int t = 0; t <= tx; ++t)
    for (int u = 0; u <= ty; ++u)
      for (int v = 0; v <= tz; ++v) sum += ex[t] * ey[u] * ez[v] * r[t][u][v];
  return 2 * 3.14159265358979323846 / p * k * sum;
}

}  // namespace hvc
