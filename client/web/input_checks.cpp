#include "client/web/input_checks.h"

#include <boost/asio/ip/address.hpp>
#include <cctype>

#include "client/connection.h"

namespace hvc::web {

std::string host_name_of(std::string_view host) {
  std::string name;
  if (!host.empty() && host.front() == '[') {  // [v6]:port
    const auto close = host.find(']');
    if (close == std::string_view::npos) return "";
    name = std::string(host.substr(1, close - 1));
    const auto rest = host.substr(close + 1);
    if (!rest.empty() && rest.front() != ':') return "";
  } else {
    const auto colon = host.rfind(':');
    name = std::string(host.substr(0, colon));
    if (name.find(':') != std::string::npos) return "";  // a bare v6 address is not a Host
  }
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!name.empty() && name.back() == '.') name.pop_back();  // "localhost." is localhost
  return name;
}

bool host_allowed(std::string_view host_header, const std::vector<std::string>& allowed_names) {
  if (host_header.empty()) return true;
  const std::string name = host_name_of(host_header);
  if (name.empty()) return false;
  if (name == "localhost") return true;
  boost::system::error_code ec;
  boost::asio::ip::make_address(name, ec);
  if (!ec) return true;
  for (const auto& allowed : allowed_names) {
    if (host_name_of(allowed) == name) return true;
  }
  return false;
}

bool origin_allowed(std::string_view origin, std::string_view host,
                    const std::vector<std::string>& allowed) {
  if (origin.empty()) return true;
  if (origin == "http://" + std::string(host) || origin == "https://" + std::string(host)) {
    return true;
  }
  for (const auto& a : allowed) {
    if (origin == a) return true;
  }
  return false;
}

namespace {

Status check_image(const hvcast::v1::ImageOptions& image, const TabLimits& limits,
                   const std::string& field) {
  const long long pixels = static_cast<long long>(image.width()) * image.height();
  if (pixels > limits.max_pixels) {
    return resource_exhausted(field + ": " + std::to_string(image.width()) + "x" +
                              std::to_string(image.height()) + " is over this gateway's " +
                              std::to_string(limits.max_pixels) +
                              " pixels a tab (hvcast-web --max-tab-pixels)");
  }
  if (image.quality() == hvcast::v1::REFERENCE) {
    return invalid_argument(field +
                            ".quality: REFERENCE frames are for offline rendering (hvcast-client "
                            "frame), not a tab's stream");
  }
  return ok_status();
}

}  // namespace

Status check_tab_update(const hvcast::v1::ClientUpdate& update, const TabLimits& limits) {
  if (update.has_attach()) {
    const auto& attach = update.attach();
    HVC_RETURN_IF_ERROR(client::check_metadata_value("attach.session_id", attach.session_id()));
    if (attach.has_image())
      HVC_RETURN_IF_ERROR(check_image(attach.image(), limits, "attach.image"));
  }
  if (update.has_image()) HVC_RETURN_IF_ERROR(check_image(update.image(), limits, "image"));
  return ok_status();
}

}  // namespace hvc::web
