// SHA-256 as 64 lowercase hex digits: what names an upload on the client and on the server.
#pragma once

#include <string>

namespace hvc {

std::string sha256_hex(const std::string& bytes);

}  // namespace hvc
