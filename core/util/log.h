// The one logging setup (spdlog). Components take named loggers: log::get("cube").
#pragma once

#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace hvc::log {

// Sets the level ("trace".."off") and the pattern for every logger; idempotent.
void init(const std::string& level = "info");
// A named logger writing to stderr, created on first use.
std::shared_ptr<spdlog::logger> get(const std::string& name);

}  // namespace hvc::log
