#include "server/scene_registry.h"

#include <filesystem>

#include "core/image/image_io.h"
#include "core/util/json_message.h"
#include "core/util/log.h"
#include "server/frame_pipeline.h"

namespace hvc::server {

namespace fs = std::filesystem;

SceneRegistry::SceneRegistry(DevicePool& devices, const ServerConfig& config)
    : devices_(devices), config_(config) {}

std::shared_ptr<SceneRenderer> ServedScene::claim(int device) {
  std::lock_guard<std::mutex> lock(renderers_mutex_);
  if (renderers_.size() < static_cast<std::size_t>(devices->size())) {
    renderers_.resize(devices->size());
    claims_.resize(devices->size(), 0);
  }
  ++claims_[device];
  auto& r = renderers_[device];
  if (!r) r = std::make_shared<SceneRenderer>(scene, devices->backend(device), max_resident_bytes);
  return r;
}

void ServedScene::unclaim(int device) {
  std::lock_guard<std::mutex> lock(renderers_mutex_);
  if (--claims_[device] > 0) return;
  int copies = 0;
  for (const auto& r : renderers_) copies += r != nullptr;
  if (copies > 1) renderers_[device].reset();  // frames still rendering keep theirs until done
}

int ServedScene::devices_rendering() const {
  std::lock_guard<std::mutex> lock(renderers_mutex_);
  int n = 0;
  for (const auto& r : renderers_) n += r != nullptr;
  return n;
}

std::vector<bool> ServedScene::devices_holding() const {
  std::lock_guard<std::mutex> lock(renderers_mutex_);
  std::vector<bool> out;
  for (const auto& r : renderers_) out.push_back(r != nullptr);
  return out;
}

Status SceneRegistry::load_startup_scenes() {
  HVC_ASSIGN_OR_RETURN(Scene builtin, load_builtin_scene("hcn-hnc"));
  HVC_RETURN_IF_ERROR(add(std::move(builtin), true, false, "").status());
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

namespace {

// A scene's series fields and what its evaluator may cache.
std::size_t scene_charge(const Scene& scene, std::size_t cache_bound) {
  return cache_bound + scene.series->memory_bytes();
}

std::string mib(std::size_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

}  // namespace

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::find(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = scenes_.find(name);
  if (it == scenes_.end()) {
    std::string known;
    for (const auto& [n, s] : scenes_) known += (known.empty() ? "" : ", ") + n;
    return not_found("no scene " + quote_input(name) + " (scenes: " + known + ")");
  }
  it->second->last_used_us = steady_now_us();
  return it->second;
}

std::vector<std::shared_ptr<ServedScene>> SceneRegistry::all() {
  std::lock_guard<std::mutex> lock(mutex_);
  unload_idle_locked();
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

StatusOr<std::shared_ptr<const std::string>> SceneRegistry::read_folder_file(
    const std::string& name) const {
  HVC_ASSIGN_OR_RETURN(const std::string path, confined_path(name));
  if (!fs::is_regular_file(path))
    return not_found("no file " + quote_input(name) + " in the scene folder");
  HVC_ASSIGN_OR_RETURN(auto bytes, read_binary_file(path));
  return std::make_shared<const std::string>(bytes.begin(), bytes.end());
}

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::load_file(const std::string& name,
                                                                bool replace,
                                                                const std::string& owner) {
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
  return add(std::move(scene), false, replace, owner);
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

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::load_json(
    const std::string& json, bool replace, const std::string& owner,
    const FieldSeries::CubeLoader& load) {
  if (json.size() > config_.max_scene_bytes) {
    return invalid_argument("scene JSON is " + std::to_string(json.size()) +
                            " bytes, over the limit of " + std::to_string(config_.max_scene_bytes));
  }
  hvcast::v1::Scene spec;
  HVC_RETURN_IF_ERROR(parse_json_message(json, spec, "scene JSON"));
  return load_spec(spec, replace, owner, load);
}

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::load_spec(
    const hvcast::v1::Scene& spec, bool replace, const std::string& owner,
    const FieldSeries::CubeLoader& load) {
  if (spec.ByteSizeLong() > config_.max_scene_bytes) {
    return invalid_argument("scene is larger than " + std::to_string(config_.max_scene_bytes) +
                            " bytes");
  }
  if (spec.has_series_manifest()) {
    const std::string where = "scene '" + spec.name() + "': series_manifest";
    if (!spec.series().empty()) {
      return invalid_argument("scene '" + spec.name() +
                              "': give 'series' or 'series_manifest', not both");
    }
    if (!load) return failed_precondition(where + ": this call cannot read its files");
    std::vector<std::string> uploads;
    for (const auto& f : spec.series_manifest().frames()) {
      for (const std::string& ref : {f.density(), f.esp()}) {
        if (ref.rfind("sha256:", 0) == 0) uploads.push_back(ref.substr(7));
      }
    }
    HVC_ASSIGN_OR_RETURN(SeriesManifestContents contents,
                         FieldSeries::read_manifest_frames(spec.series_manifest(), where, load));
    auto series = FieldSeries::create(std::move(contents.frames), contents.options);
    if (!series.ok()) return series.status().with_context(where);
    auto scene =
        compile_scene(spec, std::make_shared<const FieldSeries>(std::move(series).value()));
    if (!scene.ok()) return scene.status().with_context("scene '" + spec.name() + "'");
    return add(std::move(scene).value(), false, replace, owner, std::move(uploads));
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
  return add(std::move(scene), false, replace, owner);
}

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::add_client_scene(
    Scene scene, bool replace, const std::string& owner, std::vector<std::string> uploads) {
  return add(std::move(scene), false, replace, owner, std::move(uploads));
}

std::set<std::string> SceneRegistry::uploads_in_use() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string> out;
  for (const auto& [_, s] : scenes_) out.insert(s->uploads.begin(), s->uploads.end());
  return out;
}

StatusOr<std::shared_ptr<ServedScene>> SceneRegistry::add(Scene scene, bool builtin, bool replace,
                                                          const std::string& owner,
                                                          std::vector<std::string> uploads) {
  if (scene.name.empty()) return invalid_argument("scene has no name");
  auto served = std::make_shared<ServedScene>();
  served->scene = std::make_shared<const Scene>(std::move(scene));
  served->devices = &devices_;
  served->max_resident_bytes = config_.max_resident_bytes_per_scene;
  served->builtin = builtin;
  served->owner = owner;
  served->uploads = std::move(uploads);
  served->charge_bytes = scene_charge(*served->scene, config_.max_resident_bytes_per_scene);
  served->last_used_us = steady_now_us();
  const std::string& name = served->scene->name;
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = scenes_.find(name);
  if (it != scenes_.end()) {
    if (it->second->builtin) return failed_precondition("scene '" + name + "' is built in");
    if (!replace) {
      return failed_precondition("scene '" + name +
                                 "' is loaded already (set replace to reload it)");
    }
  }
  if (!owner.empty()) {
    int held = 0;
    for (const auto& [n, s] : scenes_) held += s->owner == owner && n != name;
    if (held >= config_.max_scenes_per_client) {
      return resource_exhausted("LoadScene: you have " + std::to_string(held) +
                                " scenes loaded, the most one client may hold; unload one "
                                "(UnloadScene) first");
    }
  }
  if (!make_room_locked(served->charge_bytes, name)) {
    return resource_exhausted("LoadScene: scene '" + name + "' needs " + mib(served->charge_bytes) +
                              " and the server's scenes hold " + mib(charged_locked()) +
                              " of its " + mib(config_.max_scene_bytes_total) +
                              " with no idle scene left to unload");
  }
  // Sessions on a replaced scene keep their shared_ptr to the old one until they end.
  scenes_[name] = served;
  log::get("scenes")->info("serving scene '{}'{} ({})", name, builtin ? " (built in)" : "",
                           mib(served->charge_bytes));
  for (const std::string& line : served->scene->series->report()) {
    log::get("scenes")->info("scene '{}': {}", name, line);
  }
  return served;
}

std::size_t SceneRegistry::charged_locked() const {
  std::size_t total = extra_bytes_ ? extra_bytes_() : 0;
  for (const auto& [n, s] : scenes_) total += s->charge_bytes;
  return total;
}

std::size_t SceneRegistry::scene_bytes() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t total = 0;
  for (const auto& [n, s] : scenes_) total += s->charge_bytes;
  return total;
}

std::size_t SceneRegistry::charged_bytes() {
  std::lock_guard<std::mutex> lock(mutex_);
  return charged_locked();
}

namespace {
// Idle: a client scene no session or frame in flight holds (the registry's is the only
// reference).
bool idle(const std::shared_ptr<ServedScene>& s) {
  return !s->builtin && !s->owner.empty() && s.use_count() == 1;
}
}  // namespace

void SceneRegistry::unload_idle_locked() {
  const std::int64_t now = steady_now_us();
  const std::int64_t idle_limit_us = std::int64_t(config_.scene_idle_unload_s) * 1000000;
  for (auto it = scenes_.begin(); it != scenes_.end();) {
    if (idle(it->second) && now - it->second->last_used_us > idle_limit_us) {
      log::get("scenes")->info("unloaded scene '{}': unused for {} s", it->first,
                               config_.scene_idle_unload_s);
      it = scenes_.erase(it);
    } else {
      ++it;
    }
  }
}

bool SceneRegistry::make_room_locked(std::size_t needed, const std::string& replacing) {
  unload_idle_locked();
  auto fits = [&] {
    std::size_t total = needed;
    for (const auto& [n, s] : scenes_)
      if (n != replacing) total += s->charge_bytes;
    return total <= config_.max_scene_bytes_total;
  };
  while (!fits()) {
    auto oldest = scenes_.end();
    for (auto it = scenes_.begin(); it != scenes_.end(); ++it) {
      if (it->first == replacing || !idle(it->second)) continue;
      if (oldest == scenes_.end() || it->second->last_used_us < oldest->second->last_used_us)
        oldest = it;
    }
    if (oldest == scenes_.end()) return false;
    log::get("scenes")->info("unloaded idle scene '{}' to make room", oldest->first);
    scenes_.erase(oldest);
  }
  return true;
}

Status SceneRegistry::unload(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = scenes_.find(name);
  if (it == scenes_.end()) return not_found("UnloadScene: no scene " + quote_input(name));
  if (it->second->builtin) return failed_precondition("UnloadScene: '" + name + "' is built in");
  scenes_.erase(it);
  log::get("scenes")->info("unloaded scene '{}'", name);
  return ok_status();
}

}  // namespace hvc::server
