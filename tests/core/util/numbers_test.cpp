#include "core/util/numbers.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hvc {
namespace {

TEST(ParseReal, AcceptsTheFormsWritersPrint) {
  EXPECT_DOUBLE_EQ(*parse_real("1.5"), 1.5);
  EXPECT_DOUBLE_EQ(*parse_real("+1.5E+02"), 150.0);
  EXPECT_DOUBLE_EQ(*parse_real("-0.12345E-14"), -0.12345e-14);
  EXPECT_DOUBLE_EQ(*parse_real("1.5D-03"), 1.5e-3);
  EXPECT_DOUBLE_EQ(*parse_real("2.0d2"), 200.0);
  EXPECT_DOUBLE_EQ(*parse_real("0.1234-105"), 0.1234e-105);
  EXPECT_DOUBLE_EQ(*parse_real(".5"), 0.5);
}

TEST(ParseReal, RejectsTokensThatAreNotWholeNumbers) {
  for (const char* bad : {"", "abc", "1.5x", "1..2", "--1", "1e", "+"}) {
    EXPECT_FALSE(parse_real(bad).has_value()) << bad;
  }
}

TEST(ParseReal, ParsesNonFiniteSoTheCallerCanNameIt) {
  EXPECT_TRUE(std::isnan(*parse_real("nan")));
  EXPECT_TRUE(std::isinf(*parse_real("-inf")));
}

TEST(ParseInteger, AcceptsSignsAndRejectsFractions) {
  EXPECT_EQ(*parse_integer("-12"), -12);
  EXPECT_EQ(*parse_integer("+7"), 7);
  EXPECT_FALSE(parse_integer("3.0").has_value());
  EXPECT_FALSE(parse_integer("").has_value());
}

TEST(SplitTokens, SplitsOnSpacesAndTabsUpToTheLimit) {
  std::string_view t[3];
  EXPECT_EQ(split_tokens("  a\tb  c d", t, 3), 3);
  EXPECT_EQ(t[0], "a");
  EXPECT_EQ(t[2], "c");
  EXPECT_EQ(split_tokens("   ", t, 3), 0);
}

}  // namespace
}  // namespace hvc
