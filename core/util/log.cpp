#include "core/util/log.h"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <mutex>

namespace hvc::log {
namespace {
std::mutex g_mutex;  // guards logger creation only; loggers themselves are thread-safe
}

void init(const std::string& level) {
  std::lock_guard<std::mutex> lock(g_mutex);
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ [%n] %v");
}

std::shared_ptr<spdlog::logger> get(const std::string& name) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (auto existing = spdlog::get(name)) return existing;
  auto logger = spdlog::stderr_color_mt(name);
  return logger;
}

}  // namespace hvc::log
