#include "server/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/server_builder.h>

#include <chrono>
#include <cstdlib>

#include "core/image/image_io.h"
#include "core/util/log.h"
#include "server/malformed_request_status.h"

namespace hvc::server {

namespace {

StatusOr<std::string> read_pem(const std::string& path, const char* what) {
  auto bytes = read_binary_file(path);
  if (!bytes.ok()) return bytes.status().with_context(what);
  if (bytes->empty()) return invalid_argument(std::string(what) + " " + path + " is empty");
  return std::string(bytes->begin(), bytes->end());
}

}  // namespace

StatusOr<std::shared_ptr<grpc::ServerCredentials>> server_credentials(const ServerConfig& config) {
  const bool cert = !config.tls_cert_file.empty(), key = !config.tls_key_file.empty();
  if (!cert && !key) {
    if (!config.tls_client_ca_file.empty()) {
      return invalid_argument("--tls-client-ca needs --tls-cert and --tls-key");
    }
    return grpc::InsecureServerCredentials();
  }
  if (cert != key) return invalid_argument("TLS needs both --tls-cert and --tls-key");
  grpc::SslServerCredentialsOptions options;
  grpc::SslServerCredentialsOptions::PemKeyCertPair pair;
  HVC_ASSIGN_OR_RETURN(pair.cert_chain, read_pem(config.tls_cert_file, "--tls-cert"));
  HVC_ASSIGN_OR_RETURN(pair.private_key, read_pem(config.tls_key_file, "--tls-key"));
  options.pem_key_cert_pairs.push_back(std::move(pair));
  if (!config.tls_client_ca_file.empty()) {
    HVC_ASSIGN_OR_RETURN(options.pem_root_certs,
                         read_pem(config.tls_client_ca_file, "--tls-client-ca"));
    options.client_certificate_request = GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  }
  return grpc::SslServerCredentials(options);
}

StatusOr<std::unique_ptr<RunningServer>> RunningServer::start(const ServerConfig& config,
                                                              Backend& backend) {
  auto pool = std::make_unique<DevicePool>(backend);
  DevicePool& devices = *pool;
  return start_on(config, devices, std::move(pool));
}

StatusOr<std::unique_ptr<RunningServer>> RunningServer::start(const ServerConfig& config,
                                                              DevicePool& devices) {
  return start_on(config, devices, nullptr);
}

StatusOr<std::unique_ptr<RunningServer>> RunningServer::start_on(
    const ServerConfig& config, DevicePool& devices, std::unique_ptr<DevicePool> owned) {
  auto r = std::unique_ptr<RunningServer>(new RunningServer());
  r->one_device_ = std::move(owned);
  r->service_ = std::make_unique<HvcastServiceImpl>(config, devices);
  HVC_RETURN_IF_ERROR(r->service_->start());
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  HVC_ASSIGN_OR_RETURN(auto credentials, server_credentials(config));
  grpc::ServerBuilder builder;
  builder.AddListeningPort(config.listen, credentials, &r->port_);
  builder.RegisterService(r->service_.get());
  // Reflection v1 beside the plugin's v1alpha, listing what this server serves.
  r->reflection_v1_ = std::make_unique<ReflectionV1>(std::vector<std::string>{
      hvcast::v1::HvcastService::service_full_name(), "grpc.health.v1.Health",
      "grpc.reflection.v1alpha.ServerReflection", "grpc.reflection.v1.ServerReflection"});
  builder.RegisterService(r->reflection_v1_.get());
  // Frames above gRPC's 4 MiB default need explicit limits.
  builder.experimental().SetInterceptorCreators(malformed_request_interceptors());
  builder.SetMaxReceiveMessageSize(config.max_message_bytes);
  builder.SetMaxSendMessageSize(config.max_message_bytes);
  // Keepalive: ping idle connections so dead clients are found and reclaimed within a minute.
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, config.keepalive_ms);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, config.keepalive_timeout_ms);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 5000);
  r->server_ = builder.BuildAndStart();
  if (!r->server_ || r->port_ == 0) {
    return unavailable("cannot listen on '" + config.listen + "' (address in use or invalid)");
  }
  // Health answers for the whole server ("") and for the service by name, as standard probes
  // (grpc_health_probe -service=..., Kubernetes' grpc probes) ask.
  if (auto* health = r->server_->GetHealthCheckService(); health != nullptr) {
    health->SetServingStatus(hvcast::v1::HvcastService::service_full_name(), true);
  }
  if (!config.metrics_listen.empty()) {
    HvcastServiceImpl* service = r->service_.get();
    HVC_ASSIGN_OR_RETURN(r->metrics_, MetricsEndpoint::start(config.metrics_listen, [service] {
                           return service->prometheus_metrics();
                         }));
    log::get("server")->info("metrics on http://{}/metrics (port {})", config.metrics_listen,
                             r->metrics_->port());
  }
  log::get("server")->info("listening on {} (port {}){}", config.listen, r->port_,
                           config.tls_cert_file.empty()        ? ", plain text"
                           : config.tls_client_ca_file.empty() ? ", TLS"
                                                               : ", TLS with client certificates");
  return r;
}

RunningServer::~RunningServer() { shutdown(500); }

void RunningServer::shutdown(int grace_ms) {
  if (stopped_) return;
  stopped_ = true;
  if (auto* health = server_->GetHealthCheckService(); health != nullptr) {
    health->SetServingStatus(false);  // every service, "" included, answers NOT_SERVING now
  }
  service_->begin_shutdown();
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(grace_ms));
  server_->Wait();
}

void RunningServer::wait() { server_->Wait(); }

}  // namespace hvc::server
