// hvcast-web's gateway: an HTTP and WebSocket server (Boost.Beast) that serves the browser page
// and bridges each tab to one Interact stream of the hvcast server. It is a thin client of the
// gRPC API, like hvcast-client: it renders nothing and holds no session state of its own.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "client/connection.h"
#include "client/web/input_checks.h"
#include "core/util/status.h"

namespace hvc::web {

struct GatewayConfig {
  std::string listen = "127.0.0.1:8080";  // HOST:PORT; port 0 picks a free one
  client::ServerConnection server;
  std::string web_root;  // serve the page from this folder (development); empty: the built-in page
  int threads = 0;       // 0: one per core, at least 2
  // WebSocket tabs at once; more are refused with 503. Each tab has a connection of its own to
  // the server (so that one tab's failed call ends no other's): this bounds those too.
  int max_tabs = 256;
  // Origins (scheme://host[:port]) whose pages may open tabs and create sessions, besides the
  // gateway's own: a page from anywhere else would otherwise use the gateway's API token.
  std::vector<std::string> allowed_origins;
  // Host names (besides IP addresses and localhost) that requests may name: the names the
  // gateway is served under. Any other name is refused (DNS rebinding).
  std::vector<std::string> allowed_hosts;
  TabLimits tab_limits;  // what one tab may ask for
  // The largest file a page may upload through the gateway (the server has its own bounds).
  std::uint64_t max_upload_bytes = std::uint64_t(512) << 20;
  // Messages waiting for one tab (frames replace each other; audio drops its oldest past 50):
  // notices, errors and audio together beyond either bound close the tab, which is not reading.
  std::size_t max_waiting_messages = 256;
  std::size_t max_waiting_bytes = std::size_t(8) << 20;
};

class Gateway {
 public:
  // Binds the listening socket and starts the threads.
  static StatusOr<std::unique_ptr<Gateway>> start(const GatewayConfig& config);
  ~Gateway();  // stops, closing every tab
  Gateway(const Gateway&) = delete;
  Gateway& operator=(const Gateway&) = delete;

  int port() const;
  // Blocks until stop() (from another thread or a signal handler's thread).
  void wait();
  void stop();

  struct Impl;

 private:
  explicit Gateway(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// "HOST:PORT" (HOST an IPv4 address, [IPv6] or localhost; PORT 0..65535); errors name --listen.
struct ListenAddress {
  std::string host;
  int port = 0;
};
StatusOr<ListenAddress> parse_listen_address(const std::string& text);

}  // namespace hvc::web
