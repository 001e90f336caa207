// One HTTP connection to the gateway (keep-alive): the page's files, a small JSON API over the
// server's unary calls, and the upgrade of /ws to a tab.
//   GET  /, /index.html, /js/..., /style.css   the page
//   GET  /api/scenes                            ListScenes
//   GET  /api/scenes/NAME                       DescribeScene
//   POST /api/sessions                          CreateSession (body: CreateSessionRequest JSON)
//   GET  /api/stats[?reset_delays=1]            the gateway's counters (the frame delays since
//                                               the last reset; the gRPC calls in flight)
//   GET  /api/server-stats                      GetStats
//   POST /api/uploads/check                     CheckUploads (body: CheckUploadsRequest JSON)
//   POST /api/uploads/chunk?sha256=&size=&offset=&name=
//                                               one chunk of a file (the body: its bytes, at
//                                               most 1 MiB) through to Upload; the reply is the
//                                               file's UploadedFile state
//   POST /api/scenes/make                       MakeScene (body: MakeSceneRequest JSON)
//   GET  /healthz                               200 "ok"
//   GET  /ws                                    WebSocket: one tab (tab_bridge.h)
// Errors are JSON {"error": MESSAGE, "code": GRPC_CODE} with the matching HTTP status.
// Every request's Host must be this gateway's (input_checks.h: 421 otherwise), and a POST or a
// WebSocket upgrade from a browser must come from an allowed Origin (403 otherwise).
#pragma once

#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/string_body.hpp>
#include <memory>
#include <optional>

#include "client/web/gateway_context.h"

namespace hvc::web {

using HttpRequest = boost::beast::http::request<boost::beast::http::string_body>;
using HttpResponse = boost::beast::http::response<boost::beast::http::string_body>;

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket socket, std::shared_ptr<GatewayContext> gateway);
  void run();

 private:
  void read_request();
  void on_read(boost::beast::error_code ec);
  void route(HttpRequest request);
  void upgrade(HttpRequest request);
  // True when the request's Origin may do `what` here; else answers 403 and returns false.
  bool from_allowed_origin(const HttpRequest& request, const std::string& what);
  template <typename Request, typename Response, typename Start>
  void unary(const HttpRequest& http, Request request, Start start, int deadline_seconds = 0);
  // One upload chunk through to the server's Upload call (upload_chunk.cpp).
  void upload_chunk(const HttpRequest& request);
  void send(HttpResponse response);

  boost::beast::tcp_stream stream_;
  std::shared_ptr<GatewayContext> gateway_;
  std::string peer_address_;  // the browser's IP address
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
};

// The gRPC status's HTTP counterpart (NOT_FOUND 404, INVALID_ARGUMENT 400, ...).
int http_status_for(int grpc_code);
// {"error": MESSAGE, "code": GRPC_CODE} with that HTTP status; and a JSON reply.
HttpResponse error_response(int http_status, int grpc_code, const HttpRequest& request,
                            std::string_view message);
HttpResponse json_response(const HttpRequest& request, std::string json);

// The metadata key under which the gateway names the browser's address to the server, which
// counts a client's unjoined shared sessions and keeps its uploads by it (server/session.h's
// Creator, server/upload_store.h).
inline constexpr const char* kOnBehalfOfMetadata = "hvcast-on-behalf-of";

inline constexpr std::string_view kUploadChunkPath = "/api/uploads/chunk";
inline constexpr std::size_t kMaxUploadChunkBytes = 1 << 20;

}  // namespace hvc::web
