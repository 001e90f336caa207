// The API token a program presents or checks, from the one place every program looks: the first
// line of --api-token-file, else $HVCAST_API_TOKEN, else --api-token (empty: none). A flag shows
// in ps; a file or the environment does not.
#pragma once

#include <string>

#include "core/util/status.h"

namespace hvc {

StatusOr<std::string> resolve_api_token(const std::string& flag_value,
                                        const std::string& token_file);

}  // namespace hvc
