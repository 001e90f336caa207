// The path of a request target as the gateway routes it: percent-escapes decoded (RFC 3986,
// section 2.1), so /api/scenes/hcn%2Dhnc names the scene hcn-hnc. A malformed escape, or one
// that decodes to a control character or a '/', is an error naming it: a scene name never
// holds those, and a decoded '/' would move a file lookup out of its folder.
#pragma once

#include <string>
#include <string_view>

#include "core/util/status.h"

namespace hvc::web {

// One path segment, decoded ('+' stays '+': it means a space only in form bodies).
StatusOr<std::string> decode_path_segment(std::string_view segment);

}  // namespace hvc::web
