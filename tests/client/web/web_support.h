// Test support for the gateway: a real hvcast server and a real gateway in this process, and a
// Boost.Beast client standing for a browser tab (WebSocket) or a fetch (HTTP).
#pragma once

#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "client/web/gateway.h"
#include "server/server_support.h"

namespace hvc::testing {

namespace beast = boost::beast;
namespace asio = boost::asio;

inline std::unique_ptr<web::Gateway> start_gateway(const std::string& server_address,
                                                   web::GatewayConfig config = {}) {
  config.listen = "127.0.0.1:0";
  config.server.address = server_address;
  config.threads = 2;
  auto g = web::Gateway::start(config);
  EXPECT_TRUE(g.ok()) << g.status().to_string();
  return g.ok() ? std::move(g).value() : nullptr;
}

struct HttpReply {
  int status = 0;
  std::string body;
};

// `source`: the loopback address the request comes from (127.0.0.2 is another browser's).
inline HttpReply http_request(int port, beast::http::verb verb, const std::string& target,
                              const std::string& body = "",
                              const std::vector<std::pair<std::string, std::string>>& headers = {},
                              const std::string& source = "") {
  asio::io_context io;
  beast::tcp_stream stream(io);
  if (!source.empty()) {
    stream.socket().open(asio::ip::tcp::v4());
    stream.socket().bind(asio::ip::tcp::endpoint(asio::ip::make_address(source), 0));
  }
  stream.connect(asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  beast::http::request<beast::http::string_body> req{verb, target, 11};
  req.set(beast::http::field::host, "127.0.0.1:" + std::to_string(port));
  for (const auto& [name, value] : headers) req.set(name, value);
  req.body() = body;
  req.prepare_payload();
  beast::http::write(stream, req);
  beast::flat_buffer buffer;
  beast::http::response<beast::http::string_body> res;
  beast::http::read(stream, buffer, res);
  return {static_cast<int>(res.result_int()), res.body()};
}

inline HttpReply http_get(int port, const std::string& target) {
  return http_request(port, beast::http::verb::get, target);
}

// The gateway's answer to a WebSocket upgrade it refuses (a plain HTTP exchange); `host`
// replaces the Host header where given.
inline HttpReply refused_upgrade(int port, const std::string& origin = "",
                                 const std::string& host = "") {
  std::vector<std::pair<std::string, std::string>> h = {
      {"Connection", "Upgrade"},
      {"Upgrade", "websocket"},
      {"Sec-WebSocket-Version", "13"},
      {"Sec-WebSocket-Key", "dGhlIHNhbXBsZSBub25jZQ=="}};
  if (!origin.empty()) h.emplace_back("Origin", origin);
  if (!host.empty()) h.emplace_back("Host", host);
  return http_request(port, beast::http::verb::get, "/ws", "", h);
}

// One tab: a WebSocket to /ws, with reads that time out instead of hanging a test.
class TabClient {
 public:
  struct Message {
    bool binary = false;
    std::string bytes;
  };

  explicit TabClient(int port, const std::string& origin = "") : ws_(io_) {
    beast::get_lowest_layer(ws_).connect(
        asio::ip::tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
    const std::string host = "127.0.0.1:" + std::to_string(port);
    if (!origin.empty()) {
      ws_.set_option(
          beast::websocket::stream_base::decorator([origin](beast::websocket::request_type& r) {
            r.set(beast::http::field::origin, origin);
          }));
    }
    ws_.handshake(host, "/ws", handshake_error);
  }

  beast::error_code handshake_error;

  void send(const std::string& json) {
    ws_.text(true);
    ws_.write(asio::buffer(json));
  }
  void send_binary(const std::string& bytes) {
    ws_.binary(true);
    ws_.write(asio::buffer(bytes));
  }

  // The next message, or nullopt after timeout_ms or when the socket closes (closed() says).
  std::optional<Message> read(int timeout_ms = 10000) {
    beast::flat_buffer buffer;
    bool done = false;
    beast::error_code ec;
    ws_.async_read(buffer, [&](beast::error_code e, std::size_t) {
      ec = e;
      done = true;
    });
    io_.restart();
    io_.run_for(std::chrono::milliseconds(timeout_ms));
    if (!done) {
      beast::get_lowest_layer(ws_).cancel();
      io_.restart();
      io_.run();
      return std::nullopt;
    }
    if (ec) {
      closed_ = true;
      return std::nullopt;
    }
    return Message{ws_.got_binary(), beast::buffers_to_string(buffer.data())};
  }

  // Reads until a message satisfies `accept` (skipping others); nullopt on timeout or close.
  std::optional<Message> read_until(const std::function<bool(const Message&)>& accept,
                                    int timeout_ms = 15000) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          end - std::chrono::steady_clock::now());
      auto m = read(static_cast<int>(std::max<long long>(1, left.count())));
      if (!m) return std::nullopt;
      if (accept(*m)) return m;
    }
    return std::nullopt;
  }

  bool closed() const { return closed_; }

 private:
  asio::io_context io_;
  beast::websocket::stream<beast::tcp_stream> ws_;
  bool closed_ = false;
};

inline bool is_frame(const TabClient::Message& m) {
  return m.binary && !m.bytes.empty() && m.bytes[0] == 1;
}
inline bool is_text_with(const TabClient::Message& m, const std::string& key) {
  return !m.binary && m.bytes.find("\"" + key + "\"") != std::string::npos;
}

// The JSON header and the payload of a binary message.
inline std::pair<std::string, std::string> split_binary(const std::string& bytes) {
  if (bytes.size() < 5) return {};
  std::uint32_t n = 0;
  for (int i = 0; i < 4; ++i)
    n |= std::uint32_t(static_cast<unsigned char>(bytes[1 + i])) << (8 * i);
  if (5 + n > bytes.size()) return {};
  return {bytes.substr(5, n), bytes.substr(5 + n)};
}

// A private attach in the page's JSON.
inline std::string attach_json(const std::string& scene = "hcn-hnc", int w = 64, int h = 48) {
  return "{\"client_sequence\": 1, \"attach\": {\"scene\": \"" + scene +
         "\", \"camera\": {\"frame_scene\": true, \"azimuth_deg\": 20}, \"image\": {\"width\": " +
         std::to_string(w) + ", \"height\": " + std::to_string(h) + "}}}";
}

}  // namespace hvc::testing
