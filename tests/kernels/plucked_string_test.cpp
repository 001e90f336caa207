// The plucked-string waveguide: exact pitch between integer lengths for every fractional-delay
// method, loop gain below one for every parameter, no NaN, infinity or subnormal floats, and
// bounded output for the shortest and longest strings.
#include "kernels/audio/plucked_string.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/audio/pitch_estimate.h"

namespace hvc {
namespace {

struct TestString {
  std::vector<float> r, l;
  PluckedString s;
  explicit TestString(int capacity = 8192,
                      FractionalDelayMethod m = FractionalDelayMethod::kLagrange3)
      : r(capacity), l(capacity) {
    s.right.data = r.data();
    s.left.data = l.data();
    s.right.mask = s.left.mask = capacity - 1;
    s.method = m;
  }
  std::vector<float> run(int n) {
    std::vector<float> out(static_cast<std::size_t>(n));
    for (float& v : out) v = string_step(s);
    return out;
  }
};

TEST(PluckedString, PitchIsWithinOneCentFrom80HzTo2kHzIncludingFractionalLengths) {
  for (auto method : {FractionalDelayMethod::kLagrange3, FractionalDelayMethod::kAllpass}) {
    for (double f : {80.0, 110.37, 220.0, 261.63, 440.71, 999.9, 1500.5, 2000.0}) {
      TestString t(8192, method);
      t.s.rail_delay = rail_delay_for(float(f), 48000.0f);
      set_loop_gain(t.s, 0.9995f);
      pluck(t.s, 0.5f, 0.2f);
      const std::vector<float> y = t.run(48000);
      const double e = cents(estimate_f0(y, 48000.0, f, 4800), f);
      EXPECT_LT(std::fabs(e), 1.0) << f << " Hz, method " << int(method) << ": " << e << " cents";
    }
  }
}

TEST(PluckedString, EveryMethodStaysBoundedWhileTheLengthChangesEverySample) {
  for (auto method : {FractionalDelayMethod::kLinear, FractionalDelayMethod::kLagrange3,
                      FractionalDelayMethod::kAllpass}) {
    TestString t(8192, method);
    t.s.rail_delay = 300.0f;
    set_loop_gain(t.s, 0.9999f);
    pluck(t.s, 1.0f, 0.2f);
    for (int i = 0; i < 48000 * 2; ++i) {
      // A sweep from 300 down to 3 samples and back, with a wobble.
      const float phase = float(i) / 96000.0f;
      t.s.rail_delay =
          3.0f + 297.0f * std::fabs(1.0f - 2.0f * phase) + 0.5f * std::sin(float(i) * 0.01f) + 0.5f;
      const float v = string_step(t.s);
      ASSERT_TRUE(std::isfinite(v)) << int(method);
      ASSERT_LE(std::fabs(v), 4.0f) << int(method);
    }
  }
}

TEST(PluckedString, LoopGainIsClampedBelowOneForEveryInput) {
  TestString t;
  for (float g : {0.5f, 0.99999f, 1.0f, 1.5f, std::numeric_limits<float>::infinity(),
                  std::numeric_limits<float>::quiet_NaN(), -1.0f}) {
    set_loop_gain(t.s, g);
    EXPECT_LE(t.s.loop_gain, kMaxLoopGain) << g;
    EXPECT_GE(t.s.loop_gain, 0.0f) << g;
  }
}

TEST(PluckedString, GainOfExactlyOneIsMadeSafeAndTheStringStillDecays) {
  TestString t;
  t.s.rail_delay = 50.0f;
  set_loop_gain(t.s, 1.0f);
  pluck(t.s, 1.0f, 0.3f);
  const std::vector<float> y = t.run(48000 * 20);
  double early = 0, late = 0;
  for (int i = 0; i < 4800; ++i) early = std::max(early, double(std::fabs(y[i])));
  for (std::size_t i = y.size() - 4800; i < y.size(); ++i)
    late = std::max(late, double(std::fabs(y[i])));
  EXPECT_LT(late, early);
  for (float v : y) ASSERT_TRUE(std::isfinite(v));
}

TEST(PluckedString, IdleStringFlushesToZeroAndNeverHoldsSubnormals) {
  // A string left ringing for minutes decays into subnormal range unless flushed: there a
  // sample took 113 ns instead of 4 ns on the GPU machine's CPU.
  TestString t;
  t.s.rail_delay = 120.3f;
  set_loop_gain(t.s, 0.99f);
  pluck(t.s, 1.0f, 0.2f);
  const std::vector<float> y = t.run(48000 * 60 * 3);  // three minutes
  for (float v : y) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_FALSE(std::fpclassify(v) == FP_SUBNORMAL);
  }
  EXPECT_EQ(y.back(), 0.0f);
  for (float v : t.r) ASSERT_FALSE(std::fpclassify(v) == FP_SUBNORMAL);
  for (float v : t.l) ASSERT_FALSE(std::fpclassify(v) == FP_SUBNORMAL);
}

TEST(PluckedString, ShortestAndLongestStringsStayBounded) {
  for (float delay : {kMinFractionalDelay, 2.3f, 4000.0f}) {
    TestString t;
    t.s.rail_delay = delay;
    set_loop_gain(t.s, kMaxLoopGain);
    pluck(t.s, 1.0f, 0.2f);
    const std::vector<float> y = t.run(48000 * 5);
    for (float v : y) {
      ASSERT_TRUE(std::isfinite(v)) << delay;
      ASSERT_LE(std::fabs(v), 2.0f) << delay;
    }
  }
}

TEST(PluckedString, FractionalLengthsNearZeroAndOneGiveTheRightPitch) {
  for (float frac : {0.001f, 0.01f, 0.99f, 0.999f}) {
    TestString t;
    t.s.rail_delay = 100.0f + frac;
    set_loop_gain(t.s, 0.9995f);
    pluck(t.s, 0.5f, 0.2f);
    const double f = fundamental_for(t.s.rail_delay, 48000.0f);
    const std::vector<float> y = t.run(48000);
    EXPECT_LT(std::fabs(cents(estimate_f0(y, 48000.0, f, 4800), f)), 1.0) << frac;
  }
}

}  // namespace
}  // namespace hvc
