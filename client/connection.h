// How a thin client reaches the server: the address, the API token and TLS, from the same flags
// in every client (hvcast-client, hvcast-web), with errors that name the flag.
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <string>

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
};

// Reads the token and certificate files and makes the channel (connecting lazily). Errors name
// the flag and the file.
StatusOr<OpenChannel> open_channel(const ServerConnection& connection);

}  // namespace hvc::client
