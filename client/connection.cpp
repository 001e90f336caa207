#include "client/connection.h"

#include <chrono>
#include <fstream>
#include <sstream>

#include "core/util/api_token.h"

namespace hvc::client {

const char* const kConnectionUsage =
    "  --server ADDR (127.0.0.1:50051)  --api-token-file FILE | --api-token TOKEN\n"
    "  --tls-ca PEM [--tls-cert PEM --tls-key PEM] [--tls-server-name NAME]\n"
    "The token is the first line of --api-token-file, else $HVCAST_API_TOKEN, else --api-token.\n"
    "--tls-ca speaks TLS to a server whose certificate that CA signed (--tls-cert/--tls-key: a\n"
    "client certificate, where the server asks for one; --tls-server-name: the name the\n"
    "certificate carries, where ADDR is an IP address).\n";

bool ServerConnection::set(const std::string& flag, const std::string& value) {
  std::string* field = flag == "--server"            ? &address
                       : flag == "--api-token"       ? &api_token
                       : flag == "--api-token-file"  ? &api_token_file
                       : flag == "--tls-ca"          ? &tls_ca
                       : flag == "--tls-cert"        ? &tls_cert
                       : flag == "--tls-key"         ? &tls_key
                       : flag == "--tls-server-name" ? &tls_server_name
                                                     : nullptr;
  if (field == nullptr) return false;
  *field = value;
  return true;
}

namespace {

StatusOr<std::string> read_pem(const std::string& path, const char* flag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return not_found(std::string(flag) + " " + path + ": cannot read it");
  std::stringstream ss;
  ss << in.rdbuf();
  if (ss.str().empty()) return invalid_argument(std::string(flag) + " " + path + ": empty");
  return ss.str();
}

StatusOr<std::shared_ptr<grpc::ChannelCredentials>> credentials(const ServerConnection& c) {
  if (c.tls_ca.empty()) {
    if (!c.tls_cert.empty() || !c.tls_key.empty()) {
      return invalid_argument("--tls-cert and --tls-key need --tls-ca");
    }
    return grpc::InsecureChannelCredentials();
  }
  if (c.tls_cert.empty() != c.tls_key.empty()) {
    return invalid_argument("--tls-cert and --tls-key go together");
  }
  grpc::SslCredentialsOptions options;
  HVC_ASSIGN_OR_RETURN(options.pem_root_certs, read_pem(c.tls_ca, "--tls-ca"));
  if (!c.tls_cert.empty()) {
    HVC_ASSIGN_OR_RETURN(options.pem_cert_chain, read_pem(c.tls_cert, "--tls-cert"));
    HVC_ASSIGN_OR_RETURN(options.pem_private_key, read_pem(c.tls_key, "--tls-key"));
  }
  return grpc::SslCredentials(options);
}

}  // namespace

void OpenChannel::prepare(grpc::ClientContext& ctx, int deadline_seconds) const {
  if (!api_token.empty()) ctx.AddMetadata("authorization", "Bearer " + api_token);
  if (deadline_seconds > 0) {
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(deadline_seconds));
  }
}

std::shared_ptr<grpc::Channel> OpenChannel::own_connection() const {
  grpc::ChannelArguments args = arguments;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  return grpc::CreateCustomChannel(address, credentials, args);
}

Status check_metadata_value(std::string_view field, std::string_view value) {
  if (value.size() > kMaxMetadataValueBytes) {
    return invalid_argument(std::string(field) + ": " + std::to_string(value.size()) +
                            " bytes, more than the " + std::to_string(kMaxMetadataValueBytes) +
                            " a value sent as gRPC metadata may have");
  }
  for (std::size_t i = 0; i < value.size(); ++i) {
    const auto c = static_cast<unsigned char>(value[i]);
    if (c < 0x20 || c > 0x7e) {
      constexpr const char* kHex = "0123456789abcdef";
      return invalid_argument(std::string(field) + ": byte " + std::to_string(i) + " (0x" +
                              kHex[c >> 4] + kHex[c & 15] +
                              ") is not printable ASCII, which gRPC metadata must be");
    }
  }
  return ok_status();
}

StatusOr<OpenChannel> open_channel(const ServerConnection& c) {
  if (c.address.empty()) return invalid_argument("--server: give HOST:PORT");
  OpenChannel out;
  HVC_ASSIGN_OR_RETURN(out.api_token, resolve_api_token(c.api_token, c.api_token_file));
  HVC_ASSIGN_OR_RETURN(out.credentials, credentials(c));
  out.address = c.address;
  out.arguments.SetMaxReceiveMessageSize(64 << 20);
  out.arguments.SetMaxSendMessageSize(16 << 20);
  if (!c.tls_server_name.empty()) out.arguments.SetSslTargetNameOverride(c.tls_server_name);
  out.channel = grpc::CreateCustomChannel(c.address, out.credentials, out.arguments);
  return out;
}

}  // namespace hvc::client
