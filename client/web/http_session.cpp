#include "client/web/http_session.h"

#include <spdlog/spdlog.h>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <chrono>

#include "client/web/input_checks.h"
#include "client/web/page_assets.h"
#include "client/web/tab_bridge.h"
#include "client/web/url_path.h"
#include "client/web/wire.h"
#include "core/util/json_message.h"
#include "core/util/json_writer.h"

namespace hvc::web {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace v1 = hvcast::v1;

namespace {

constexpr std::size_t kMaxBodyBytes = 64 * 1024;
constexpr int kUnaryDeadlineSeconds = 15;
constexpr int kMakeSceneDeadlineSeconds = 300;  // reading and resampling a user's cubes

HttpResponse response(http::status status, const HttpRequest& request, std::string content_type,
                      std::string body) {
  HttpResponse res{status, request.version()};
  res.set(http::field::server, "hvcast-web");
  res.set(http::field::content_type, content_type);
  res.set(http::field::cache_control, "no-cache");
  res.set("X-Content-Type-Options", "nosniff");
  res.keep_alive(request.keep_alive());
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

}  // namespace

HttpResponse error_response(int http_status, int grpc_code, const HttpRequest& request,
                            std::string_view message) {
  JsonWriter w;
  w.begin_object().key("error").value(message).key("code").value(grpc_code).end_object();
  return response(static_cast<http::status>(http_status), request, "application/json", w.str());
}

HttpResponse json_response(const HttpRequest& request, std::string json) {
  return response(http::status::ok, request, "application/json", std::move(json));
}

int http_status_for(int grpc_code) {
  switch (static_cast<grpc::StatusCode>(grpc_code)) {
    case grpc::StatusCode::OK:
      return 200;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::OUT_OF_RANGE:
    case grpc::StatusCode::FAILED_PRECONDITION:
      return 400;
    case grpc::StatusCode::UNAUTHENTICATED:
      return 401;
    case grpc::StatusCode::PERMISSION_DENIED:
      return 403;
    case grpc::StatusCode::NOT_FOUND:
      return 404;
    case grpc::StatusCode::ALREADY_EXISTS:
    case grpc::StatusCode::ABORTED:
      return 409;
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return 429;
    case grpc::StatusCode::UNIMPLEMENTED:
      return 501;
    case grpc::StatusCode::UNAVAILABLE:
      return 503;
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return 504;
    default:
      return 500;
  }
}

HttpSession::HttpSession(asio::ip::tcp::socket socket, std::shared_ptr<GatewayContext> gateway)
    : stream_(std::move(socket)), gateway_(std::move(gateway)) {
  beast::error_code ec;
  const auto endpoint = stream_.socket().remote_endpoint(ec);
  if (!ec) peer_address_ = endpoint.address().to_string();
}

void HttpSession::run() {
  asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read_request(); });
}

void HttpSession::read_request() {
  parser_.emplace();
  // The header first, under the largest body any request may have (an upload chunk's): Beast
  // compares a Content-Length with the limit as the header ends. Every other request's body is
  // then held to kMaxBodyBytes.
  parser_->body_limit(kMaxUploadChunkBytes + 1024);
  stream_.expires_after(std::chrono::seconds(30));
  http::async_read_header(
      stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) {
          self->on_read(ec);
          return;
        }
        const auto target = self->parser_->get().target();
        if (!std::string_view(target.data(), target.size()).starts_with(kUploadChunkPath)) {
          const auto length = self->parser_->content_length();
          if (length && *length > kMaxBodyBytes) {
            self->on_read(http::error::body_limit);
            return;
          }
          self->parser_->body_limit(kMaxBodyBytes);
        }
        http::async_read(self->stream_, self->buffer_, *self->parser_,
                         [self](beast::error_code e, std::size_t) { self->on_read(e); });
      });
}

