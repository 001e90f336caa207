// The upload calls (CheckUploads, Upload) and MakeScene: a client's files into a scene.
#include <google/protobuf/util/json_util.h>

#include <chrono>

#include "core/scene/made_scene.h"
#include "core/series/series_from_files.h"
#include "core/util/log.h"
#include "server/grpc_status.h"
#include "server/service.h"

namespace hvc::server {

namespace api = hvcast::v1;

namespace {

grpc::ServerUnaryReactor* finish_unary(grpc::CallbackServerContext* ctx, const grpc::Status& s) {
  auto* r = ctx->DefaultReactor();
  r->Finish(s);
  return r;
}

void fill(const UploadState& s, api::UploadedFile* out) {
  out->set_sha256(s.sha256);
  out->set_size(static_cast<std::int64_t>(s.size));
  out->set_received(static_cast<std::int64_t>(s.received));
  out->set_complete(s.complete);
  out->set_name(s.name);
}

// One Upload stream: each chunk is stored as it comes; the first refused chunk ends the stream
// with its status, and what earlier chunks brought stays.
class UploadReactor : public grpc::ServerReadReactor<api::UploadChunk> {
 public:
  UploadReactor(UploadStore& store, std::string identity, api::UploadResult* result)
      : store_(store), identity_(std::move(identity)), result_(result) {
    StartRead(&chunk_);
  }

  void OnReadDone(bool ok) override {
    if (!ok) {  // the client's side is done: every file's state goes back
      Finish(grpc::Status::OK);
      return;
    }
    auto state =
        store_.receive(identity_, chunk_.sha256(),
                       static_cast<std::uint64_t>(std::max<std::int64_t>(0, chunk_.size())),
                       static_cast<std::uint64_t>(std::max<std::int64_t>(0, chunk_.offset())),
                       chunk_.data(), chunk_.name());
    if (!state.ok()) {
      Finish(to_grpc(state.status()));
      return;
    }
    if (result_->files_size() == 0 ||
        result_->files(result_->files_size() - 1).sha256() != state->sha256) {
      result_->add_files();
    }
    fill(*state, result_->mutable_files(result_->files_size() - 1));
    StartRead(&chunk_);
  }

  void OnDone() override { delete this; }

