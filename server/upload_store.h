// Files clients upload (proto: Upload, CheckUploads), held in the server's memory under their
// SHA-256 digest for the identity that sent them: a client sees and uses only its own. The bytes
// of one digest are stored once however many identities send them. A partial upload stays (for
// a resume) until it completes, a newer upload of the digest restarts it, or no chunk of it came
// for the expiry time.
// Bounds: bytes and files per identity, bytes in all (with the loaded scenes' charge, the same
// bound as theirs), and an expiry for files no loaded scene uses. Thread-safe.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "core/util/sha256.h"
#include "core/util/status.h"

namespace hvc::server {

struct UploadLimits {
  std::size_t max_bytes_per_client = std::size_t(1) << 30;
  std::size_t max_bytes_total = std::size_t(4) << 30;
  int max_files_per_client = 1000;
  int expiry_s = 3600;                    // a file no loaded scene uses, unused this long, goes
  std::size_t max_chunk_bytes = 1 << 20;  // one message's data
  std::size_t max_file_bytes = std::size_t(2) << 30;
  // Uploads plus the loaded scenes' charge (ServerConfig::max_scene_bytes_total).
  std::size_t max_bytes_with_scenes = std::size_t(8) << 30;
};

struct UploadState {
  std::string sha256;
  std::uint64_t size = 0, received = 0;
  bool complete = false;
  std::string name;
};

// Whether `text` is 64 lowercase hex digits.
bool is_sha256_hex(const std::string& text);

class UploadStore {
 public:
  // `other_bytes`: what the loaded scenes hold (charged against max_bytes_total with uploads);
  // `in_use`: the digests loaded scenes use (never expired).
  UploadStore(UploadLimits limits, std::function<std::size_t()> other_bytes,
              std::function<std::set<std::string>()> in_use);

  // One chunk for `identity`: checked (digest form, size, offset, chunk length, the bounds), then
  // appended; the last chunk's digest is verified and a mismatch drops the file. Errors name the
  // file (the client's name) and what was wrong.
  StatusOr<UploadState> receive(const std::string& identity, const std::string& sha256,
                                std::uint64_t size, std::uint64_t offset, const std::string& data,
                                const std::string& name);
  // What `identity` holds of each digest (size 0, received 0 where nothing).
  std::vector<UploadState> check(const std::string& identity,
                                 const std::vector<std::string>& digests);
  // A complete file of `identity`'s, or NOT_FOUND naming the digest.
  StatusOr<std::shared_ptr<const std::string>> get(const std::string& identity,
                                                   const std::string& sha256);
  std::size_t bytes() const;  // stored, complete and partial
  // Drops expired files now (also done on every receive).
  void expire();

 private:
  struct Blob {
    std::shared_ptr<const std::string> bytes;
    std::set<std::string> owners;
  };
  struct Partial {
    std::string bytes;
    std::uint64_t size = 0;
    std::string name;
    std::chrono::steady_clock::time_point last_chunk;
  };
  struct Owned {  // one identity's view of one digest
    std::string name;
    std::chrono::steady_clock::time_point last_used;
  };
  std::size_t bytes_locked() const;
  std::size_t identity_bytes_locked(const std::string& identity) const;
  void expire_locked();

  UploadLimits limits_;
  std::function<std::size_t()> other_bytes_;
  std::function<std::set<std::string>()> in_use_;
  mutable std::mutex mutex_;
  std::map<std::string, Blob> blobs_;                               // by digest
  std::map<std::pair<std::string, std::string>, Partial> partial_;  // by identity, digest
  std::map<std::pair<std::string, std::string>, Owned> owned_;      // by identity, digest
};

}  // namespace hvc::server
