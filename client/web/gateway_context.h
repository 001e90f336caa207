// What every connection of one gateway shares: its configuration, the channel to the server,
// the counters, the open tabs (so that stopping the gateway can end them) and the gRPC calls in
// flight (so that it waits for them). Held by shared pointer from each connection and tab.
#pragma once

#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "client/connection.h"
#include "client/web/gateway.h"
#include "client/web/gateway_stats.h"
#include "client/web/grpc_calls_in_flight.h"
#include "hvcast/v1/service.grpc.pb.h"

namespace hvc::web {

class TabBridge;

// The tabs' own connections to the server: a tab takes one for its stream and gives it back when
// it goes; a given-back connection serves the next tab. None is destroyed while the gateway runs,
// so no channel ever goes from a gRPC or I/O thread's callback (the tab's last reference can drop
// on either), and a tab's stream never shares its connection with another's.
class TabConnections {
 public:
  struct Connection {
    std::shared_ptr<grpc::Channel> channel;
    std::shared_ptr<hvcast::v1::HvcastService::Stub> stub;
  };
  Connection take(const client::OpenChannel& server) {
    std::lock_guard lock(mutex_);
    if (!idle_.empty()) {
      Connection c = std::move(idle_.back());
      idle_.pop_back();
      return c;
    }
    ++made_;
    Connection c;
    c.channel = server.own_connection();
    c.stub = hvcast::v1::HvcastService::NewStub(c.channel);
    return c;
  }
  void give_back(Connection c) {
    std::lock_guard lock(mutex_);
    idle_.push_back(std::move(c));
  }
  int made() const {
    std::lock_guard lock(mutex_);
    return made_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Connection> idle_;
  int made_ = 0;
};

struct GatewayContext {
  GatewayConfig config;
  client::OpenChannel channel;
  TabConnections tab_connections;
  std::unique_ptr<hvcast::v1::HvcastService::Stub> stub;
  GatewayStats stats;
  GrpcCallsInFlight calls;

  std::mutex tabs_mutex;
  std::unordered_map<const TabBridge*, std::weak_ptr<TabBridge>> tabs;
};

}  // namespace hvc::web
