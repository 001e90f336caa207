// Reads a text file line by line, gzip-compressed or plain (detected by content, not by
// name), tracking line numbers for error messages.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

#include "core/util/status.h"

namespace hvc {

class TextSource {
 public:
  static StatusOr<std::unique_ptr<TextSource>> open_file(const std::string& path);
  static std::unique_ptr<TextSource> from_string(std::string text, std::string name);
  ~TextSource();
  TextSource(const TextSource&) = delete;
  TextSource& operator=(const TextSource&) = delete;

  // Next line without its terminator ("\n" or "\r\n"); false at end of input.
  // On a read error, returns false and sets status().
  bool next_line(std::string_view& line);
  int line_number() const { return line_number_; }
  const std::string& name() const { return name_; }
  const Status& status() const { return status_; }

 private:
  TextSource() = default;
  bool fill();

  std::string name_;
  void* gz_ = nullptr;  // gzFile, kept opaque so zlib stays out of this header
  std::string buffer_;
  std::size_t pos_ = 0;
  bool eof_ = false;
  int line_number_ = 0;
  Status status_;
};

}  // namespace hvc
