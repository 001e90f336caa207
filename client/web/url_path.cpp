#include "client/web/url_path.h"

namespace hvc::web {
namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

StatusOr<std::string> decode_path_segment(std::string_view segment) {
  std::string out;
  out.reserve(segment.size());
  for (std::size_t i = 0; i < segment.size(); ++i) {
    const char c = segment[i];
    if (c != '%') {
      out += c;
      continue;
    }
    const std::string_view escape = segment.substr(i, 3);
    const int hi = escape.size() == 3 ? hex_digit(escape[1]) : -1;
    const int lo = escape.size() == 3 ? hex_digit(escape[2]) : -1;
    if (hi < 0 || lo < 0) {
      return invalid_argument("malformed percent-escape '" + std::string(escape) + "' in '" +
                              std::string(segment) + "' (a '%' takes two hex digits)");
    }
    const auto decoded = static_cast<unsigned char>(hi * 16 + lo);
    if (decoded < 0x20 || decoded == 0x7f || decoded == '/') {
      return invalid_argument("percent-escape '" + std::string(escape) + "' in '" +
                              std::string(segment) + "' decodes to a character a name cannot hold");
    }
    out += static_cast<char>(decoded);
    i += 2;
  }
  return out;
}

}  // namespace hvc::web
