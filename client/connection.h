// How a thin client reaches the server: the address, the API token and TLS, from the same flags
// in every client (hvcast-client, hvcast-web), with errors that name the flag.
#pragma once

#include <grpcpp/grpcpp.h>

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

#include "core/util/status.h"

namespace hvc::client {

struct ServerConnection {
  std::string address = "127.0.0.1:50051";
  std::string api_token, api_token_file;
  std::string tls_ca, tls_cert, tls_key;  // PEM files; TLS when tls_ca is given
  std::string tls_server_name;            // the name the certificate carries (ADDR an IP)

  // Sets the field that `flag` names (--server, --api-token, --api-token-file, --tls-ca,
  // --tls-cert, --tls-key, --tls-server-name); false if `flag` is none of them.
  bool set(const std::string& flag, const std::string& value);
};

// The connection flags, for a usage text.
extern const char* const kConnectionUsage;

struct OpenChannel {
  std::shared_ptr<grpc::Channel> channel;
  std::string api_token;  // resolved (file, environment, flag); empty: none

  // Adds the token, and a deadline when seconds > 0.
  void prepare(grpc::ClientContext& ctx, int deadline_seconds = 0) const;

  // Another channel to the same server over a connection of its own (gRPC otherwise shares one
  // connection between channels of equal settings): what fails on it, such as a call the server
  // or a proxy resets the connection for, ends no call of another channel.
  std::shared_ptr<grpc::Channel> own_connection() const;

  std::string address;
  std::shared_ptr<grpc::ChannelCredentials> credentials;
  grpc::ChannelArguments arguments;
};

// The longest metadata value a client sends (a session id is under 80 bytes; gRPC's own bound on
// all of a call's metadata is 8 KiB, past which the whole connection's calls fail).
inline constexpr std::size_t kMaxMetadataValueBytes = 256;

// A value that goes into gRPC metadata (`hvcast-session`, ...) must be printable ASCII and at most
// kMaxMetadataValueBytes: gRPC aborts the process on any other byte. The error names `field`.
Status check_metadata_value(std::string_view field, std::string_view value);

// Reads the token and certificate files and makes the channel (connecting lazily). Errors name
// the flag and the file.
StatusOr<OpenChannel> open_channel(const ServerConnection& connection);

}  // namespace hvc::client
