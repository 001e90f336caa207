// The scenes a server serves: the built-in ones and those loaded from its scene folder or sent
// by clients. Each has one SceneRenderer, so every session on a scene shares its evaluated node
// volumes (rendered once per time step, whatever the number of viewers).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "core/render/renderer.h"
#include "server/config.h"
#include "server/device_pool.h"

namespace hvc::server {

struct ServedScene {
  std::shared_ptr<const Scene> scene;
  // The devices it may render on, and the bound on each renderer's resident volumes.
  DevicePool* devices = nullptr;
  std::size_t max_resident_bytes = std::size_t(1) << 30;
  // Its renderer on `device` for a session or a request placed there (SceneClaim holds it): made
  // on first claim, so the scene's node volumes live on each device that renders it. With
  // several devices, a device's copy goes when its last claim ends, unless it is the scene's only
  // one (which stays warm for the next session, as the one device's always does).
  std::shared_ptr<SceneRenderer> claim(int device);
  void unclaim(int device);
  // How many devices hold a renderer of it (tests, stats), and which (by device: where its
  // volumes are warm, for DevicePool's placement).
  int devices_rendering() const;
  std::vector<bool> devices_holding() const;
  bool builtin = false;
  // Who loaded it through LoadScene (client_host); empty for the built-in and startup scenes,
  // which are never unloaded on their own.
  std::string owner;
  // What it may hold: its series' fields plus the evaluator's cache bound.
  std::size_t charge_bytes = 0;
  // The uploads (SHA-256 digests) its inline series reads: kept while it is loaded.
  std::vector<std::string> uploads;
  std::atomic<std::int64_t> last_used_us{0};  // steady clock, updated by find()

 private:
  mutable std::mutex renderers_mutex_;
  std::vector<std::shared_ptr<SceneRenderer>> renderers_;  // by device; jobs in flight share them
  std::vector<int> claims_;                                // by device
};

// A session's or a request's claim on its scene's renderer on one device (moved, not copied).
class SceneClaim {
 public:
  SceneClaim() = default;
  SceneClaim(std::shared_ptr<ServedScene> scene, int device)
      : scene_(std::move(scene)), device_(device), renderer_(scene_->claim(device)) {}
  SceneClaim(SceneClaim&& other) noexcept = default;
  SceneClaim& operator=(SceneClaim&& other) noexcept {
    if (this != &other) {
      release();
      scene_ = std::move(other.scene_);
      device_ = other.device_;
      renderer_ = std::move(other.renderer_);
    }
    return *this;
  }
  ~SceneClaim() { release(); }
  const std::shared_ptr<SceneRenderer>& renderer() const { return renderer_; }

 private:
  void release() {
    renderer_.reset();
    if (scene_) scene_->unclaim(device_);
    scene_.reset();
  }
  std::shared_ptr<ServedScene> scene_;
  int device_ = 0;
  std::shared_ptr<SceneRenderer> renderer_;
};

// Where a session's or a request's frames render, for as long as it lives: its lease on a device
// and its claim on the scene's renderer there.
struct RenderPlacement {
  RenderPlacement() = default;
  RenderPlacement(std::shared_ptr<ServedScene> scene, DevicePool::Lease on)
      : lease(std::move(on)), claim(std::move(scene), lease.device()) {}
  const std::shared_ptr<SceneRenderer>& renderer() const { return claim.renderer(); }
  DevicePool::Lease lease;
  SceneClaim claim;
};

class SceneRegistry {
 public:
  SceneRegistry(DevicePool& devices, const ServerConfig& config);

  // The built-in scenes, then every *.json of the scene folder (a bad file is logged and
  // skipped: one broken file must not keep the server from starting).
  Status load_startup_scenes();

  StatusOr<std::shared_ptr<ServedScene>> find(const std::string& name);
  std::vector<std::shared_ptr<ServedScene>> all();

  // Client loads, each charged to `owner` (a client_host; empty for the server's own). Memory
  // is bounded across scenes (ServerConfig::max_scene_bytes_total): a load that does not fit
  // first unloads idle client scenes (no session on them), least recently used first, and is
  // refused with RESOURCE_EXHAUSTED where they do not make room; one owner holds at most
  // max_scenes_per_client scenes.
  // A file inside the scene folder: relative, no '..', no links out of it.
  StatusOr<std::shared_ptr<ServedScene>> load_file(const std::string& name, bool replace,
                                                   const std::string& owner = "");
  // JSON text or a message from a client; a relative series manifest resolves in the scene
  // folder and must stay inside it.
  StatusOr<std::shared_ptr<ServedScene>> load_json(const std::string& json, bool replace,
                                                   const std::string& owner = "",
                                                   const FieldSeries::CubeLoader& load = {});
  // A scene whose series is inline (spec.series_manifest) reads its cubes through `load`
  // ("sha256:HEX": the caller's uploads; a name: the scene folder), which is required for it.
  StatusOr<std::shared_ptr<ServedScene>> load_spec(const hvcast::v1::Scene& spec, bool replace,
                                                   const std::string& owner = "",
                                                   const FieldSeries::CubeLoader& load = {});
  // A scene already compiled (MakeScene's), charged to `owner`, reading `uploads`.
  StatusOr<std::shared_ptr<ServedScene>> add_client_scene(Scene scene, bool replace,
                                                          const std::string& owner,
                                                          std::vector<std::string> uploads);
  // A file of the scene folder (relative, no '..', no links out), for MakeScene.
  StatusOr<std::shared_ptr<const std::string>> read_folder_file(const std::string& name) const;
  // The digests the loaded scenes read (uploads never expire while one does).
  std::set<std::string> uploads_in_use();
  // Bytes held beside the scenes and charged with them against max_scene_bytes_total (the
  // uploads): a load that does not fit with them unloads idle scenes or is refused.
  void charge_also(std::function<std::size_t()> bytes) { extra_bytes_ = std::move(bytes); }
  // Stops serving a loaded scene (built-in ones are refused); sessions on it keep it until they
  // end.
  Status unload(const std::string& name);
  // Bytes charged by the scenes served now, with what charge_also() adds; and without it.
  std::size_t charged_bytes();
  std::size_t scene_bytes();

 private:
  StatusOr<std::string> confined_path(const std::string& name) const;
  StatusOr<std::shared_ptr<ServedScene>> add(Scene scene, bool builtin, bool replace,
                                             const std::string& owner,
                                             std::vector<std::string> uploads = {});
  // Drops client scenes idle past scene_idle_unload_s. Call with mutex_.
  void unload_idle_locked();
  // That, then, while `needed` more bytes do not fit, the least recently used idle client
  // scenes. Returns whether `needed` fits. Call with mutex_.
  bool make_room_locked(std::size_t needed, const std::string& replacing);
  std::size_t charged_locked() const;

  DevicePool& devices_;
  const ServerConfig& config_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<ServedScene>> scenes_;
  std::function<std::size_t()> extra_bytes_;
};

}  // namespace hvc::server
