// The browser page's files (client/web/page/), built into hvcast-web so the gateway serves them
// with nothing beside it; --web-root serves a folder instead, while the page is being worked on.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace hvc::web {

struct PageFile {
  std::string content_type;
  std::string bytes;
};

// The file at a URL path ("/" is /index.html), built in (web_root empty) or from web_root.
// nullopt when there is none, or the path leaves the root.
std::optional<PageFile> find_page_file(std::string_view url_path, const std::string& web_root);

// By extension: html, js, css, svg, png, json; else application/octet-stream.
std::string content_type_for(std::string_view path);

}  // namespace hvc::web
