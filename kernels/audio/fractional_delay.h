// Reading a delay line between samples. Three methods, so their cost and pitch error can be
// compared (hvcast-bench accuracy): linear interpolation (cheap, low-passes and detunes high
// notes), 3rd-order Lagrange (FIR, good for delays that change while the string sounds, the
// default), and a first-order Thiran allpass (flat magnitude, exact phase delay at low
// frequencies; it carries a state, so a changing delay is smoothed by the caller).
#pragma once

#include <cmath>

#include "kernels/hd.h"

namespace hvc {

enum class FractionalDelayMethod : int { kLinear = 0, kLagrange3 = 1, kAllpass = 2 };

// A power-of-two circular delay line over caller-owned storage (host or device memory).
struct DelayLine {
  float* data = nullptr;
  int mask = 0;   // capacity - 1
  int write = 0;  // index of the next write
  float allpass_state = 0.0f, allpass_in = 0.0f;

  // x[n - k] for integer k >= 1 (k = 1: the last sample written).
  HVC_HD float tap(int k) const { return data[(write - k) & mask]; }
  HVC_HD void push(float v) {
    data[write] = v;
    write = (write + 1) & mask;
  }
};

// Smallest delay every method reads without reaching the sample being written (Lagrange's taps
// start one sample before the integer part; the allpass takes a fraction in [1, 2)).
inline constexpr float kMinFractionalDelay = 2.0f;

// x[n - delay] for delay >= kMinFractionalDelay, at most capacity - 4. `omega` (radians per
// sample, optional) is the frequency where the allpass's phase delay is made exact: a string
// passes its fundamental's.
HVC_HD inline float read_fractional(DelayLine& line, float delay, FractionalDelayMethod method,
                                    float omega = 0.0f) {
  if (method == FractionalDelayMethod::kLinear) {
    const int k = static_cast<int>(delay);
    const float f = delay - static_cast<float>(k);
    return line.tap(k) + (line.tap(k + 1) - line.tap(k)) * f;
  }
  if (method == FractionalDelayMethod::kLagrange3) {
    // Taps k..k+3 with the fractional delay d = delay - k in [1, 2), Lagrange's best range.
    const int k = static_cast<int>(delay) - 1;
    const float d = delay - static_cast<float>(k);
    const float dm1 = d - 1.0f, dm2 = d - 2.0f, dm3 = d - 3.0f;
    const float h0 = -dm1 * dm2 * dm3 * (1.0f / 6.0f);
    const float h1 = d * dm2 * dm3 * 0.5f;
    const float h2 = -d * dm1 * dm3 * 0.5f;
    const float h3 = d * dm1 * dm2 * (1.0f / 6.0f);
    return h0 * line.tap(k) + h1 * line.tap(k + 1) + h2 * line.tap(k + 2) + h3 * line.tap(k + 3);
  }
  // First-order allpass: integer part k - 1 from the line, fraction f in [1, 2) from the
  // allpass, whose coefficient stays in (-1/3, 0], far from instability. Thiran's
  // eta = (1 - f) / (1 + f) is exact at DC only; at omega the exact phase-delay coefficient is
  // sin(omega (1 - f) / 2) / sin(omega (1 + f) / 2).
  const int k = static_cast<int>(delay);
  const float f = delay - static_cast<float>(k) + 1.0f;  // in [1, 2)
  const float eta = omega > 1e-4f
                        ? std::sin(0.5f * omega * (1.0f - f)) / std::sin(0.5f * omega * (1.0f + f))
                        : (1.0f - f) / (1.0f + f);
  const float x = line.tap(k - 1);
  const float y = eta * x + line.allpass_in - eta * line.allpass_state;
  line.allpass_in = x;
  line.allpass_state = y;
  return y;
}

}  // namespace hvc
