// What the gateway checks of what a browser sends before anything of it reaches the server: the
// Host a request names (DNS rebinding), the Origin of a page that opens a tab or changes state
// (cross-site use of the gateway's API token), and each tab update (values bound for gRPC
// metadata, and a tab's cost). Pure functions, so the fuzzer and the tests call them directly.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/util/status.h"
#include "hvcast/v1/service.pb.h"

namespace hvc::web {

// The name part of a Host header ("name:port", "[v6]:port", "name"), lower-cased; empty when it
// is malformed.
std::string host_name_of(std::string_view host_header);

// Whether a request naming `host_header` is for this gateway. An IP literal or localhost always
// is (DNS rebinding needs a name an attacker's DNS server answers for); any other name only
// when listed in `allowed_names` (hvcast-web --allow-host). No Host header: a non-browser
// client, allowed.
bool host_allowed(std::string_view host_header, const std::vector<std::string>& allowed_names);

// Whether a page from `origin` may open a tab or call a state-changing API on a gateway reached as
// `host` (the Host header, already allowed): the gateway's own origin, one of `allowed`, or no
// Origin header (not a browser).
bool origin_allowed(std::string_view origin, std::string_view host,
                    const std::vector<std::string>& allowed);

// The bound on what one tab may ask the server for, so that one tab cannot stall the others.
struct TabLimits {
  long long max_pixels = 1920LL * 1080;  // width * height of one tab's frames
};

// One tab update, checked before it is forwarded: the attach's session id (sent as gRPC
// metadata: printable ASCII and a bound), the image size against `limits`, and no REFERENCE
// quality (offline frames only). Errors name the field.
Status check_tab_update(const hvcast::v1::ClientUpdate& update, const TabLimits& limits);

}  // namespace hvc::web
