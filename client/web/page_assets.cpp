#include "client/web/page_assets.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace hvc::web {

struct EmbeddedFile {
  std::string_view path;
  std::string_view bytes;
};
extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kEmbeddedFileCount;

std::string content_type_for(std::string_view path) {
  const auto ends_with = [&](std::string_view ext) {
    return path.size() >= ext.size() && path.substr(path.size() - ext.size()) == ext;
  };
  if (ends_with(".html")) return "text/html; charset=utf-8";
  if (ends_with(".js") || ends_with(".mjs")) return "text/javascript; charset=utf-8";
  if (ends_with(".css")) return "text/css; charset=utf-8";
  if (ends_with(".svg")) return "image/svg+xml";
  if (ends_with(".png")) return "image/png";
  if (ends_with(".json")) return "application/json";
  return "application/octet-stream";
}

namespace {

std::optional<PageFile> from_folder(std::string_view url_path, const std::string& web_root) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(web_root, ec);
  if (ec) return std::nullopt;
  const fs::path file = fs::weakly_canonical(root / fs::path(url_path.substr(1)), ec);
  if (ec) return std::nullopt;
  const auto [root_end, _] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
  if (root_end != root.end() || !fs::is_regular_file(file)) return std::nullopt;
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return PageFile{content_type_for(file.string()), ss.str()};
}

}  // namespace

std::optional<PageFile> find_page_file(std::string_view url_path, const std::string& web_root) {
  if (url_path == "/") url_path = "/index.html";
  if (url_path.empty() || url_path.front() != '/' ||
      url_path.find("..") != std::string_view::npos) {
    return std::nullopt;
  }
  if (!web_root.empty()) return from_folder(url_path, web_root);
  for (std::size_t i = 0; i < kEmbeddedFileCount; ++i) {
    if (kEmbeddedFiles[i].path == url_path) {
      return PageFile{content_type_for(url_path), std::string(kEmbeddedFiles[i].bytes)};
    }
  }
  return std::nullopt;
}

}  // namespace hvc::web