void HttpSession::on_read(beast::error_code ec) {
  if (ec == http::error::end_of_stream) {
    stream_.socket().shutdown(asio::ip::tcp::socket::shutdown_send, ec);
    return;
  }
  if (ec) {
    if (ec != beast::error::timeout && ec != asio::error::operation_aborted &&
        ec != asio::error::connection_reset) {
      // A malformed request gets a readable answer before the connection closes.
      HttpRequest none;
      none.version(11);
      none.keep_alive(false);
      send(error_response(400, 3, none, "bad HTTP request: " + ec.message()));
    }
    return;
  }
  HttpRequest request = parser_->release();
  const auto host = request[http::field::host];
  if (!host_allowed(std::string_view(host.data(), host.size()), gateway_->config.allowed_hosts)) {
    ++gateway_->stats.requests_refused;
    // 421 Misdirected Request: a name this gateway does not serve (a DNS rebinding page's).
    send(error_response(421, 7, request,
                        "this gateway does not serve the host " +
                            quote_input(std::string_view(host.data(), host.size())) +
                            " (hvcast-web --allow-host NAME)"));
    return;
  }
  if (beast::websocket::is_upgrade(request)) {
    upgrade(std::move(request));
    return;
  }
  route(std::move(request));
}

void HttpSession::upgrade(HttpRequest request) {
  if (request.target() != "/ws") {
    send(error_response(404, 5, request, "WebSocket tabs open at /ws"));
    return;
  }
  if (!from_allowed_origin(request, "open tabs")) {
    ++gateway_->stats.tabs_refused;
    return;
  }
  if (gateway_->stats.tabs_open.load() >= gateway_->config.max_tabs) {
    ++gateway_->stats.tabs_refused;
    send(error_response(503, 8, request,
                        "the gateway has " + std::to_string(gateway_->config.max_tabs) +
                            " tabs open already (hvcast-web --max-tabs)"));
    return;
  }
  std::make_shared<TabBridge>(std::move(stream_), gateway_)->start(std::move(request));
}

bool HttpSession::from_allowed_origin(const HttpRequest& request, const std::string& what) {
  const auto origin = request[http::field::origin];
  const auto host = request[http::field::host];
  if (origin_allowed(std::string_view(origin.data(), origin.size()),
                     std::string_view(host.data(), host.size()),
                     gateway_->config.allowed_origins)) {
    return true;
  }
  ++gateway_->stats.requests_refused;
  send(error_response(403, 7, request,
                      "a page from " + quote_input(std::string_view(origin.data(), origin.size())) +
                          " may not " + what + " here (hvcast-web --allow-origin)"));
  return false;
}

template <typename Request, typename Response, typename Start>
void HttpSession::unary(const HttpRequest& http_request, Request request, Start start,
                        int deadline_seconds) {
  struct Call : CancellableCall {
    Request request;
    Response response;
    HttpRequest http;
  };
  auto call = std::make_shared<Call>();
  call->request = std::move(request);
  call->http.version(http_request.version());
  call->http.keep_alive(http_request.keep_alive());
  GatewayContext& gateway = *gateway_;
  if (!gateway.calls.begin(call)) {
    send(error_response(503, 14, call->http, "the gateway is stopping"));
    return;
  }
  gateway.channel.prepare(call->context,
                          deadline_seconds > 0 ? deadline_seconds : kUnaryDeadlineSeconds);
  if (!peer_address_.empty()) call->context.AddMetadata(kOnBehalfOfMetadata, peer_address_);
  // The callback runs on a gRPC thread. It hands the connection to the io_context and lets go
  // of everything before it ends the call: once the last call has ended, the gateway may
  // destroy the io_context, which the connection's socket lives on.
  start(&call->context, &call->request, &call->response,
        [self = shared_from_this(), call, &gateway](grpc::Status s) mutable {
          HttpResponse res =
              s.ok() ? json_response(call->http, to_json(call->response))
                     : error_response(http_status_for(int(s.error_code())), int(s.error_code()),
                                      call->http, s.error_message());
          const auto executor = self->stream_.get_executor();
          asio::post(executor, [self = std::move(self), res = std::move(res)]() mutable {
            self->send(std::move(res));
          });
          const CancellableCall* ended = call.get();
          call.reset();
          gateway.calls.end(ended);
        });
}

