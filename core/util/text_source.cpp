#include "core/util/text_source.h"

#include <zlib.h>

#include <cerrno>
#include <cstring>

namespace hvc {

namespace {
constexpr std::size_t kChunk = 1 << 16;
}

StatusOr<std::unique_ptr<TextSource>> TextSource::open_file(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");  // zlib reads plain files transparently
  if (f == nullptr) {
    return not_found(path + ": cannot open (" + std::strerror(errno) + ")");
  }
  gzbuffer(f, 1 << 17);
  std::unique_ptr<TextSource> src(new TextSource());
  src->name_ = path;
  src->gz_ = f;
  return src;
}

std::unique_ptr<TextSource> TextSource::from_string(std::string text, std::string name) {
  std::unique_ptr<TextSource> src(new TextSource());
  src->name_ = std::move(name);
  src->buffer_ = std::move(text);
  src->eof_ = true;
  return src;
}

TextSource::~TextSource() {
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));
}

bool TextSource::fill() {
  if (eof_) return false;
  buffer_.erase(0, pos_);
  pos_ = 0;
  const std::size_t old = buffer_.size();
  buffer_.resize(old + kChunk);
  const int n = gzread(static_cast<gzFile>(gz_), buffer_.data() + old, kChunk);
  if (n < 0) {
    int err = 0;
    const char* msg = gzerror(static_cast<gzFile>(gz_), &err);
    status_ = data_loss(name_ + ": read failed after line " + std::to_string(line_number_) + " (" +
                        (msg ? msg : "unknown error") + ")");
    buffer_.resize(old);
    eof_ = true;
    return false;
  }
  buffer_.resize(old + static_cast<std::size_t>(n));
  if (n == 0) eof_ = true;
  return n > 0;
}

bool TextSource::next_line(std::string_view& line) {
  for (;;) {
    const std::size_t nl = buffer_.find('\n', pos_);
    if (nl != std::string::npos) {
      std::size_t end = nl;
      if (end > pos_ && buffer_[end - 1] == '\r') --end;
      line = std::string_view(buffer_).substr(pos_, end - pos_);
      pos_ = nl + 1;
      ++line_number_;
      return true;
    }
    if (!fill()) {
      if (!status_.ok() || pos_ >= buffer_.size()) return false;
      // Last line without a terminator.
      std::size_t end = buffer_.size();
      if (end > pos_ && buffer_[end - 1] == '\r') --end;
      line = std::string_view(buffer_).substr(pos_, end - pos_);
      pos_ = buffer_.size();
      ++line_number_;
      return true;
    }
  }
}

}  // namespace hvc
