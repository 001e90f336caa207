// POST /api/uploads/chunk: one chunk of a browser's file through to the server's Upload call.
// The gateway holds one chunk (at most 1 MiB) per request and never a whole file; the server
// keeps the chunks of a file between calls (a resume is a chunk at the offset it says).
#include <google/protobuf/util/json_util.h>

#include <boost/asio/post.hpp>
#include <boost/beast/http.hpp>
#include <map>

#include "client/web/http_session.h"
#include "client/web/url_path.h"
#include "client/web/wire.h"
#include "core/util/json_writer.h"
#include "core/util/numbers.h"

namespace hvc::web {

namespace asio = boost::asio;
namespace http = boost::beast::http;
namespace v1 = hvcast::v1;

namespace {

// The query's parameters, each value percent-decoded; errors name the parameter.
StatusOr<std::map<std::string, std::string>> query_parameters(std::string_view target) {
  std::map<std::string, std::string> out;
  const auto q = target.find('?');
  if (q == std::string_view::npos) return out;
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view pair = rest.substr(0, amp);
    rest = amp == std::string_view::npos ? std::string_view() : rest.substr(amp + 1);
    const auto eq = pair.find('=');
    const std::string key(pair.substr(0, eq));
    auto value = decode_path_segment(eq == std::string_view::npos ? "" : pair.substr(eq + 1));
    if (!value.ok()) return value.status().with_context("query parameter " + key);
    out[key] = *value;
  }
  return out;
}

bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return false;
    for (int k = 1; k < n; ++k) {
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return false;
    }
    i += n;
  }
  return true;
}

// The gRPC code of the gateway's own refusals.
int grpc_code_for(StatusCode code) {
  switch (code) {
    case StatusCode::kResourceExhausted:
      return 8;
    case StatusCode::kNotFound:
      return 5;
    default:
      return 3;
  }
}

// The chunk a request carries, checked before anything is sent.
StatusOr<v1::UploadChunk> chunk_of(const HttpRequest& request, std::uint64_t max_file_bytes) {
  const std::string target(request.target());
  HVC_ASSIGN_OR_RETURN(auto params, query_parameters(target));
  v1::UploadChunk chunk;
  chunk.set_sha256(params["sha256"]);
  chunk.set_name(params["name"]);
  if (chunk.name().size() > 255 || !valid_utf8(chunk.name())) {
    return invalid_argument("name: at most 255 bytes of UTF-8");
  }
  const auto size = parse_integer(params["size"]);
  const auto offset = parse_integer(params["offset"]);
  if (!size || *size < 1) return invalid_argument("size: the file's size in bytes (1 or more)");
  if (static_cast<std::uint64_t>(*size) > max_file_bytes) {
    return resource_exhausted("size: " + std::to_string(*size) + " bytes, over this gateway's " +
                              std::to_string(max_file_bytes >> 20) +
                              " MiB a file (hvcast-web --max-upload-mb)");
  }
  if (!offset || *offset < 0 || *offset >= *size) {
    return invalid_argument("offset: where the chunk starts in the file, in [0, size)");
  }
  if (request.body().empty()) return invalid_argument("the chunk's body is empty");
  chunk.set_size(*size);
  chunk.set_offset(*offset);
  chunk.set_data(request.body());
  return chunk;
}

// The Upload call carrying one chunk, on gRPC's callback API.
class UploadChunkCall : public grpc::ClientWriteReactor<v1::UploadChunk>, public CancellableCall {
 public:
  v1::UploadChunk chunk;
  v1::UploadResult result;
  std::function<void(const grpc::Status&, const v1::UploadResult&)> done;
  std::shared_ptr<UploadChunkCall> self;  // until OnDone

  void OnDone(const grpc::Status& s) override {
    auto keep = std::move(self);  // this lives until the end of this function
    done(s, result);
  }
};

}  // namespace

void HttpSession::upload_chunk(const HttpRequest& request) {
  auto chunk = chunk_of(request, gateway_->config.max_upload_bytes);
  if (!chunk.ok()) {
    const int code = grpc_code_for(chunk.status().code());
    send(error_response(http_status_for(code), code, request, chunk.status().message()));
    return;
  }
  auto call = std::make_shared<UploadChunkCall>();
  call->chunk = std::move(chunk).value();
  GatewayContext& gateway = *gateway_;
  if (!gateway.calls.begin(call)) {
    send(error_response(503, 14, request, "the gateway is stopping"));
    return;
  }
  gateway.channel.prepare(call->context, 60);
  if (!peer_address_.empty()) call->context.AddMetadata(kOnBehalfOfMetadata, peer_address_);
  HttpRequest reply_to;
  reply_to.version(request.version());
  reply_to.keep_alive(request.keep_alive());
  // As a unary call's callback (HttpSession::unary): the reply goes to the connection's strand,
  // and the call lets go of everything before it ends.
  call->done = [self = shared_from_this(), reply_to, &gateway, raw = call.get()](
                   const grpc::Status& s, const v1::UploadResult& result) mutable {
    HttpResponse res =
        s.ok() && result.files_size() > 0
            ? json_response(reply_to, to_json(result.files(0)))
            : error_response(http_status_for(int(s.error_code())), int(s.error_code()), reply_to,
                             s.ok() ? "the server stored nothing of the chunk" : s.error_message());
    const auto executor = self->stream_.get_executor();
    asio::post(executor, [self = std::move(self), res = std::move(res)]() mutable {
      self->send(std::move(res));
    });
    gateway.calls.end(raw);
  };
  call->self = call;
  gateway.stub->async()->Upload(&call->context, &call->result, call.get());
  call->StartWriteLast(&call->chunk, grpc::WriteOptions());
  call->StartCall();
}

}  // namespace hvc::web
