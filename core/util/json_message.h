// Protobuf messages from their JSON mapping (scenes, series manifests, scenes sent over the
// wire), with errors that say where: protobuf reports a syntax error with a snippet of the text
// and a caret, which this turns into origin:line:column.
#pragma once

#include <string>
#include <string_view>

#include "core/util/status.h"

namespace google::protobuf {
class Message;
}

namespace hvc {

// Parses text into message, refusing unknown fields. INVALID_ARGUMENT names origin, and the line
// and column of a syntax error, or the field protobuf names.
Status parse_json_message(std::string_view text, google::protobuf::Message& message,
                          const std::string& origin);

// Where protobuf's JSON error message points in text: its first line with " at line L, column
// C" where the snippet it quotes is found once in text, else its first line alone; a message
// without a snippet (a field error, which names the field) as it is. Exposed for tests.
std::string locate_json_error(std::string_view text, std::string_view protobuf_message);

}  // namespace hvc
