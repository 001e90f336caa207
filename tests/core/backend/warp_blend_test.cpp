// The motion-compensated field between two frames, made by each backend, against the series'
// own host reference (FieldSeries::density_at): one code path (kernels/field/motion_warp.h), so
// they agree to the float the backend stores.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/backend/backends.h"
#include "core/render/render_support.h"

namespace hvc {
namespace {

class WarpBlendPaths : public testing::OnEveryRenderPath {};
HVC_ON_EVERY_RENDER_PATH(WarpBlendPaths);

TEST_P(WarpBlendPaths, MatchTheSeriesHostReferenceBetweenFrames) {
  const FieldSeries& series = *testing::builtin_scene()->series;
  for (const auto how :
       {TimeInterpolation::kMotionCompensated, TimeInterpolation::kMotionCompensatedLinear}) {
    for (const bool density : {true, false}) {
      const double t = 0.55;  // between frames 4 and 5
      auto plan = series.warp_plan(t, how, density);
      ASSERT_TRUE(plan.ok());
      ASSERT_NE(*plan, nullptr) << "0.55 lies between frames";
      std::vector<float> made;
      ASSERT_TRUE(backend().warp_blend((*plan)->blend, made).ok());
      const auto reference = density ? series.density_at(t, how) : series.esp_at(t, how);
      ASSERT_TRUE(reference.ok());
      ASSERT_EQ(made.size(), reference->values.size());
      double worst = 0, scale = 0;
      for (std::size_t i = 0; i < made.size(); ++i) {
        worst = std::max(worst, std::fabs(double(made[i]) - reference->values[i]));
        scale = std::max(scale, std::fabs(reference->values[i]));
      }
      EXPECT_LT(worst, 1e-6 * scale)
          << time_interpolation_name(how) << (density ? " density" : " esp");
    }
  }
}

TEST(WarpPlan, IsNeededOnlyBetweenFramesAndNotForACrossfade) {
  const FieldSeries& series = *testing::builtin_scene()->series;
  EXPECT_EQ(*series.warp_plan(series.time_of_frame(3), TimeInterpolation::kMotionCompensated, true),
            nullptr);
  EXPECT_EQ(*series.warp_plan(0.55, TimeInterpolation::kCrossfade, true), nullptr);
  EXPECT_NE(*series.warp_plan(0.55, TimeInterpolation::kMotionCompensated, true), nullptr);
}

}  // namespace
}  // namespace hvc
