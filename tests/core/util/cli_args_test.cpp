// The tools' command-line value parsing (core/util/cli_args.h).
#include "core/util/cli_args.h"

#include <gtest/gtest.h>

namespace hvc {
namespace {

TEST(CliArgs, AChoiceGivesItsPlaceAndAnythingElseAnErrorListingTheChoices) {
  EXPECT_EQ(*parse_choice_arg("--jpeg-from", "gpu", {"gpu", "yuv", "rgb"}), 0);
  EXPECT_EQ(*parse_choice_arg("--jpeg-from", "rgb", {"gpu", "yuv", "rgb"}), 2);
  EXPECT_EQ(parse_choice_arg("--jpeg-from", "png", {"gpu", "yuv", "rgb"}).status().message(),
            "--jpeg-from must be gpu, yuv or rgb, not 'png'");
  EXPECT_EQ(parse_choice_arg("--texels", "", {"float", "half"}).status().message(),
            "--texels must be float or half, not ''");
  EXPECT_FALSE(parse_choice_arg("--share-frames", "On", {"on", "off"}).ok());  // exact words
}

}  // namespace
}  // namespace hvc
