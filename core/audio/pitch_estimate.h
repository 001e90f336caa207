// Fundamental-frequency estimation (audio tests, the accuracy report): the autocorrelation peak
// near K whole periods (K periods spanning about 100 ms), refined by parabolic interpolation and
// divided by K, which makes the lag error negligible against 1 cent (0.058 %).
#pragma once

#include <cmath>
#include <vector>

namespace hvc {

inline double autocorrelation(const std::vector<float>& x, std::size_t begin, std::size_t n,
                              int lag) {
  double s = 0;
  for (std::size_t i = begin; i < begin + n; ++i) s += double(x[i]) * double(x[i + lag]);
  return s;
}

// The lag of the autocorrelation maximum in [lo, hi], refined by a parabola through its
// neighbours.
inline double peak_lag(const std::vector<float>& x, std::size_t begin, std::size_t n, int lo,
                       int hi) {
  int best = lo;
  double best_r = -1e300;
  for (int lag = lo; lag <= hi; ++lag) {
    const double r = autocorrelation(x, begin, n, lag);
    if (r > best_r) {
      best_r = r;
      best = lag;
    }
  }
  const double a = autocorrelation(x, begin, n, best - 1);
  const double c = autocorrelation(x, begin, n, best + 1);
  const double den = a - 2 * best_r + c;
  return best + (den != 0 ? 0.5 * (a - c) / den : 0.0);
}

// f0 of x[begin, ...) near `guess` Hz: first one period (searched within half a period of the
// guess), then K periods searched within two samples of K times that.
inline double estimate_f0(const std::vector<float>& x, double rate, double guess,
                          std::size_t begin = 0) {
  const std::size_t n = static_cast<std::size_t>(0.2 * rate);
  const double t0 = rate / guess;
  const double t1 = peak_lag(x, begin, n, int(t0 * 0.6), int(t0 * 1.4) + 1);
  const int k = std::max(1, int(0.1 * rate / t1));
  const int centre = int(std::lround(k * t1));
  return rate * k / peak_lag(x, begin, n, centre - 2, centre + 2);
}

inline double cents(double f, double reference) { return 1200.0 * std::log2(f / reference); }

}  // namespace hvc
