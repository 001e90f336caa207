// Opacity correction and front-to-back compositing stay in range for every step and extinction
// the renderer can be given, and terminate exactly at the stated transmittance.
#include "kernels/optics/compositing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hvc {
namespace {

TEST(StepOpacity, StaysInZeroOneForStepsFromTenThousandthToTenVoxels) {
  for (float step = 1e-4f; step <= 10.0f; step *= 1.7f) {
    for (float sigma : {0.0f, 1e-6f, 0.8f, 4.0f, 1e3f, 1e30f}) {
      const float a = step_opacity(sigma, step * 0.25f);
      EXPECT_GE(a, 0.0f);
      EXPECT_LE(a, 1.0f);
    }
  }
}

TEST(StepOpacity, KeepsPrecisionForTinySteps) {
  // 1 - exp(-x) rounds to 0 in float for x = 1e-9; the series does not.
  EXPECT_NEAR(step_opacity(1e-3f, 1e-6f), 1e-9f, 1e-12f);
}

TEST(StepOpacity, EqualsOneMinusExpWithinTwoMillionthsRelativelyFromTinyToOpaqueSteps) {
  // Both sides of the switch from the series to exp, and the switch itself.
  for (double x = 1e-9; x < 40.0; x *= 1.01) {
    const double exact = -std::expm1(-x);
    const float a = step_opacity(static_cast<float>(x), 1.0f);
    EXPECT_NEAR(a, exact, 2e-6 * exact) << "x = " << x;
  }
  EXPECT_NEAR(step_opacity(0.0625f, 1.0f), -std::expm1(-0.0625), 1e-7);
  EXPECT_NEAR(step_opacity(std::nextafter(0.0625f, 0.0f), 1.0f), -std::expm1(-0.0625), 1e-7);
}

TEST(StepOpacity, ZeroNegativeAndNanExtinctionAreTransparent) {
  EXPECT_EQ(step_opacity(0.0f, 1.0f), 0.0f);
  EXPECT_EQ(step_opacity(-3.0f, 1.0f), 0.0f);
  EXPECT_EQ(step_opacity(std::numeric_limits<float>::quiet_NaN(), 1.0f), 0.0f);
  EXPECT_EQ(step_opacity(std::numeric_limits<float>::infinity(), 1.0f), 1.0f);
}

TEST(StepOpacity, TwoHalfStepsEqualOneFullStep) {
  // The correction that keeps an image's character when the step changes.
  const float full = step_opacity(2.0f, 0.5f);
  const float half = step_opacity(2.0f, 0.25f);
  EXPECT_NEAR(1.0f - (1.0f - half) * (1.0f - half), full, 1e-6f);
}

TEST(Accumulator, TransmittanceUnderflowsToZeroNotNegative) {
  Accumulator acc;
  for (int i = 0; i < 100000; ++i) acc.add({1, 1, 1}, 0.5f);
  EXPECT_GE(acc.transmittance, 0.0f);
  EXPECT_NEAR(acc.colour().x, 1.0f, 1e-5f);
}

TEST(Accumulator, TerminatesExactlyAtTheThreshold) {
  Accumulator acc;
  acc.add({1, 0, 0}, 0.5f);
  EXPECT_TRUE(acc.opaque(0.5f));  // at the threshold counts as opaque
  EXPECT_FALSE(acc.opaque(0.4999f));
}

TEST(Accumulator, FullyOpaqueSampleHidesEverythingBehind) {
  Accumulator acc;
  acc.add({0, 0, 1}, 1.0f);
  acc.add({1, 0, 0}, 0.7f);
  EXPECT_EQ(acc.transmittance, 0.0);
  EXPECT_EQ(acc.colour().x, 0.0f);
  EXPECT_EQ(acc.colour().z, 1.0f);
}

}  // namespace
}  // namespace hvc
