// Uploads through the gateway, as the page makes them: the check, one chunk a request, MakeScene;
// each browser's files its own; the gateway's own bounds; other sites refused.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "client/uploader.h"
#include "test_support.h"
#include "web_support.h"

namespace hvc::testing {
namespace {

namespace http = beast::http;

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Browser {
  int port;
  std::string source;  // its loopback address
  HttpReply post(const std::string& target, const std::string& body,
                 const std::string& origin = "") const {
    std::vector<std::pair<std::string, std::string>> headers = {
        {"Origin", origin.empty() ? "http://127.0.0.1:" + std::to_string(port) : origin}};
    return http_request(port, http::verb::post, target, body, headers, source);
  }
  HttpReply chunk(const std::string& sha, std::size_t size, std::size_t offset,
                  const std::string& data, const std::string& name) const {
    return post("/api/uploads/chunk?sha256=" + sha + "&size=" + std::to_string(size) +
                    "&offset=" + std::to_string(offset) + "&name=" + name,
                data);
  }
};

class GatewayUploads : public ::testing::Test {
 protected:
  TestServer server_;
  std::unique_ptr<web::Gateway> gateway_ = [this] {
    web::GatewayConfig config;
    config.max_upload_bytes = 2 << 20;
    return start_gateway(server_.address(), config);
  }();
};

TEST_F(GatewayUploads, ThePagesCallsUploadAFileInChunksAndMakeASceneOfIt) {
  const Browser page{gateway_->port(), "127.0.0.2"};
  const std::string cube = file_bytes(test_data("uploads/nwchem-hf/hf-total.cube"));
  const std::string sha = client::sha256_hex(cube);
  const auto before = page.post("/api/uploads/check", R"({"sha256": [")" + sha + R"("]})");
  ASSERT_EQ(before.status, 200) << before.body;
  EXPECT_EQ(before.body.find("\"complete\":true"), std::string::npos) << before.body;
  const std::size_t half = cube.size() / 2;
  const auto first = page.chunk(sha, cube.size(), 0, cube.substr(0, half), "hf-total.cube");
  ASSERT_EQ(first.status, 200) << first.body;
  EXPECT_NE(first.body.find("\"received\":\"" + std::to_string(half) + "\""), std::string::npos)
      << first.body;
  const auto second = page.chunk(sha, cube.size(), half, cube.substr(half), "hf-total.cube");
  ASSERT_EQ(second.status, 200) << second.body;
  EXPECT_NE(second.body.find("\"complete\":true"), std::string::npos) << second.body;
  const auto made = page.post("/api/scenes/make", R"({"name": "hf", "files": [{"sha256": ")" + sha +
                                                      R"(", "name": "hf-total.cube"}]})");
  ASSERT_EQ(made.status, 200) << made.body;
  EXPECT_NE(made.body.find("\"guesses\""), std::string::npos);
  EXPECT_NE(made.body.find("no ESP"), std::string::npos) << made.body.substr(0, 400);
  EXPECT_NE(http_get(gateway_->port(), "/api/scenes").body.find("\"hf\""), std::string::npos);

  // Another browser behind the same gateway does not see the file.
  const Browser other{gateway_->port(), "127.0.0.3"};
  const auto theirs = other.post("/api/uploads/check", R"({"sha256": [")" + sha + R"("]})");
  EXPECT_EQ(theirs.body.find("\"complete\":true"), std::string::npos) << theirs.body;
  const auto stolen =
      other.post("/api/scenes/make", R"({"name": "hf2", "files": [{"sha256": ")" + sha + R"("}]})");
  EXPECT_EQ(stolen.status, 404) << stolen.body;
}

TEST_F(GatewayUploads, TheGatewaysBoundsAndOtherSitesAreRefused) {
  const Browser page{gateway_->port(), "127.0.0.2"};
  const std::string sha(64, 'a');
  const auto big = page.chunk(sha, std::size_t(3) << 20, 0, "x", "big.cube");
  EXPECT_EQ(big.status, 429) << big.body;
  EXPECT_NE(big.body.find("--max-upload-mb"), std::string::npos) << big.body;
  // A body over the bound is refused as its header arrives: the gateway answers 400 and closes,
  // often before the client has written it all (then the client's write fails).
  auto refused_while_sending = [&](const std::string& target, const std::string& body) {
    try {
      return page.post(target, body).status == 400;
    } catch (const boost::system::system_error&) {
      return http_get(gateway_->port(), "/healthz").status == 200;  // closed on us, still serving
    }
  };
  EXPECT_TRUE(refused_while_sending("/api/uploads/chunk?sha256=" + sha + "&size=" +
                                        std::to_string(2 << 20) + "&offset=0&name=over.cube",
                                    std::string((1 << 20) + 4096, 'x')))
      << "a chunk over 1 MiB";
  const auto bad_offset = page.chunk(sha, 10, 20, "x", "a.cube");
  EXPECT_EQ(bad_offset.status, 400);
  EXPECT_NE(bad_offset.body.find("offset"), std::string::npos) << bad_offset.body;
  const auto bad_name = page.chunk(sha, 10, 0, "x", "a%00b");
  EXPECT_EQ(bad_name.status, 400) << bad_name.body;
  const auto foreign = page.post("/api/uploads/check", R"({"sha256": []})", "http://evil.example");
  EXPECT_EQ(foreign.status, 403) << foreign.body;
  const auto get = http_get(gateway_->port(), "/api/uploads/check");
  EXPECT_EQ(get.status, 405);
  // Other requests keep their 64 KiB bound.
  EXPECT_TRUE(refused_while_sending("/api/uploads/check", std::string(70000, ' ')));
}

}  // namespace
}  // namespace hvc::testing
