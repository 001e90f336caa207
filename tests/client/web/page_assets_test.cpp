#include "client/web/page_assets.h"

#include <gtest/gtest.h>

#include "client/web/http_session.h"
#include "test_support.h"

namespace hvc::web {
namespace {

TEST(PageAssets, ThePageIsBuiltIntoTheGateway) {
  const auto index = find_page_file("/", "");
  ASSERT_TRUE(index.has_value());
  EXPECT_EQ(index->content_type, "text/html; charset=utf-8");
  EXPECT_NE(index->bytes.find("/js/main.js"), std::string::npos);
  const auto main_js = find_page_file("/js/main.js", "");
  ASSERT_TRUE(main_js.has_value());
  EXPECT_EQ(main_js->content_type, "text/javascript; charset=utf-8");
  EXPECT_FALSE(find_page_file("/js/none.js", "").has_value());
}

TEST(PageAssets, AWebRootServesItsFilesAndNothingOutsideIt) {
  testing::TempDir dir;
  dir.write("index.html", "<p>dev</p>");
  dir.write("secret.txt", "no");
  const std::string root = dir.file("");
  ASSERT_TRUE(find_page_file("/", root).has_value());
  EXPECT_EQ(find_page_file("/", root)->bytes, "<p>dev</p>");
  EXPECT_FALSE(find_page_file("/../" + std::string("etc/passwd"), root).has_value());
  EXPECT_FALSE(find_page_file("/%2e%2e/etc/passwd", root).has_value());
  EXPECT_FALSE(find_page_file("relative", root).has_value());
}

TEST(HttpSession, ServerStatusesMapToTheirHttpCounterparts) {
  EXPECT_EQ(http_status_for(0), 200);
  EXPECT_EQ(http_status_for(3), 400);
  EXPECT_EQ(http_status_for(5), 404);
  EXPECT_EQ(http_status_for(7), 403);
  EXPECT_EQ(http_status_for(8), 429);
  EXPECT_EQ(http_status_for(14), 503);
  EXPECT_EQ(http_status_for(13), 500);
}

TEST(Gateway, AListenAddressIsHostColonPort) {
  EXPECT_EQ(parse_listen_address("127.0.0.1:8080")->port, 8080);
  EXPECT_EQ(parse_listen_address("[::1]:0")->host, "::1");
  EXPECT_EQ(parse_listen_address("localhost:9")->host, "127.0.0.1");
  for (const char* bad : {"8080", "127.0.0.1:", "127.0.0.1:70000", "my-host:80", ":80"}) {
    auto a = parse_listen_address(bad);
    ASSERT_FALSE(a.ok()) << bad;
    EXPECT_NE(a.status().message().find("--listen"), std::string::npos) << a.status().message();
  }
}

}  // namespace
}  // namespace hvc::web
