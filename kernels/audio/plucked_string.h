// An ideal plucked string as a digital waveguide (the paper's auditory model): the displacement
// is the sum of a right-going and a left-going travelling wave, y(x, t) = y_r(x - ct) +
// y_l(x + ct), each held in a delay line ("rail") of D samples. Both ends reflect with a sign
// change; the bridge end passes the wave through the loss filter g (1 + z^-1) / 2, whose phase
// delay is exactly half a sample at every frequency, so the partials stay harmonic. One trip
// round the loop takes 2 D + 1/2 samples: f0 = R / (2 D + 1/2).
//
// The paper writes the pitch as p = 2R/l with l "the length of the delay line"; read literally
// that is four times our f0 for l = D. We keep the physics (f0 = R / loop length) and map the
// probe to a loop length; docs/audio.md says more.
//
// Stability: |H(e^jw)| = g |cos(w/2)| <= g, so the loop gain stays below one whenever g < 1;
// set_loop_gain clamps g to [0, kMaxLoopGain]. Values that decay below kFlushBelow are flushed to
// zero as they are written, so a string left idle never computes on subnormal floats (which cost
// 113 ns a sample against 4 ns on the GPU machine's CPU).
#pragma once

#include <cmath>

#include "kernels/audio/fractional_delay.h"
#include "kernels/hd.h"

namespace hvc {

inline constexpr float kMaxLoopGain = 0.99999f;
inline constexpr float kFlushBelow = 1e-20f;

struct PluckedString {
  DelayLine right, left;      // right-going rail (toward the bridge), left-going (toward the nut)
  float rail_delay = 100.0f;  // D, samples (fractional)
  float loop_gain = 0.999f;
  float loss_previous = 0.0f;  // the loss filter's one sample of memory
  FractionalDelayMethod method = FractionalDelayMethod::kLagrange3;
};

// The rail delay that gives fundamental f0 (Hz) at sample rate R.
HVC_HD inline float rail_delay_for(float f0, float sample_rate) {
  return 0.5f * (sample_rate / f0 - 0.5f);
}
HVC_HD inline float fundamental_for(float rail_delay, float sample_rate) {
  return sample_rate / (2.0f * rail_delay + 0.5f);
}

HVC_HD inline float flush_tiny(float v) { return std::fabs(v) < kFlushBelow ? 0.0f : v; }

HVC_HD inline void set_loop_gain(PluckedString& s, float g) {
  s.loop_gain = g > kMaxLoopGain ? kMaxLoopGain : (g > 0.0f ? g : 0.0f);  // NaN -> 0
}

// Adds a pluck: a triangle of peak `amplitude` at `position` (fraction of the string from the
// bridge, in (0, 1)), zero velocity, split evenly over the two rails. Adds to what sounds, so a
// re-pluck while the string rings does not cut it off, and the ends stay at rest (no click).
HVC_HD inline void pluck(PluckedString& s, float amplitude, float position) {
  const int n = static_cast<int>(s.rail_delay);
  if (n < 2) return;
  for (int k = 1; k <= n; ++k) {
    // Rail tap k holds the wave k samples from its entry end: the right rail enters at the nut
    // (x = 1 - k/n from the bridge), the left rail at the bridge (x = k/n).
    const float xr = 1.0f - float(k) / float(n), xl = float(k) / float(n);
    auto shape = [&](float x) {
      return x < position ? x / position : (1.0f - x) / (1.0f - position);
    };
    float& r = s.right.data[(s.right.write - k) & s.right.mask];
    float& l = s.left.data[(s.left.write - k) & s.left.mask];
    r += 0.5f * amplitude * shape(xr);
    l += 0.5f * amplitude * shape(xl);
  }
}

// One output sample (the wave arriving at the bridge), advancing the string by one sample.
HVC_HD inline float string_step(PluckedString& s) {
  const float omega = 6.28318531f / (2.0f * s.rail_delay + 0.5f);  // the fundamental
  const float at_bridge = read_fractional(s.right, s.rail_delay, s.method, omega);
  const float at_nut = read_fractional(s.left, s.rail_delay, s.method, omega);
  const float lossy = s.loop_gain * 0.5f * (at_bridge + s.loss_previous);
  s.loss_previous = at_bridge;
  s.left.push(flush_tiny(-lossy));
  s.right.push(flush_tiny(-at_nut));
  return at_bridge;
}

}  // namespace hvc
