#include "core/util/status.h"

#include <gtest/gtest.h>

namespace hvc {
namespace {

StatusOr<int> half(int x) {
  if (x % 2 != 0) return invalid_argument("odd: " + std::to_string(x));
  return x / 2;
}

StatusOr<int> quarter(int x) {
  HVC_ASSIGN_OR_RETURN(const int h, half(x));
  return half(h);
}

TEST(Status, CarriesCodeAndMessageAndAddsContext) {
  const Status s = not_found("scene 'x'");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.to_string(), "NOT_FOUND: scene 'x'");
  EXPECT_EQ(s.with_context("load").message(), "load: scene 'x'");
  EXPECT_TRUE(ok_status().ok());
}

TEST(StatusOr, PropagatesTheFirstErrorThroughAssignOrReturn) {
  EXPECT_EQ(*quarter(8), 2);
  EXPECT_EQ(quarter(6).status().message(), "odd: 3");
  EXPECT_EQ(quarter(5).status().code(), StatusCode::kInvalidArgument);
}

TEST(StatusOrDeathTest, ReadingTheValueOfAnErrorStopsWithItsMessage) {
  // Not a read of an empty optional (undefined behaviour): a stop that names the error.
  EXPECT_DEATH((void)*quarter(6), "holding an error was read: INVALID_ARGUMENT: odd: 3");
}

}  // namespace
}  // namespace hvc
