#include "client/web/wire.h"

#include <google/protobuf/util/json_util.h>

#include "core/util/json_message.h"
#include "core/util/json_writer.h"

namespace hvc::web {

std::string to_json(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string out;
  if (!google::protobuf::util::MessageToJsonString(message, &out, options).ok()) return "{}";
  return out;
}

namespace {

TabMessage binary_message(PayloadKind kind, const hvcast::v1::ServerEvent& header,
                          const std::string& payload) {
  const std::string json = to_json(header);
  TabMessage m;
  m.binary = true;
  m.bytes.reserve(5 + json.size() + payload.size());
  m.bytes.push_back(static_cast<char>(kind));
  const auto n = static_cast<std::uint32_t>(json.size());
  for (int i = 0; i < 4; ++i) m.bytes.push_back(static_cast<char>((n >> (8 * i)) & 0xff));
  m.bytes += json;
  m.bytes += payload;
  return m;
}

}  // namespace

TabMessage encode_event(hvcast::v1::ServerEvent& event, std::int64_t received_us) {
  TabMessage m;
  if (event.has_frame()) {
    const std::string jpeg = std::move(*event.mutable_frame()->mutable_jpeg());
    event.mutable_frame()->clear_jpeg();
    m = binary_message(PayloadKind::kFrame, event, jpeg);
    m.is_frame = true;
  } else if (event.has_audio()) {
    const std::string opus = std::move(*event.mutable_audio()->mutable_opus());
    event.mutable_audio()->clear_opus();
    m = binary_message(PayloadKind::kAudio, event, opus);
    m.is_audio = true;
  } else {
    m.bytes = to_json(event);
  }
  m.received_us = received_us;
  return m;
}

TabMessage text_message(std::string json) {
  TabMessage m;
  m.bytes = std::move(json);
  return m;
}

std::string closed_message(int grpc_code, std::string_view message) {
  JsonWriter w;
  w.begin_object().key("closed").begin_object();
  w.key("code").value(grpc_code).key("message").value(message);
  return w.end_object().end_object().str();
}

std::string gateway_error_message(std::string_view message) {
  JsonWriter w;
  w.begin_object().key("gateway_error").begin_object().key("message").value(message);
  return w.end_object().end_object().str();
}

StatusOr<hvcast::v1::ClientUpdate> decode_update(std::string_view json) {
  hvcast::v1::ClientUpdate update;
  HVC_RETURN_IF_ERROR(parse_json_message(json, update, "update"));
  return update;
}

}  // namespace hvc::web
