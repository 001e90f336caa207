#include "server/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/server_builder.h>

#include <chrono>

#include "core/util/log.h"

namespace hvc::server {

StatusOr<std::unique_ptr<RunningServer>> RunningServer::start(const ServerConfig& config,
                                                              Backend& backend) {
  auto r = std::unique_ptr<RunningServer>(new RunningServer());
  r->service_ = std::make_unique<HvcastServiceImpl>(config, backend);
  HVC_RETURN_IF_ERROR(r->service_->start());
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(config.listen, grpc::InsecureServerCredentials(), &r->port_);
  builder.RegisterService(r->service_.get());
  // Frames above gRPC's 4 MiB default need explicit limits.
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
  log::get("server")->info("listening on {} (port {})", config.listen, r->port_);
  return r;
}

RunningServer::~RunningServer() { shutdown(500); }

void RunningServer::shutdown(int grace_ms) {
  if (stopped_) return;
  stopped_ = true;
  service_->begin_shutdown();
  server_->Shutdown(std::chrono::system_clock::now() + std::chrono::milliseconds(grace_ms));
  server_->Wait();
}

void RunningServer::wait() { server_->Wait(); }

}  // namespace hvc::server