void HttpSession::route(HttpRequest request) {
  const std::string target(request.target());
  const std::string path = target.substr(0, target.find('?'));
  auto* stub = gateway_->stub.get();
  const bool get = request.method() == http::verb::get || request.method() == http::verb::head;
  if (path == "/api/sessions") {
    if (request.method() != http::verb::post) {
      send(error_response(405, 12, request, "POST a CreateSessionRequest to /api/sessions"));
      return;
    }
    if (!from_allowed_origin(request, "create sessions")) return;
    v1::CreateSessionRequest create;
    if (auto s = parse_json_message(request.body(), create, "CreateSessionRequest"); !s.ok()) {
      send(error_response(400, 3, request, s.message()));
      return;
    }
    unary<v1::CreateSessionRequest, v1::SessionTokens>(
        request, create, [stub](auto* ctx, auto* req, auto* res, auto done) {
          stub->async()->CreateSession(ctx, req, res, std::move(done));
        });
    return;
  }
  if (path == kUploadChunkPath || path == "/api/uploads/check" || path == "/api/scenes/make") {
    if (request.method() != http::verb::post) {
      send(error_response(405, 12, request, "POST to " + path));
      return;
    }
    if (!from_allowed_origin(request, "upload files")) return;
    if (path == kUploadChunkPath) {
      upload_chunk(request);
    } else if (path == "/api/uploads/check") {
      v1::CheckUploadsRequest check;
      if (auto s = parse_json_message(request.body(), check, "CheckUploadsRequest"); !s.ok()) {
        send(error_response(400, 3, request, s.message()));
        return;
      }
      unary<v1::CheckUploadsRequest, v1::CheckUploadsResponse>(
          request, check, [stub](auto* ctx, auto* req, auto* res, auto done) {
            stub->async()->CheckUploads(ctx, req, res, std::move(done));
          });
    } else {
      v1::MakeSceneRequest make;
      if (auto s = parse_json_message(request.body(), make, "MakeSceneRequest"); !s.ok()) {
        send(error_response(400, 3, request, s.message()));
        return;
      }
      unary<v1::MakeSceneRequest, v1::MadeScene>(
          request, make,
          [stub](auto* ctx, auto* req, auto* res, auto done) {
            stub->async()->MakeScene(ctx, req, res, std::move(done));
          },
          kMakeSceneDeadlineSeconds);
    }
    return;
  }
  if (!get) {
    send(error_response(405, 12, request,
                        std::string(request.method_string()) + " " + path + ": only GET here"));
    return;
  }
  if (path == "/healthz") {
    send(response(http::status::ok, request, "text/plain", "ok\n"));
  } else if (path == "/api/stats") {
    if (target.find("reset_delays=1") != std::string::npos) gateway_->stats.reset_frame_delays();
    gateway_->stats.server_connections = 1 + gateway_->tab_connections.made();
    send(json_response(request, gateway_->stats.json(gateway_->calls.count())));
  } else if (path == "/api/server-stats") {
    unary<v1::StatsRequest, v1::ServerStats>(
        request, {}, [stub](auto* ctx, auto* req, auto* res, auto done) {
          stub->async()->GetStats(ctx, req, res, std::move(done));
        });
  } else if (path == "/api/scenes") {
    unary<v1::ListScenesRequest, v1::ListScenesResponse>(
        request, {}, [stub](auto* ctx, auto* req, auto* res, auto done) {
          stub->async()->ListScenes(ctx, req, res, std::move(done));
        });
  } else if (path.rfind("/api/scenes/", 0) == 0) {
    auto name = decode_path_segment(path.substr(std::string("/api/scenes/").size()));
    if (!name.ok()) {
      send(error_response(400, 3, request, "scene name: " + name.status().message()));
      return;
    }
    v1::DescribeSceneRequest describe;
    describe.set_scene(*name);
    unary<v1::DescribeSceneRequest, v1::SceneDescription>(
        request, describe, [stub](auto* ctx, auto* req, auto* res, auto done) {
          stub->async()->DescribeScene(ctx, req, res, std::move(done));
        });
  } else if (auto file = find_page_file(path, gateway_->config.web_root)) {
    send(response(http::status::ok, request, file->content_type, std::move(file->bytes)));
  } else {
    send(error_response(404, 5, request, "no such page: " + path));
  }
}

void HttpSession::send(HttpResponse res) {
  const bool keep_alive = res.keep_alive();
  auto owned = std::make_shared<HttpResponse>(std::move(res));
  http::async_write(
      stream_, *owned,
      [self = shared_from_this(), owned, keep_alive](beast::error_code ec, std::size_t) {
        if (ec) return;
        if (keep_alive) {
          self->read_request();
        } else {
          self->stream_.socket().shutdown(asio::ip::tcp::socket::shutdown_send, ec);
        }
      });
}

}  // namespace hvc::web
