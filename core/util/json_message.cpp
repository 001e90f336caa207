#include "core/util/json_message.h"

#include <google/protobuf/message.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>

namespace hvc {

std::string locate_json_error(std::string_view text, std::string_view message) {
  // protobuf's form: "<what>\n<up to 20 characters either side>\n<spaces>^". The snippet may
  // hold line breaks itself, so it lies between the first and the last break.
  const std::size_t first = message.find('\n');
  const std::size_t last = message.rfind('\n');
  if (first == std::string_view::npos || last == first) return std::string(message);
  std::string_view what = message.substr(0, first);
  if (!what.empty() && what.back() == '.') what.remove_suffix(1);
  const std::string_view snippet = message.substr(first + 1, last - first - 1);
  const std::string_view caret = message.substr(last + 1);
  const std::size_t column_in_snippet = caret.find('^');
  const std::size_t at = snippet.empty() ? std::string_view::npos : text.find(snippet);
  if (column_in_snippet == std::string_view::npos || at == std::string_view::npos ||
      text.find(snippet, at + 1) != std::string_view::npos) {
    // Not placeable: the bare message rather than a wrong place.
    return std::string(message.substr(0, first));
  }
  const std::size_t offset = std::min(at + column_in_snippet, text.size());
  const std::string_view before = text.substr(0, offset);
  const long line = 1 + std::count(before.begin(), before.end(), '\n');
  const std::size_t line_start = before.rfind('\n');
  const std::size_t column =
      offset - (line_start == std::string_view::npos ? 0 : line_start + 1) + 1;
  return std::string(what) + " at line " + std::to_string(line) + ", column " +
         std::to_string(column);
}

Status parse_json_message(std::string_view text, google::protobuf::Message& message,
                          const std::string& origin) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto parsed = google::protobuf::util::JsonStringToMessage(text, &message, options);
  if (parsed.ok()) return ok_status();
  return invalid_argument(origin + ": " + locate_json_error(text, std::string(parsed.message())));
}

}  // namespace hvc