 private:
  UploadStore& store_;
  std::string identity_;
  api::UploadResult* result_;
  api::UploadChunk chunk_;
};

std::string_view metadata(grpc::CallbackServerContext* ctx, const char* key) {
  const auto& md = ctx->client_metadata();
  const auto it = md.find(key);
  return it == md.end() ? std::string_view()
                        : std::string_view(it->second.data(), it->second.size());
}

}  // namespace

StatusOr<std::string> HvcastServiceImpl::upload_identity(grpc::CallbackServerContext* ctx) const {
  HVC_ASSIGN_OR_RETURN(const Creator creator,
                       creator_of(ctx->peer(), metadata(ctx, "hvcast-on-behalf-of")));
  const std::string who = config_.api_token.empty() ? "host " + creator.host : "the API token";
  const std::string_view browser = metadata(ctx, "hvcast-on-behalf-of");
  return browser.empty() ? who : who + " for " + std::string(browser);
}

FieldSeries::CubeLoader HvcastServiceImpl::cube_loader(const std::string& identity) {
  return [this, identity](const std::string& ref) -> StatusOr<CubeFile> {
    std::shared_ptr<const std::string> bytes;
    if (ref.rfind("sha256:", 0) == 0) {
      HVC_ASSIGN_OR_RETURN(bytes, uploads_->get(identity, ref.substr(7)));
    } else {
      HVC_ASSIGN_OR_RETURN(bytes, scenes_.read_folder_file(ref));
    }
    HVC_ASSIGN_OR_RETURN(std::string text, inflate_if_gzip(*bytes, ref));
    return read_cube_text(std::move(text), ref);
  };
}

grpc::ServerUnaryReactor* HvcastServiceImpl::CheckUploads(grpc::CallbackServerContext* ctx,
                                                          const api::CheckUploadsRequest* request,
                                                          api::CheckUploadsResponse* response) {
  if (auto s = authorize(ctx); !s.ok()) return finish_unary(ctx, s);
  auto identity = upload_identity(ctx);
  if (!identity.ok()) return finish_unary(ctx, to_grpc(identity.status()));
  std::vector<std::string> digests(request->sha256().begin(), request->sha256().end());
  for (std::size_t i = 0; i < digests.size(); ++i) {
    if (!is_sha256_hex(digests[i])) {
      return finish_unary(ctx, to_grpc(invalid_argument("sha256[" + std::to_string(i) +
                                                        "]: 64 lowercase hex digits, not " +
                                                        quote_input(digests[i]))));
    }
  }
  for (const UploadState& s : uploads_->check(*identity, digests)) fill(s, response->add_files());
  return finish_unary(ctx, grpc::Status::OK);
}

grpc::ServerReadReactor<api::UploadChunk>* HvcastServiceImpl::Upload(
    grpc::CallbackServerContext* ctx, api::UploadResult* response) {
  // A reactor that refuses at once, for a call that may not upload.
  class Refused : public grpc::ServerReadReactor<api::UploadChunk> {
   public:
    explicit Refused(const grpc::Status& s) { Finish(s); }
    void OnDone() override { delete this; }
  };
  if (auto s = authorize(ctx); !s.ok()) return new Refused(s);
  auto identity = upload_identity(ctx);
  if (!identity.ok()) return new Refused(to_grpc(identity.status()));
  return new UploadReactor(*uploads_, *identity, response);
}

grpc::ServerUnaryReactor* HvcastServiceImpl::MakeScene(grpc::CallbackServerContext* ctx,
                                                       const api::MakeSceneRequest* request,
                                                       api::MadeScene* response) {
  if (auto s = authorize(ctx); !s.ok()) return finish_unary(ctx, s);
  auto identity = upload_identity(ctx);
  if (!identity.ok()) return finish_unary(ctx, to_grpc(identity.status()));
  // The work (seconds for large cubes) runs off the reactor's thread.
  auto* reactor = ctx->DefaultReactor();
  const bool queued = slow_calls_.submit(
      [this, reactor, request, response, identity = *identity, owner = client_host(ctx->peer())] {
        reactor->Finish(to_grpc(make_scene(*request, identity, owner, response)));
      });
  if (!queued) {
    reactor->Finish(to_grpc(resource_exhausted(
        "MakeScene: the server is busy making other scenes; try again in a moment")));
  }
  return reactor;
}

Status HvcastServiceImpl::make_scene(const api::MakeSceneRequest& request,
                                     const std::string& identity, const std::string& owner,
                                     api::MadeScene* response) {
  if (request.name().empty()) return invalid_argument("MakeScene: name the scene");
  if (request.files_size() == 0) {
    return invalid_argument("MakeScene: no files (upload density and ESP cubes first)");
  }
  std::vector<InputFile> files;
  std::vector<std::string> uploads;
  for (int i = 0; i < request.files_size(); ++i) {
    const auto& f = request.files(i);
    InputFile in;
    const std::string field = "files[" + std::to_string(i) + "]";
    if (f.source_case() == api::SceneFile::kSha256) {
      auto bytes = uploads_->get(identity, f.sha256());
      if (!bytes.ok())
        return bytes.status().with_context(field + (f.name().empty() ? "" : " (" + f.name() + ")"));
      in.bytes = *bytes;
      in.ref = "sha256:" + f.sha256();
      in.name = f.name().empty() ? f.sha256().substr(0, 12) : f.name();
      uploads.push_back(f.sha256());
    } else if (f.source_case() == api::SceneFile::kServerFile) {
      auto bytes = scenes_.read_folder_file(f.server_file());
      if (!bytes.ok()) return bytes.status().with_context(field);
      in.bytes = *bytes;
      in.ref = f.server_file();
      in.name = f.name().empty() ? f.server_file() : f.name();
    } else {
      return invalid_argument(field + ": give sha256 or server_file");
    }
    files.push_back(std::move(in));
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  HVC_ASSIGN_OR_RETURN(MadeSeries series_files, make_series_from_files(files));
  const auto t_read = Clock::now();
  auto series = FieldSeries::create(std::move(series_files.frames), series_files.options);
  if (!series.ok()) return series.status().with_context("MakeScene");
  const auto t_series = Clock::now();
  auto shared = std::make_shared<const FieldSeries>(std::move(series).value());
  MadeSceneSpec spec = make_default_scene(request.name(), series_files, *shared);
  HVC_ASSIGN_OR_RETURN(Scene scene, compile_scene(spec.spec, shared));
  const auto ms = [](auto a, auto b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  log::get("scenes")->info(
      "MakeScene '{}': files read, classified and paired in {:.0f} ms, the series aligned and "
      "resampled in {:.0f} ms, the scene made in {:.0f} ms",
      request.name(), ms(t0, t_read), ms(t_read, t_series), ms(t_series, Clock::now()));
  HVC_ASSIGN_OR_RETURN(auto served, scenes_.add_client_scene(std::move(scene), request.replace(),
                                                             owner, std::move(uploads)));
  describe_scene(*served, response->mutable_description());
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  options.add_whitespace = true;
  if (!google::protobuf::util::MessageToJsonString(spec.spec, response->mutable_scene_json(),
                                                   options)
           .ok()) {
    return internal_error("MakeScene: the scene would not print as JSON");
  }
  for (auto& g : series_files.guesses) response->add_guesses(std::move(g));
  for (auto& g : spec.guesses) response->add_guesses(std::move(g));
  log::get("scenes")->info("made scene '{}' from {} files for {}", request.name(),
                           request.files_size(), identity);
  return ok_status();
}

}  // namespace hvc::server
