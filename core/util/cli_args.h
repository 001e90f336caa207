// Command-line value parsing shared by the tools: every malformed value is an error naming the
// flag and what it expected.
#pragma once

#include <array>
#include <initializer_list>
#include <string>
#include <string_view>

#include "core/util/status.h"

namespace hvc {

// A finite number.
StatusOr<double> parse_number_arg(std::string_view flag, std::string_view text);
// A whole number in [lo, hi].
StatusOr<long long> parse_integer_arg(std::string_view flag, std::string_view text, long long lo,
                                      long long hi);
// One of `choices` ("on", "off"): its place in the list. Otherwise an error listing them
// ("--flag must be on or off, not 'x'").
StatusOr<int> parse_choice_arg(std::string_view flag, std::string_view text,
                               std::initializer_list<std::string_view> choices);
// "x,y,z", finite (plain numbers: this bottom library knows no kernel types).
StatusOr<std::array<double, 3>> parse_vec3_arg(std::string_view flag, std::string_view text);
// "WxH".
struct ImageSize {
  int width = 0, height = 0;
};
StatusOr<ImageSize> parse_size_arg(std::string_view flag, std::string_view text);

// Walks argv: flags with a value ("--flag V"), and plain flags.
class ArgCursor {
 public:
  ArgCursor(int argc, char** argv, int first = 1) : argc_(argc), argv_(argv), i_(first) {}
  bool done() const { return i_ >= argc_; }
  std::string_view flag() const { return argv_[i_]; }
  // The value after the current flag; advances past both. Error if missing.
  StatusOr<std::string_view> value();
  void skip() { ++i_; }

 private:
  int argc_;
  char** argv_;
  int i_;
};

}  // namespace hvc
