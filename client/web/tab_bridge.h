// One browser tab: its WebSocket, bridged to one Interact stream of the server. Updates from the
// page (JSON ClientUpdates) go to the stream in order; events from the stream go to the page
// through a latest-frame-wins outbox. When the server ends the stream the page is told why
// ({"closed": ...}) before its socket closes; when the page goes, the stream is cancelled.
// Each tab's stream has a connection to the server of its own, so nothing one tab sends can end
// another tab's stream; each update is checked first (input_checks.h), and a tab whose waiting
// messages pass the outbox's bounds (it has stopped reading) is closed.
#pragma once

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/stream.hpp>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "client/web/gateway_context.h"
#include "client/web/tab_outbox.h"

namespace hvc::web {

class TabBridge : public std::enable_shared_from_this<TabBridge> {
 public:
  TabBridge(boost::beast::tcp_stream stream, std::shared_ptr<GatewayContext> gateway);
  ~TabBridge();

  // Completes the WebSocket handshake of this upgrade request, then opens the stream.
  void start(boost::beast::http::request<boost::beast::http::string_body> upgrade);
  // Ends the tab from any thread (the gateway is stopping).
  void cancel();

 private:
  class Call;

  void on_accept(boost::beast::error_code ec);
  void read_next();
  void on_read(boost::beast::error_code ec);
  void forward_update(const std::string& json);
  void deliver(TabMessage message);
  void write_next();
  void on_write(boost::beast::error_code ec, std::size_t bytes);
  void on_call_done(int grpc_code, const std::string& message);
  void tab_gone();
  void close_unread();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  std::shared_ptr<GatewayContext> gateway_;
  std::string peer_;
  std::string peer_address_;  // the browser's IP address, named to the server
  boost::beast::flat_buffer read_buffer_;
  TabOutbox outbox_;
  std::optional<TabMessage> writing_;
  bool closing_ = false;  // the stream ended: close once the outbox is drained
  bool gone_ = false;     // the socket is closed or failed
  bool counted_ = false;  // in stats.tabs_open

  std::mutex call_mutex_;
  // The tab's own connection to the server (GatewayContext::tab_connections), taken with its
  // stream and given back when the tab goes.
  std::optional<TabConnections::Connection> connection_;
  Call* call_ = nullptr;     // null before the tab's first update and after the stream's OnDone
  bool call_ended_ = false;  // the stream ran and ended: later updates go nowhere
};

}  // namespace hvc::web
