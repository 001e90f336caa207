#include "server/scene_registry.h"

#include <filesystem>

#include "core/util/json_message.h"
#include "core/util/log.h"

namespace hvc::server {

namespace fs = std::filesystem;

SceneRegistry::SceneRegistry(Backend& backend, const ServerConfig& config)
    : backend_(backend), config_(config) {}

Status SceneRegistry::load_startup_scenes() {
  HVC_ASSIGN_OR_RETURN(Scene builtin, load_builtin_scene("hcn-hnc"));
  HVC_RETURN_IF_ERROR(add(std::move(builtin), true, false).status());
  if (config_.scenes_dir.empty()) return ok_status();
  std::error_code ec;
  if (!fs::is_directory(config_.scenes_dir, ec)) {
    return not_found("scene folder '" + config_.scenes_dir + "' is not a directory");
  }
  for (const auto& entry : fs::directory_iterator(config_.scenes_dir, ec)) {
    if (entry.path().extension() != ".json") continue;
    auto loaded = load_file(entry.path().filename().string(), false);
    if (!loaded.ok()) {
      log::get("scenes")->warn("skipping {}: {}", entry.path().string(),
                               loaded.status().to_string());
    }
  }
  return ok_status();
}

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::find(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = scenes_.find(name);
  if (it == scenes_.end()) {
    std::string known;
    for (const auto& [n, s] : scenes_) known += (known.empty() ? "" : ", ") + n;
    return not_found("no scene " + quote_input(name) + " (scenes: " + known + ")");
  }
  return it->second;
}

std::vector<std::shared_ptr<ServedScene>> SceneRegistry::all() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::shared_ptr<ServedScene>> out;
  for (const auto& [n, s] : scenes_) out.push_back(s);
  return out;
}

StatusOr<std::string> SceneRegistry::confined_path(const std::string& name) const {
  if (config_.scenes_dir.empty()) {
    return failed_precondition("this server has no scene folder (start it with --scenes DIR)");
  }
  const fs::path rel(name);
  if (name.empty() || rel.is_absolute()) {
    return invalid_argument("scene file " + quote_input(name) +
                            " must be a relative name in the scene folder");
  }
  for (const auto& part : rel) {
    if (part == "..")
      return invalid_argument("scene file " + quote_input(name) + " may not contain '..'");
  }
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(config_.scenes_dir, ec);
  const fs::path full = fs::weakly_canonical(root / rel, ec);
  const std::string r = root.string(), f = full.string();
  if (ec || f.compare(0, r.size(), r) != 0 || (f.size() > r.size() && f[r.size()] != '/')) {
    return invalid_argument("scene file " + quote_input(name) + " leads out of the scene folder");
  }
  return f;
}

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::load_file(const std::string& name,
                                                                bool replace) {
  HVC_ASSIGN_OR_RETURN(const std::string path, confined_path(name));
  if (!fs::is_regular_file(path))
    return not_found("no scene file " + quote_input(name) + " in the folder");
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size > config_.max_scene_bytes) {
    return invalid_argument("scene file " + quote_input(name) + " is larger than " +
                            std::to_string(config_.max_scene_bytes) + " bytes");
  }
  HVC_ASSIGN_OR_RETURN(Scene scene, load_scene_file(path));
  return add(std::move(scene), false, replace);
}

namespace {

Status check_client_series(const std::string& series) {
  if (series.rfind("builtin:", 0) == 0) return ok_status();
  const fs::path p(series);
  if (series.empty() || p.is_absolute()) {
    return invalid_argument("scene series " + quote_input(series) +
                            " must be builtin:NAME or a manifest relative to the scene folder");
  }
  for (const auto& part : p) {
    if (part == "..")
      return invalid_argument("scene series " + quote_input(series) + " may not contain '..'");
  }
  return ok_status();
}

}  // namespace

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::load_json(const std::string& json,
                                                                bool replace) {
  if (json.size() > config_.max_scene_bytes) {
    return invalid_argument("scene JSON is " + std::to_string(json.size()) +
                            " bytes, over the limit of " + std::to_string(config_.max_scene_bytes));
  }
  hvcast::v1::Scene spec;
  HVC_RETURN_IF_ERROR(parse_json_message(json, spec, "scene JSON"));
  return load_spec(spec, replace);
}

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::load_spec(const hvcast::v1::Scene& spec,
                                                                bool replace) {
  if (spec.ByteSizeLong() > config_.max_scene_bytes) {
    return invalid_argument("scene is larger than " + std::to_string(config_.max_scene_bytes) +
                            " bytes");
  }
  HVC_RETURN_IF_ERROR(check_client_series(spec.series()));
  const std::string origin =
      (config_.scenes_dir.empty() ? std::string("client") : config_.scenes_dir) + "/" +
      (spec.name().empty() ? "scene" : spec.name()) + ".json";
  if (spec.series().rfind("builtin:", 0) != 0 && config_.scenes_dir.empty()) {
    return failed_precondition("scene series " + quote_input(spec.series()) +
                               " needs a scene folder on the server; use builtin:hcn-hnc");
  }
  HVC_ASSIGN_OR_RETURN(Scene scene, load_scene_spec(spec, origin));
  return add(std::move(scene), false, replace);
}

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::add(Scene scene, bool builtin, bool replace) {
  if (scene.name.empty()) return invalid_argument("scene has no name");
  auto served = std::make_shared<ServedScene>();
  served->scene = std::make_shared<const Scene>(std::move(scene));
  served->renderer = std::make_unique<SceneRenderer>(served->scene, backend_,
                                                     config_.max_resident_bytes_per_scene);
  served->builtin = builtin;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = scenes_.find(served->scene->name);
  if (it != scenes_.end()) {
    if (it->second->builtin) {
      return failed_precondition("scene '" + served->scene->name + "' is built in");
    }
    if (!replace) {
      return failed_precondition("scene '" + served->scene->name +
                                 "' is loaded already (set replace to reload it)");
    }
  }
  // Sessions on a replaced scene keep their shared_ptr to the old one until they end.
  scenes_[served->scene->name] = served;
  log::get("scenes")->info("serving scene '{}'{}", served->scene->name,
                           builtin ? " (built in)" : "");
  return served;
}

}  // namespace hvc::server
