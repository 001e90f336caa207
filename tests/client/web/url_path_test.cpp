// Request paths as the gateway routes them: escapes decode, plain text passes, and malformed or
// unsafe escapes are errors that name the escape.
#include "client/web/url_path.h"

#include <gtest/gtest.h>

namespace hvc::web {
namespace {

TEST(UrlPath, PercentEscapesDecodeAndPlainTextPasses) {
  EXPECT_EQ(*decode_path_segment("hcn-hnc"), "hcn-hnc");
  EXPECT_EQ(*decode_path_segment("hcn%2Dhnc"), "hcn-hnc");
  EXPECT_EQ(*decode_path_segment("my%20scene%2b1"), "my scene+1");
  EXPECT_EQ(*decode_path_segment("a+b"), "a+b") << "'+' is a space only in form bodies";
  EXPECT_EQ(*decode_path_segment("%C3%A9"), "\xC3\xA9") << "UTF-8 bytes pass through";
  EXPECT_EQ(*decode_path_segment(""), "");
}

TEST(UrlPath, MalformedAndUnsafeEscapesAreErrorsNamingTheEscape) {
  for (const char* bad : {"x%", "x%4", "x%G1", "x%4z"}) {
    const auto r = decode_path_segment(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.status().message().find("malformed percent-escape"), std::string::npos)
        << r.status().message();
  }
  for (const char* unsafe : {"a%2Fb", "a%00", "a%0A", "a%7f"}) {
    const auto r = decode_path_segment(unsafe);
    ASSERT_FALSE(r.ok()) << unsafe;
    EXPECT_NE(r.status().message().find("cannot hold"), std::string::npos) << r.status().message();
  }
}

}  // namespace
}  // namespace hvc::web
