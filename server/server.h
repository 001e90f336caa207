// A running hvcast server: the service on a gRPC server with health checking, reflection,
// keepalive and explicit message-size limits. Used by hvcast-server and by the end-to-end tests
// (which listen on a port the OS picks).
#pragma once

#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server.h>

#include <memory>

#include "server/metrics_endpoint.h"
#include "server/reflection_v1.h"
#include "server/service.h"

namespace hvc::server {

// The credentials the config asks for: plain text, or TLS from its PEM files (an unreadable or
// missing file is an error naming it).
StatusOr<std::shared_ptr<grpc::ServerCredentials>> server_credentials(const ServerConfig& config);

class RunningServer {
 public:
  // Starts listening; config.listen "HOST:0" picks a free port (see port()).
  // On the devices of `devices` (which must outlive the server).
  static StatusOr<std::unique_ptr<RunningServer>> start(const ServerConfig& config,
                                                        DevicePool& devices);
  // On one backend.
  static StatusOr<std::unique_ptr<RunningServer>> start(const ServerConfig& config,
                                                        Backend& backend);
  ~RunningServer();
  int port() const { return port_; }
  // Where /metrics is served (ServerConfig::metrics_listen), or 0 where it is not.
  int metrics_port() const { return metrics_ ? metrics_->port() : 0; }
  HvcastServiceImpl& service() { return *service_; }
  // Ends streams with UNAVAILABLE, then stops the gRPC server (waiting up to `grace_ms`).
  void shutdown(int grace_ms = 2000);
  void wait();

 private:
  static StatusOr<std::unique_ptr<RunningServer>> start_on(const ServerConfig& config,
                                                           DevicePool& devices,
                                                           std::unique_ptr<DevicePool> owned);
  std::unique_ptr<DevicePool> one_device_;  // the one-backend form's pool
  std::unique_ptr<HvcastServiceImpl> service_;
  std::unique_ptr<ReflectionV1> reflection_v1_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<MetricsEndpoint> metrics_;
  int port_ = 0;
  bool stopped_ = false;
};

}  // namespace hvc::server
