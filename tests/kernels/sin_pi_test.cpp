// The highlight bands' |sin(pi x)| agrees with libm's sine to float precision over the whole
// range the renderer feeds it, and at the points where its argument reduction switches.
#include "kernels/math/sin_pi.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hvc {
namespace {

TEST(AbsSinPi, MatchesLibmWithinTwoTenMillionthsFromZeroToAThousandPeriods) {
  double worst = 0;
  for (double x = 0; x < 1000.0; x += 0.000977) {
    const double exact = std::fabs(std::sin(3.14159265358979323846 * double(float(x))));
    worst = std::fmax(worst, std::fabs(abs_sin_pi(float(x)) - exact));
  }
  EXPECT_LT(worst, 2e-7) << "(allowing for float's rounding of x itself near large x)";
}

TEST(AbsSinPi, IsZeroAtIntegersOneAtHalvesAndEvenInX) {
  for (float k : {0.0f, 1.0f, 2.0f, 17.0f}) {
    EXPECT_EQ(abs_sin_pi(k), 0.0f);
    EXPECT_NEAR(abs_sin_pi(k + 0.5f), 1.0f, 2e-7f);
    EXPECT_EQ(abs_sin_pi(-k - 0.3f), abs_sin_pi(k + 0.3f));
  }
}

}  // namespace
}  // namespace hvc
