// What travels between the gateway and a browser tab over its WebSocket.
//
// Page -> gateway: text messages, each one hvcast.v1.ClientUpdate in protobuf's JSON mapping
// (field names as in service.proto; unknown fields are errors).
// Gateway -> page:
//   binary, for a frame or an audio packet: byte 0 the kind (1 frame, 2 audio), bytes 1-4 the
//   header's length (little-endian), the header (the ServerEvent as JSON, its jpeg or opus field
//   left out), then the payload (the JPEG, or one Opus packet);
//   text, for everything else: a JSON object, either a ServerEvent ({"notice": ...},
//   {"error": ...}) or the gateway's own {"closed": {"code": N, "message": "..."}} when the
//   server ends the stream, and {"gateway_error": {"message": "..."}} for an update it refused.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/util/status.h"
#include "hvcast/v1/service.pb.h"

namespace hvc::web {

enum class PayloadKind : std::uint8_t { kFrame = 1, kAudio = 2 };

struct TabMessage {
  bool binary = false;
  bool is_frame = false;  // latest-frame-wins applies to these
  bool is_audio = false;
  std::string bytes;
  std::int64_t received_us = 0;  // when the gateway read it from the server (steady clock)
};

// Takes the event's payload by move (the event is left without it).
TabMessage encode_event(hvcast::v1::ServerEvent& event, std::int64_t received_us);

// A text message (never dropped).
TabMessage text_message(std::string json);

// {"closed": {"code": CODE, "message": MESSAGE}}: the server ended the stream with that gRPC
// status (0 when it finished cleanly).
std::string closed_message(int grpc_code, std::string_view message);
// {"gateway_error": {"message": MESSAGE}}.
std::string gateway_error_message(std::string_view message);

// A ClientUpdate from the page's JSON; the error names what was wrong.
StatusOr<hvcast::v1::ClientUpdate> decode_update(std::string_view json);

// JSON text for a message (protobuf's mapping, proto field names).
std::string to_json(const google::protobuf::Message& message);

}  // namespace hvc::web
