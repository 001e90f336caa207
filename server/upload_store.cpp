#include "server/upload_store.h"

#include <cstdio>

namespace hvc::server {

bool is_sha256_hex(const std::string& text) {
  if (text.size() != 64) return false;
  for (char c : text) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

namespace {

std::string mib(std::size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MiB", double(bytes) / (1 << 20));
  return text;
}

}  // namespace

UploadStore::UploadStore(UploadLimits limits, std::function<std::size_t()> other_bytes,
                         std::function<std::set<std::string>()> in_use)
    : limits_(limits), other_bytes_(std::move(other_bytes)), in_use_(std::move(in_use)) {}

std::size_t UploadStore::bytes_locked() const {
  std::size_t total = 0;
  for (const auto& [_, b] : blobs_) total += b.bytes->size();
  for (const auto& [_, p] : partial_) total += p.bytes.size();
  return total;
}

std::size_t UploadStore::identity_bytes_locked(const std::string& identity) const {
  std::size_t total = 0;
  for (const auto& [key, _] : owned_) {
    if (key.first == identity) total += blobs_.at(key.second).bytes->size();
  }
  for (const auto& [key, p] : partial_) {
    if (key.first == identity) total += p.bytes.size();
  }
  return total;
}

std::size_t UploadStore::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_locked();
}

void UploadStore::expire() {
  const std::set<std::string> used = in_use_ ? in_use_() : std::set<std::string>{};
  std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const auto limit = std::chrono::seconds(limits_.expiry_s);
  for (auto it = owned_.begin(); it != owned_.end();) {
    if (!used.count(it->first.second) && now - it->second.last_used > limit) {
      auto blob = blobs_.find(it->first.second);
      blob->second.owners.erase(it->first.first);
      if (blob->second.owners.empty()) blobs_.erase(blob);
      it = owned_.erase(it);
    } else {
      ++it;
    }
  }
  // A cut upload waits for its resume as long as a file waits for its use.
  for (auto it = partial_.begin(); it != partial_.end();) {
    it = now - it->second.last_chunk > limit ? partial_.erase(it) : std::next(it);
  }
}

StatusOr<UploadState> UploadStore::receive(const std::string& identity, const std::string& sha256,
                                           std::uint64_t size, std::uint64_t offset,
                                           const std::string& data, const std::string& name) {
  const std::string file = name.empty() ? sha256.substr(0, 12) : name;
  if (!is_sha256_hex(sha256)) {
    return invalid_argument(file + ": sha256 must be 64 lowercase hex digits, not " +
                            quote_input(sha256));
  }
  if (data.size() > limits_.max_chunk_bytes) {
    return invalid_argument(file + ": a chunk of " + std::to_string(data.size()) +
                            " bytes, over the " + std::to_string(limits_.max_chunk_bytes) +
                            " one message may carry");
  }
  if (size == 0 || size > limits_.max_file_bytes) {
    return invalid_argument(file + ": size " + std::to_string(size) +
                            " bytes, where files of 1 to " +
                            std::to_string(limits_.max_file_bytes) + " bytes are taken");
  }
  if (offset == 0) expire();  // once a file, not once a chunk
  const std::size_t others = other_bytes_ ? other_bytes_() : 0;
  std::lock_guard lock(mutex_);
  const auto key = std::make_pair(identity, sha256);
  UploadState state{sha256, size, 0, false, file};
  if (auto it = owned_.find(key); it != owned_.end()) {  // already whole: nothing to store
    it->second.last_used = std::chrono::steady_clock::now();
    state.received = state.size = blobs_.at(sha256).bytes->size();
    state.complete = true;
    return state;
  }
  // Where another identity sent these bytes, this one still sends them all (it proves it has
  // them, and the digest is checked as always); the copy is not kept twice.
  auto& partial = partial_[key];
  if (offset == 0 && !partial.bytes.empty()) partial.bytes.clear();  // a fresh start
  if (partial.bytes.empty()) {
    partial.size = size;
    partial.name = file;
  }
  if (partial.size != size) {
    return invalid_argument(file + ": size " + std::to_string(size) +
                            " where its upload began as " + std::to_string(partial.size) +
                            " bytes");
  }
  if (offset != partial.bytes.size()) {
    return invalid_argument(file + ": a chunk at byte " + std::to_string(offset) + " where " +
                            std::to_string(partial.bytes.size()) +
                            " bytes have arrived (send from there: CheckUploads says)");
  }
  if (offset + data.size() > size) {
    partial_.erase(key);
    return invalid_argument(file + ": more bytes than its size of " + std::to_string(size));
  }
  int files = 0;
  for (const auto& [k, _] : owned_) files += k.first == identity;
  if (files >= limits_.max_files_per_client) {
    return resource_exhausted(file + ": you have " + std::to_string(files) +
                              " files uploaded, the most one client may hold "
                              "(--max-upload-files-per-client)");
  }
  if (identity_bytes_locked(identity) + data.size() > limits_.max_bytes_per_client) {
    partial_.erase(key);
    return resource_exhausted(file + ": your uploads would pass " +
                              mib(limits_.max_bytes_per_client) +
                              ", the most one client may hold (--max-upload-bytes-per-client)");
  }
  const std::size_t stored = bytes_locked();
  if (stored + data.size() > limits_.max_bytes_total) {
    partial_.erase(key);
    return resource_exhausted(file + ": the server's uploads would pass " +
                              mib(limits_.max_bytes_total) + " (--max-upload-bytes)");
  }
  if (stored + others + data.size() > limits_.max_bytes_with_scenes) {
    partial_.erase(key);
    return resource_exhausted(
        file + ": uploads and loaded scenes together would pass the server's " +
        mib(limits_.max_bytes_with_scenes) + " (--max-scene-bytes-total); unload a scene first");
  }
  partial.bytes += data;
  partial.last_chunk = std::chrono::steady_clock::now();
  state.received = partial.bytes.size();
  if (state.received < size) return state;
  // Whole: the digest must match, else nothing of it stays.
  std::string bytes = std::move(partial.bytes);
  partial_.erase(key);
  const std::string actual = sha256_hex(bytes);
  if (actual != sha256) {
    return data_loss(file + ": its bytes have SHA-256 " + actual + ", not the " + sha256 +
                     " it was sent as (a damaged transfer, or the wrong digest); send it again");
  }
  auto& blob = blobs_[sha256];
  if (!blob.bytes) blob.bytes = std::make_shared<const std::string>(std::move(bytes));
  blob.owners.insert(identity);
  owned_[key] = Owned{file, std::chrono::steady_clock::now()};
  state.complete = true;
  return state;
}

std::vector<UploadState> UploadStore::check(const std::string& identity,
                                            const std::vector<std::string>& digests) {
  std::lock_guard lock(mutex_);
  std::vector<UploadState> out;
  for (const std::string& d : digests) {
    UploadState s;
    s.sha256 = d;
    const auto key = std::make_pair(identity, d);
    if (auto it = owned_.find(key); it != owned_.end()) {
      s.size = s.received = blobs_.at(d).bytes->size();
      s.complete = true;
      s.name = it->second.name;
    } else if (auto p = partial_.find(key); p != partial_.end()) {
      s.size = p->second.size;
      s.received = p->second.bytes.size();
      s.name = p->second.name;
    }
    out.push_back(s);
  }
  return out;
}

StatusOr<std::shared_ptr<const std::string>> UploadStore::get(const std::string& identity,
                                                              const std::string& sha256) {
  std::lock_guard lock(mutex_);
  auto it = owned_.find({identity, sha256});
  if (it == owned_.end()) {
    return not_found("no upload of yours has SHA-256 " + quote_input(sha256) +
                     " (upload it first; uploads do not survive a server restart)");
  }
  it->second.last_used = std::chrono::steady_clock::now();
  return blobs_.at(sha256).bytes;
}

}  // namespace hvc::server
