#include "core/util/numbers.h"

#include <cctype>
#include <charconv>
#include <cstdio>

namespace hvc {

std::optional<double> parse_real(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  char buf[64];
  if (token.empty() || token.size() + 2 > sizeof(buf)) return std::nullopt;
  std::size_t n = 0;
  bool has_exponent = false;
  for (std::size_t i = 0; i < token.size(); ++i) {
    char c = token[i];
    if (c == 'D' || c == 'd' || c == 'E' || c == 'e') {
      c = 'e';
      has_exponent = true;
    } else if ((c == '+' || c == '-') && i > 0 && !has_exponent &&
               (std::isdigit(static_cast<unsigned char>(buf[n - 1])) || buf[n - 1] == '.')) {
      buf[n++] = 'e';  // Fortran's "1.5-103"
      has_exponent = true;
    }
    buf[n++] = c;
  }
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(buf, buf + n, v, std::chars_format::general);
  if (ec != std::errc() || ptr != buf + n) return std::nullopt;
  return v;
}

std::optional<long long> parse_integer(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (token.empty() || ec != std::errc() || ptr != token.data() + token.size()) return std::nullopt;
  return v;
}

int split_tokens(std::string_view line, std::string_view* out, int max) {
  int n = 0;
  std::size_t i = 0;
  while (i < line.size() && n < max) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    out[n++] = line.substr(start, i - start);
  }
  return n;
}

std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace hvc
