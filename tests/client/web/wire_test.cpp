#include "client/web/wire.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include "web_support.h"

namespace hvc::web {
namespace {

namespace v1 = hvcast::v1;
using testing::split_binary;

TEST(Wire, AFrameIsItsHeaderAsJsonThenTheJpegBytes) {
  v1::ServerEvent e;
  e.mutable_frame()->set_jpeg(std::string("\xff\xd8jpeg\0bytes", 12));
  e.mutable_frame()->set_width(640);
  e.mutable_frame()->set_update_sequence(7);
  const TabMessage m = encode_event(e, 123);
  ASSERT_TRUE(m.binary);
  EXPECT_TRUE(m.is_frame);
  EXPECT_EQ(m.received_us, 123);
  EXPECT_EQ(m.bytes[0], 1);
  const auto [header, payload] = split_binary(m.bytes);
  EXPECT_EQ(payload, std::string("\xff\xd8jpeg\0bytes", 12));
  v1::ServerEvent back;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(header, &back).ok()) << header;
  EXPECT_EQ(back.frame().width(), 640);
  EXPECT_EQ(back.frame().update_sequence(), 7u);
  EXPECT_TRUE(back.frame().jpeg().empty()) << "the JPEG travels once, as the payload";
}

TEST(Wire, AnAudioPacketCarriesItsOpusBytesAndItsProbe) {
  v1::ServerEvent e;
  e.mutable_audio()->set_opus("opus");
  e.mutable_audio()->set_probe("nc-bond");
  e.mutable_audio()->set_pitch_hz(236.5);
  const TabMessage m = encode_event(e, 0);
  ASSERT_TRUE(m.binary);
  EXPECT_TRUE(m.is_audio);
  EXPECT_EQ(m.bytes[0], 2);
  const auto [header, payload] = split_binary(m.bytes);
  EXPECT_EQ(payload, "opus");
  EXPECT_NE(header.find("\"probe\":\"nc-bond\""), std::string::npos) << header;
  EXPECT_NE(header.find("236.5"), std::string::npos) << header;
}

TEST(Wire, NoticesAndErrorsAreTextJson) {
  v1::ServerEvent e;
  e.mutable_error()->set_code(3);
  e.mutable_error()->set_message("camera.fov_deg: out of range");
  const TabMessage m = encode_event(e, 0);
  EXPECT_FALSE(m.binary);
  EXPECT_FALSE(m.is_frame);
  EXPECT_NE(m.bytes.find("camera.fov_deg: out of range"), std::string::npos) << m.bytes;
  EXPECT_NE(
      closed_message(7, "bad \"token\"").find(R"({"closed":{"code":7,"message":"bad \"token\""}})"),
      std::string::npos);
}

TEST(Wire, AnUpdateFromThePageIsAClientUpdateInProtobufJson) {
  auto u = decode_update(R"({"client_sequence": 4, "client_time_us": 99,
                             "camera": {"frame_scene": true, "azimuthDeg": 30}})");
  ASSERT_TRUE(u.ok()) << u.status().to_string();
  EXPECT_EQ(u->client_sequence(), 4u);
  EXPECT_EQ(u->client_time_us(), 99);
  EXPECT_DOUBLE_EQ(u->camera().azimuth_deg(), 30);
}

TEST(Wire, AMalformedUpdateIsAnErrorNamingWhatWasWrong) {
  auto unknown = decode_update(R"({"camera": {"zoom": 2}})");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("zoom"), std::string::npos)
      << unknown.status().message();
  auto broken = decode_update("{\"time\": ");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.status().message().find("update"), std::string::npos);
}

}  // namespace
}  // namespace hvc::web
