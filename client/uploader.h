// A thin client's side of uploads: each file's SHA-256, the server asked what it holds already
// (CheckUploads), and only the missing bytes sent, in chunks of at most 1 MiB, from where a cut
// upload stopped. Then MakeScene over the digests. hvcast-client and the tests use it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "client/connection.h"
#include "core/util/sha256.h"
#include "core/util/status.h"
#include "hvcast/v1/service.grpc.pb.h"

namespace hvc::client {

struct LocalFile {
  std::string path;  // on the client's machine
  std::string name;  // its file name (what the server's messages call it)
  std::string bytes;
  std::string sha256;  // 64 lowercase hex digits
};

// Reads each file and its digest; errors name the path.
StatusOr<std::vector<LocalFile>> read_local_files(const std::vector<std::string>& paths);
using hvc::sha256_hex;  // core/util/sha256.h

struct UploadProgress {
  std::uint64_t sent = 0, total = 0;  // bytes this upload sends, and all it has to send
  std::uint64_t skipped = 0;          // bytes the server held already (not sent)
};

struct UploadOptions {
  std::size_t chunk_bytes = 1 << 20;
  // Called after each chunk, from the calling thread.
  std::function<void(const UploadProgress&)> progress;
  // Extra metadata on each call (a gateway's hvcast-on-behalf-of, in tests).
  std::vector<std::pair<std::string, std::string>> metadata;
};

// Uploads what the server lacks of `files`; returns the bytes sent and skipped. Errors carry the
// server's message (the file it names).
StatusOr<UploadProgress> upload_files(hvcast::v1::HvcastService::Stub& stub,
                                      const OpenChannel& channel,
                                      const std::vector<LocalFile>& files,
                                      const UploadOptions& options = {});

// MakeScene over the uploaded files (by digest, named by their file names).
StatusOr<hvcast::v1::MadeScene> make_scene(hvcast::v1::HvcastService::Stub& stub,
                                           const OpenChannel& channel, const std::string& name,
                                           const std::vector<LocalFile>& files, bool replace,
                                           const UploadOptions& options = {});

}  // namespace hvc::client
