// The scenes a server serves: the built-in ones and those loaded from its scene folder or sent
// by clients. Each has one SceneRenderer, so every session on a scene shares its evaluated node
// volumes (rendered once per time step, whatever the number of viewers).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/render/renderer.h"
#include "server/config.h"

namespace hvc::server {

struct ServedScene {
  std::shared_ptr<const Scene> scene;
  std::unique_ptr<SceneRenderer> renderer;
  bool builtin = false;
};

class SceneRegistry {
 public:
  SceneRegistry(Backend& backend, const ServerConfig& config);

  // The built-in scenes, then every *.json of the scene folder (a bad file is logged and
  // skipped: one broken file must not keep the server from starting).
  Status load_startup_scenes();

  StatusOr<std::shared_ptr<ServedScene>> find(const std::string& name) const;
  std::vector<std::shared_ptr<ServedScene>> all() const;

  // A file inside the scene folder: relative, no '..', no links out of it.
  StatusOr<std::shared_ptr<ServedScene>> load_file(const std::string& name, bool replace);
  // JSON text or a message from a client; a relative series manifest resolves in the scene
  // folder and must stay inside it.
  StatusOr<std::shared_ptr<ServedScene>> load_json(const std::string& json, bool replace);
  StatusOr<std::shared_ptr<ServedScene>> load_spec(const hvcast::v1::Scene& spec, bool replace);

 private:
  StatusOr<std::string> confined_path(const std::string& name) const;
  StatusOr<std::shared_ptr<ServedScene>> add(Scene scene, bool builtin, bool replace);

  Backend& backend_;
  const ServerConfig& config_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<ServedScene>> scenes_;
};

}  // namespace hvc::server
