#include "core/util/api_token.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "test_support.h"

namespace hvc {
namespace {

using testing::TempDir;

TEST(ApiToken, ComesFromAFileOrTheEnvironmentBeforeTheFlag) {
  TempDir dir;
  const std::string file = dir.write("token", "from-file\r\nsecond line\n");
  EXPECT_EQ(*resolve_api_token("from-flag", file), "from-file");
  setenv("HVCAST_API_TOKEN", "from-env", 1);
  EXPECT_EQ(*resolve_api_token("from-flag", ""), "from-env");
  unsetenv("HVCAST_API_TOKEN");
  EXPECT_EQ(*resolve_api_token("from-flag", ""), "from-flag");
}

TEST(ApiToken, AMissingOrEmptyFileIsAnErrorNamingIt) {
  TempDir dir;
  auto missing = resolve_api_token("", dir.file("missing"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("missing"), std::string::npos);
  auto empty = resolve_api_token("", dir.write("empty", "\n"));
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.status().message().find("no token on line 1"), std::string::npos);
}

}  // namespace
}  // namespace hvc
