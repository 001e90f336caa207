#include "core/util/api_token.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace hvc {

StatusOr<std::string> resolve_api_token(const std::string& flag_value,
                                        const std::string& token_file) {
  if (!token_file.empty()) {
    std::ifstream in(token_file, std::ios::binary);
    if (!in) return not_found("--api-token-file " + token_file + ": cannot read it");
    std::string first_line;
    std::getline(in, first_line);
    first_line = first_line.substr(0, first_line.find('\r'));
    if (first_line.empty()) {
      return invalid_argument("--api-token-file " + token_file + ": no token on line 1");
    }
    return first_line;
  }
  if (const char* env = std::getenv("HVCAST_API_TOKEN"); env != nullptr && *env != '\0') {
    return std::string(env);
  }
  return flag_value;
}

}  // namespace hvc
