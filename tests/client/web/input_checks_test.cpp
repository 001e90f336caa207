// What the gateway checks of a browser's requests and updates, as pure functions.
#include "client/web/input_checks.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

namespace hvc::web {
namespace {

TEST(GatewayInputChecks, HostNamesAreComparedWithoutPortCaseOrTrailingDot) {
  EXPECT_TRUE(host_allowed("", {}));
  EXPECT_TRUE(host_allowed("127.0.0.1:8080", {}));
  EXPECT_TRUE(host_allowed("10.1.2.3", {}));
  EXPECT_TRUE(host_allowed("[fe80::1]:8080", {}));
  EXPECT_TRUE(host_allowed("LocalHost.:8080", {}));
  EXPECT_FALSE(host_allowed("evil.example:8080", {}));
  EXPECT_FALSE(host_allowed("127.0.0.1.evil.example", {}));
  EXPECT_FALSE(host_allowed("[::1", {}));
  EXPECT_FALSE(host_allowed("fe80::1", {})) << "a v6 address in a Host needs brackets";
  EXPECT_TRUE(host_allowed("class.example:443", {"class.example"}));
  EXPECT_TRUE(host_allowed("class.example", {"Class.Example:8080"}));
  EXPECT_FALSE(host_allowed("sub.class.example", {"class.example"}));
}

TEST(GatewayInputChecks, OnlyTheGatewaysOwnPagesOrAllowedOnesOpenTabs) {
  EXPECT_TRUE(origin_allowed("", "127.0.0.1:8080", {}));  // not a browser
  EXPECT_TRUE(origin_allowed("http://127.0.0.1:8080", "127.0.0.1:8080", {}));
  EXPECT_FALSE(origin_allowed("http://evil.example", "127.0.0.1:8080", {}));
  EXPECT_TRUE(origin_allowed("https://class.example", "127.0.0.1:8080", {"https://class.example"}));
}

hvcast::v1::ClientUpdate update(const std::string& json) {
  hvcast::v1::ClientUpdate u;
  EXPECT_TRUE(google::protobuf::util::JsonStringToMessage(json, &u).ok()) << json;
  return u;
}

TEST(GatewayInputChecks, AnUpdateIsCheckedForMetadataTheImageBoundAndReferenceFrames) {
  TabLimits limits;
  limits.max_pixels = 100 * 100;
  EXPECT_TRUE(
      check_tab_update(update(R"({"attach": {"session_id": "r1.abc-DEF_9"}})"), limits).ok());
  const auto tab = check_tab_update(update(R"({"attach": {"session_id": "a\tb"}})"), limits);
  EXPECT_EQ(tab.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(tab.message().find("attach.session_id: byte 1 (0x09)"), std::string::npos)
      << tab.message();
  const auto utf8 = check_tab_update(update(R"({"attach": {"session_id": "\u00e9"}})"), limits);
  EXPECT_NE(utf8.message().find("(0xc3)"), std::string::npos) << utf8.message();
  const auto longer = check_tab_update(
      update(R"({"attach": {"session_id": ")" + std::string(257, 'a') + "\"}}"), limits);
  EXPECT_NE(longer.message().find("257 bytes"), std::string::npos) << longer.message();
  EXPECT_TRUE(check_tab_update(
                  update(R"({"attach": {"session_id": ")" + std::string(256, 'a') + "\"}}"), limits)
                  .ok());
  EXPECT_TRUE(check_tab_update(update(R"({"image": {"width": 100, "height": 100}})"), limits).ok());
  const auto big = check_tab_update(update(R"({"image": {"width": 101, "height": 100}})"), limits);
  EXPECT_EQ(big.code(), StatusCode::kResourceExhausted);
  EXPECT_NE(big.message().find("image: 101x100"), std::string::npos) << big.message();
  EXPECT_FALSE(
      check_tab_update(update(R"({"attach": {"image": {"width": 1000, "height": 1000}}})"), limits)
          .ok());
  const auto reference = check_tab_update(
      update(R"({"image": {"width": 10, "height": 10, "quality": "REFERENCE"}})"), limits);
  EXPECT_NE(reference.message().find("image.quality"), std::string::npos);
  // Negative sizes are the server's to refuse (it names the field); the product stays in range.
  EXPECT_TRUE(check_tab_update(update(R"({"image": {"width": -5, "height": 48}})"), limits).ok());
}

}  // namespace
}  // namespace hvc::web
