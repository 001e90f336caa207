// Evaluates a scene's construction tree lazily: only the nodes a request needs, and only when
// their inputs changed. Node volumes are cached by (node, time, light); moving the camera
// re-evaluates nothing, a new time re-evaluates the time-dependent nodes, a new light only the
// lighting volume. Resident volumes are bounded per scene, with least-recently-used eviction.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "core/scene/scene.h"

namespace hvc {

// What a request asks the scene for.
struct EvalRequest {
  double time = 0.0;
  bool image = true;   // the optical outputs
  bool audio = false;  // the audio probes (analytic: they need no volume)
  // Overrides of the scene's effects and light for this request (a client toggling effects).
  std::optional<hvcast::v1::Effects> effects;
  std::optional<Vec3f> light_direction;
};

struct EvalCounters {
  std::uint64_t evaluations = 0;  // node volumes computed
  std::uint64_t cache_hits = 0;   // node volumes reused
  std::uint64_t evictions = 0;
  std::size_t bytes_resident = 0;
  std::map<std::string, std::uint64_t> evaluations_by_node;
};

// The outcome of one evaluation: the volumes of the planned nodes (by node index).
struct EvaluatedScene {
  std::map<int, std::shared_ptr<const NodeVolume>> volumes;
  std::vector<Atom> atoms;   // the molecule at the request's time
  std::vector<int> planned;  // node indices that had to exist
  const NodeVolume* volume(int node) const;
};

// The kernels' transfer-function parameters from a scene's TF node (defaults for zeros).
TransferFunctionParams transfer_function_params(const hvcast::v1::TransferFunction& spec);

class SceneEvaluator {
 public:
  SceneEvaluator(std::shared_ptr<const Scene> scene, Backend& backend,
                 std::size_t max_resident_bytes = std::size_t(2) << 30);

  // The nodes this request needs, inputs first. Nodes nothing asks for are not in it.
  std::vector<int> plan(const EvalRequest& request) const;
  StatusOr<EvaluatedScene> evaluate(const EvalRequest& request);

  const EvalCounters& counters() const { return counters_; }
  const Scene& scene() const { return *scene_; }
  bool time_dependent(int node) const { return time_dependent_[static_cast<std::size_t>(node)]; }

 private:
  struct Key {
    int node;
    double time;
    float light[3];
    bool bands;  // a lighting volume whose extinction includes the highlight's bands
    bool operator<(const Key& o) const;
  };
  struct Entry {
    std::shared_ptr<const NodeVolume> volume;
    std::uint64_t last_used = 0;
  };

  Key key_for(int node, const EvalRequest& request, Vec3f light) const;
  // The transfer function a lighting volume attenuates the light by, for this request's effects.
  TransferFunctionParams light_extinction_params(int lighting_node,
                                                 const EvalRequest& request) const;
  bool light_sees_bands(int lighting_node, const EvalRequest& request) const;
  StatusOr<std::shared_ptr<const NodeVolume>> compute(
      int node, const EvalRequest& request, Vec3f light,
      const std::map<int, std::shared_ptr<const NodeVolume>>& inputs,
      const std::vector<Atom>& atoms);
  std::size_t planned_bytes(const std::vector<int>& plan) const;
  void evict_for(std::size_t needed, const std::vector<Key>& keep);

  std::shared_ptr<const Scene> scene_;
  Backend& backend_;
  std::size_t max_resident_bytes_;
  std::vector<bool> time_dependent_;
  VolumeLayout layout_;  // the series grid in float
  std::map<Key, Entry> cache_;
  std::uint64_t clock_ = 0;
  EvalCounters counters_;
};

}  // namespace hvc
