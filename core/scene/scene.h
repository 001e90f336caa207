// A validated HyperVolume scene: the construction tree of proto hvcast.v1.Scene with node
// references resolved to indices, checked once when the scene is committed (loaded).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/audio/probe.h"
#include "core/audio/string_voice.h"
#include "core/scene/look.h"
#include "core/series/field_series.h"
#include "core/util/status.h"
#include "hvcast/v1/scene.pb.h"
#include "kernels/math/vec3.h"

namespace hvc {

enum class NodeKind {
  kField,
  kDistanceTransform,
  kAtomSpheres,
  kBondSticks,
  kSdfOperation,
  kTransferFunction,
  kLightingVolume
};
const char* node_kind_name(NodeKind kind);
// Field and SDF nodes hold a volume; the transfer function holds parameters only.
bool node_is_sdf(NodeKind kind);

struct SceneTreeNode {
  std::string id;
  NodeKind kind;
  std::vector<int> inputs;     // node indices
  hvcast::v1::SceneNode spec;  // the node's parameters as loaded
};

struct Scene {
  std::string name;
  hvcast::v1::Scene spec;
  std::shared_ptr<const FieldSeries> series;
  std::vector<SceneTreeNode> nodes;  // topological order: inputs before the nodes that read them
  int geometry = -1, transfer_function = -1, overlay = -1, lighting = -1;  // outputs
  std::vector<ProbeTarget> probes;  // resolved against the series' molecule
  SoundParams sound;
  SceneLook look;
  double atom_radius_scale = 0.5;  // of the atom-spheres node (probes are cast against them)
  TimeInterpolation time_interpolation = TimeInterpolation::kMotionCompensated;

  int find(const std::string& id) const;
  // The probe with this id, or nullptr.
  const ProbeTarget* find_probe(const std::string& id) const;
  Vec3f light_direction() const;
};

// Validates a scene message: unique ids, references that exist and have the right kind, no
// cycles, parameters in range, outputs that the effects need. `series` is the loaded series the
// scene refers to. Errors name the node and the field.
StatusOr<Scene> compile_scene(const hvcast::v1::Scene& spec,
                              std::shared_ptr<const FieldSeries> series);

// Reads a scene file (JSON through protobuf's JSON mapping; unknown fields are errors) and the
// series it names ("builtin:hcn-hnc", or a manifest path relative to the scene file).
StatusOr<Scene> load_scene_file(const std::string& path);
// A scene from JSON text or a message; `origin_path` names it in errors and its folder resolves a
// relative series manifest.
StatusOr<Scene> parse_scene_json(const std::string& text, const std::string& origin_path);
StatusOr<Scene> load_scene_spec(const hvcast::v1::Scene& spec, const std::string& origin_path);
// "hcn-hnc": the built-in scene (data/scenes/hcn-hnc.json).
StatusOr<Scene> load_builtin_scene(const std::string& name);
// NAME of a built-in scene, or a path to a scene file.
StatusOr<Scene> load_scene(const std::string& name_or_path);

}  // namespace hvc
