#include "client/uploader.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace hvc::client {

namespace v1 = hvcast::v1;

StatusOr<std::vector<LocalFile>> read_local_files(const std::vector<std::string>& paths) {
  if (paths.empty()) return invalid_argument("no files given");
  std::vector<LocalFile> out;
  for (const std::string& path : paths) {
    std::ifstream in(path, std::ios::binary);
    if (!in || std::filesystem::is_directory(path)) {
      return not_found(path + ": cannot read it");
    }
    std::stringstream bytes;
    bytes << in.rdbuf();
    LocalFile f;
    f.path = path;
    f.name = std::filesystem::path(path).filename().string();
    f.bytes = bytes.str();
    if (f.bytes.empty()) return invalid_argument(path + ": the file is empty");
    f.sha256 = sha256_hex(f.bytes);
    out.push_back(std::move(f));
  }
  return out;
}

namespace {

Status from_grpc(const grpc::Status& s, const std::string& call) {
  if (s.ok()) return ok_status();
  const std::string m = call + ": " + s.error_message();
  switch (s.error_code()) {
    case grpc::StatusCode::INVALID_ARGUMENT:
      return invalid_argument(m);
    case grpc::StatusCode::NOT_FOUND:
      return not_found(m);
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return resource_exhausted(m);
    case grpc::StatusCode::FAILED_PRECONDITION:
      return failed_precondition(m);
    case grpc::StatusCode::DATA_LOSS:
      return data_loss(m);
    case grpc::StatusCode::PERMISSION_DENIED:
    case grpc::StatusCode::UNAUTHENTICATED:
      return permission_denied(m);
    case grpc::StatusCode::UNAVAILABLE:
      return unavailable(m);
    default:
      return internal_error(m);
  }
}

void prepare(grpc::ClientContext& ctx, const OpenChannel& channel, const UploadOptions& options,
             int deadline_s) {
  channel.prepare(ctx, deadline_s);
  for (const auto& [k, v] : options.metadata) ctx.AddMetadata(k, v);
}

}  // namespace

StatusOr<UploadProgress> upload_files(v1::HvcastService::Stub& stub, const OpenChannel& channel,
                                      const std::vector<LocalFile>& files,
                                      const UploadOptions& options) {
  // What the server holds already, of each distinct digest.
  v1::CheckUploadsRequest ask;
  std::map<std::string, const LocalFile*> distinct;
  for (const LocalFile& f : files) {
    if (distinct.emplace(f.sha256, &f).second) ask.add_sha256(f.sha256);
  }
  v1::CheckUploadsResponse held;
  {
    grpc::ClientContext ctx;
    prepare(ctx, channel, options, 30);
    HVC_RETURN_IF_ERROR(from_grpc(stub.CheckUploads(&ctx, ask, &held), "CheckUploads"));
  }
  UploadProgress progress;
  std::map<std::string, std::uint64_t> start;  // digest -> first byte to send
  for (const auto& h : held.files()) {
    const LocalFile& f = *distinct.at(h.sha256());
    const std::uint64_t from =
        h.complete() ? f.bytes.size()
                     : (h.size() == std::int64_t(f.bytes.size()) ? std::uint64_t(h.received()) : 0);
    start[h.sha256()] = from;
    progress.skipped += from;
    progress.total += f.bytes.size() - from;
  }
  if (progress.total == 0) return progress;
  grpc::ClientContext ctx;
  prepare(ctx, channel, options, 0);
  v1::UploadResult result;
  auto writer = stub.Upload(&ctx, &result);
  for (const auto& [digest, f] : distinct) {
    for (std::uint64_t at = start[digest]; at < f->bytes.size();) {
      const std::size_t n = std::min<std::size_t>(options.chunk_bytes, f->bytes.size() - at);
      v1::UploadChunk chunk;
      chunk.set_sha256(digest);
      chunk.set_size(static_cast<std::int64_t>(f->bytes.size()));
      chunk.set_offset(static_cast<std::int64_t>(at));
      chunk.set_name(f->name);
      chunk.set_data(f->bytes.substr(at, n));
      if (!writer->Write(chunk)) break;  // the server ended the stream: Finish says why
      at += n;
      progress.sent += n;
      if (options.progress) options.progress(progress);
    }
  }
  writer->WritesDone();
  HVC_RETURN_IF_ERROR(from_grpc(writer->Finish(), "Upload"));
  for (const auto& f : result.files()) {
    if (!f.complete()) {
      return data_loss("Upload: " + f.name() + " arrived incomplete (" +
                       std::to_string(f.received()) + " of " + std::to_string(f.size()) +
                       " bytes)");
    }
  }
  return progress;
}

StatusOr<v1::MadeScene> make_scene(v1::HvcastService::Stub& stub, const OpenChannel& channel,
                                   const std::string& name, const std::vector<LocalFile>& files,
                                   bool replace, const UploadOptions& options) {
  v1::MakeSceneRequest request;
  request.set_name(name);
  request.set_replace(replace);
  for (const LocalFile& f : files) {
    auto* file = request.add_files();
    file->set_sha256(f.sha256);
    file->set_name(f.name);
  }
  grpc::ClientContext ctx;
  prepare(ctx, channel, options, 120);
  v1::MadeScene made;
  HVC_RETURN_IF_ERROR(from_grpc(stub.MakeScene(&ctx, request, &made), "MakeScene"));
  return made;
}

}  // namespace hvc::client
