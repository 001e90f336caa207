#include "core/scene/scene.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>

#include "core/data/builtin.h"
#include "core/util/json_message.h"

namespace hvc {

const char* node_kind_name(NodeKind kind) {
  switch (kind) {
    case NodeKind::kField:
      return "field";
    case NodeKind::kDistanceTransform:
      return "distance_transform";
    case NodeKind::kAtomSpheres:
      return "atom_spheres";
    case NodeKind::kBondSticks:
      return "bond_sticks";
    case NodeKind::kSdfOperation:
      return "sdf_operation";
    case NodeKind::kTransferFunction:
      return "transfer_function";
    case NodeKind::kLightingVolume:
      return "lighting_volume";
  }
  return "?";
}

bool node_is_sdf(NodeKind kind) {
  return kind == NodeKind::kDistanceTransform || kind == NodeKind::kAtomSpheres ||
         kind == NodeKind::kBondSticks || kind == NodeKind::kSdfOperation;
}

int Scene::find(const std::string& id) const {
  for (int i = 0; i < static_cast<int>(nodes.size()); ++i) {
    if (nodes[static_cast<std::size_t>(i)].id == id) return i;
  }
  return -1;
}

const ProbeTarget* Scene::find_probe(const std::string& id) const {
  for (const ProbeTarget& p : probes)
    if (p.id == id) return &p;
  return nullptr;
}

Vec3f Scene::light_direction() const {
  const auto& d = spec.light().direction();
  return {static_cast<float>(d.Get(0)), static_cast<float>(d.Get(1)), static_cast<float>(d.Get(2))};
}

namespace {

using hvcast::v1::SceneNode;
using Spec = hvcast::v1::Scene;

Status node_error(const std::string& id, const std::string& field, const std::string& what) {
  return invalid_argument("node " + quote_input(id) + ": " + field + ": " + what);
}

bool valid_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') return false;
  }
  return true;
}

bool in_range(double v, double lo, double hi, bool lo_open = true) {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
}

Status check_vector3(const google::protobuf::RepeatedField<double>& v, const std::string& where,
                     bool nonzero) {
  if (v.size() != 3)
    return invalid_argument(where + ": needs 3 numbers, has " + std::to_string(v.size()));
  double n2 = 0;
  for (double x : v) {
    if (!std::isfinite(x)) return invalid_argument(where + ": numbers must be finite");
    n2 += x * x;
  }
  if (nonzero && !(n2 > 0)) return invalid_argument(where + ": must not be the zero vector");
  return ok_status();
}

struct RawNode {
  NodeKind kind = NodeKind::kField;
  std::vector<std::pair<std::string, std::string>> refs;  // (field name, referenced id)
};

StatusOr<RawNode> classify(const SceneNode& n) {
  RawNode r;
  switch (n.kind_case()) {
    case SceneNode::kField:
      r.kind = NodeKind::kField;
      if (n.field().quantity() == hvcast::v1::FieldLeaf::QUANTITY_UNSPECIFIED) {
        return node_error(n.id(), "field.quantity", "must be DENSITY or ESP");
      }
      break;
    case SceneNode::kDistanceTransform: {
      r.kind = NodeKind::kDistanceTransform;
      r.refs = {{"distance_transform.input", n.distance_transform().input()}};
      const double iso = n.distance_transform().isovalue();
      if (!std::isfinite(iso))
        return node_error(n.id(), "distance_transform.isovalue", "must be finite");
      break;
    }
    case SceneNode::kAtomSpheres: {
      r.kind = NodeKind::kAtomSpheres;
      const double s = n.atom_spheres().radius_scale();
      if (s != 0.0 && !in_range(s, 0.0, 5.0)) {
        return node_error(n.id(), "atom_spheres.radius_scale",
                          "must be in (0, 5], is " + std::to_string(s));
      }
      break;
    }
    case SceneNode::kBondSticks: {
      r.kind = NodeKind::kBondSticks;
      const double rad = n.bond_sticks().radius_bohr();
      if (rad != 0.0 && !in_range(rad, 0.0, 2.0)) {
        return node_error(n.id(), "bond_sticks.radius_bohr",
                          "must be in (0, 2], is " + std::to_string(rad));
      }
      break;
    }
    case SceneNode::kSdfOperation: {
      r.kind = NodeKind::kSdfOperation;
      const auto& op = n.sdf_operation();
      if (op.op() == hvcast::v1::SdfOperation::OP_UNSPECIFIED) {
        return node_error(n.id(), "sdf_operation.op",
                          "must be UNION, INTERSECTION, DIFFERENCE or SMOOTH_UNION");
      }
      if (op.inputs_size() < 2)
        return node_error(n.id(), "sdf_operation.inputs", "needs at least two SDF nodes");
      for (const auto& in : op.inputs()) r.refs.push_back({"sdf_operation.inputs", in});
      if (op.op() == hvcast::v1::SdfOperation::SMOOTH_UNION &&
          !in_range(op.smoothness_bohr(), 0.0, 10.0)) {
        return node_error(n.id(), "sdf_operation.smoothness_bohr",
                          "must be in (0, 10] for SMOOTH_UNION");
      }
      break;
    }
    case SceneNode::kTransferFunction: {
      r.kind = NodeKind::kTransferFunction;
      const auto& tf = n.transfer_function();
      r.refs = {{"transfer_function.shape", tf.shape()}, {"transfer_function.colour", tf.colour()}};
      if (!(std::isfinite(tf.colour_min()) && std::isfinite(tf.colour_max()) &&
            tf.colour_min() < tf.colour_max())) {
        return node_error(n.id(), "transfer_function.colour_min",
                          "must be finite and below colour_max");
      }
      if (tf.surface_extinction() != 0.0 && !in_range(tf.surface_extinction(), 0.0, 1e4)) {
        return node_error(n.id(), "transfer_function.surface_extinction", "must be in (0, 1e4]");
      }
      if (tf.shell_thickness_bohr() != 0.0 && !in_range(tf.shell_thickness_bohr(), 0.0, 100.0)) {
        return node_error(n.id(), "transfer_function.shell_thickness_bohr", "must be in (0, 100]");
      }
      if (!in_range(tf.band_count(), 0.0, 1000.0, false)) {
        return node_error(n.id(), "transfer_function.band_count", "must be in [0, 1000]");
      }
      break;
    }
    case SceneNode::kLightingVolume: {
      r.kind = NodeKind::kLightingVolume;
      r.refs = {{"lighting_volume.transfer_function", n.lighting_volume().transfer_function()}};
      const double s = n.lighting_volume().resolution_scale();
      if (s != 0.0 && !in_range(s, 0.0, 1.0)) {
        return node_error(n.id(), "lighting_volume.resolution_scale", "must be in (0, 1]");
      }
      break;
    }
    case SceneNode::KIND_NOT_SET:
      return invalid_argument("node " + quote_input(n.id()) +
                              ": has no kind (field, distance_transform, ...)");
  }
  return r;
}

// What kind of node each reference must point to.
bool reference_fits(const std::string& field, NodeKind target) {
  if (field == "distance_transform.input" || field == "transfer_function.colour")
    return target == NodeKind::kField;
  if (field == "transfer_function.shape" || field == "sdf_operation.inputs")
    return node_is_sdf(target);
  if (field == "lighting_volume.transfer_function") return target == NodeKind::kTransferFunction;
  return false;
}

const char* reference_wants(const std::string& field) {
  if (field == "distance_transform.input" || field == "transfer_function.colour")
    return "a field node";
  if (field == "lighting_volume.transfer_function") return "a transfer_function node";
  return "an SDF node";
}

}  // namespace

StatusOr<Scene> compile_scene(const Spec& spec, std::shared_ptr<const FieldSeries> series) {
  const std::string where = "scene " + quote_input(spec.name());
  if (!valid_id(spec.name()))
    return invalid_argument(where + ": name must be 1-64 letters, digits, '-' or '_'");
  std::map<std::string, int> index;
  std::vector<RawNode> raw;
  for (int i = 0; i < spec.nodes_size(); ++i) {
    const SceneNode& n = spec.nodes(i);
    if (!valid_id(n.id())) {
      return invalid_argument(where + ": nodes[" + std::to_string(i) + "].id " +
                              quote_input(n.id()) + " must be 1-64 letters, digits, '-' or '_'");
    }
    if (index.count(n.id()))
      return invalid_argument(where + ": node id " + quote_input(n.id()) + " is used twice");
    index[n.id()] = i;
    auto r = classify(n);
    if (!r.ok()) return r.status().with_context(where);
    raw.push_back(*r);
  }
  for (int i = 0; i < spec.nodes_size(); ++i) {
    for (const auto& [field, ref] : raw[static_cast<std::size_t>(i)].refs) {
      const auto it = index.find(ref);
      if (it == index.end()) {
        return node_error(spec.nodes(i).id(), field,
                          quote_input(ref) + " is not a node of the scene")
            .with_context(where);
      }
      const NodeKind target = raw[static_cast<std::size_t>(it->second)].kind;
      if (!reference_fits(field, target)) {
        return node_error(spec.nodes(i).id(), field,
                          quote_input(ref) + " is a " + node_kind_name(target) +
                              " node, expected " + reference_wants(field))
            .with_context(where);
      }
    }
  }
  // Topological order by depth-first search; a node met again while open closes a cycle.
  std::vector<int> state(raw.size(), 0), order;
  std::vector<std::string> stack;
  std::function<Status(int)> visit = [&](int i) -> Status {
    if (state[static_cast<std::size_t>(i)] == 2) return ok_status();
    stack.push_back(spec.nodes(i).id());
    if (state[static_cast<std::size_t>(i)] == 1) {
      std::string path;
      for (const auto& s : stack) path += (path.empty() ? "" : " -> ") + s;
      return invalid_argument(where + ": the construction tree has a cycle: " + path);
    }
    state[static_cast<std::size_t>(i)] = 1;
    for (const auto& ref : raw[static_cast<std::size_t>(i)].refs)
      HVC_RETURN_IF_ERROR(visit(index[ref.second]));
    state[static_cast<std::size_t>(i)] = 2;
    stack.pop_back();
    order.push_back(i);
    return ok_status();
  };
  for (int i = 0; i < spec.nodes_size(); ++i) HVC_RETURN_IF_ERROR(visit(i));

  Scene scene;
  scene.name = spec.name();
  scene.spec = spec;
  scene.series = std::move(series);
  std::vector<int> new_index(raw.size());
  for (std::size_t pos = 0; pos < order.size(); ++pos)
    new_index[static_cast<std::size_t>(order[pos])] = static_cast<int>(pos);
  for (int old : order) {
    SceneTreeNode node;
    node.id = spec.nodes(old).id();
    node.kind = raw[static_cast<std::size_t>(old)].kind;
    node.spec = spec.nodes(old);
    for (const auto& ref : raw[static_cast<std::size_t>(old)].refs)
      node.inputs.push_back(new_index[static_cast<std::size_t>(index[ref.second])]);
    scene.nodes.push_back(std::move(node));
  }

  auto output = [&](const std::string& field, const std::string& id, bool needed, auto fits,
                    const char* wants, int& slot) -> Status {
    if (id.empty()) {
      if (needed)
        return invalid_argument(where + ": outputs." + field + " is needed by the scene's effects");
      return ok_status();
    }
    slot = scene.find(id);
    if (slot < 0)
      return invalid_argument(where + ": outputs." + field + ": '" + id +
                              "' is not a node of the scene");
    if (!fits(scene.nodes[static_cast<std::size_t>(slot)].kind)) {
      return invalid_argument(where + ": outputs." + field + ": " + quote_input(id) + " must be " +
                              wants);
    }
    return ok_status();
  };
  const auto& out = spec.outputs();
  const bool scattering = spec.effects().optical_model() == hvcast::v1::Effects::SINGLE_SCATTERING;
  HVC_RETURN_IF_ERROR(
      output("geometry", out.geometry(), true, node_is_sdf, "an SDF node", scene.geometry));
  HVC_RETURN_IF_ERROR(output(
      "transfer_function", out.transfer_function(), true,
      [](NodeKind k) { return k == NodeKind::kTransferFunction; }, "a transfer_function node",
      scene.transfer_function));
  HVC_RETURN_IF_ERROR(output("overlay", out.overlay(), spec.effects().balls_and_sticks(),
                             node_is_sdf, "an SDF node", scene.overlay));
  HVC_RETURN_IF_ERROR(output(
      "lighting", out.lighting(), scattering,
      [](NodeKind k) { return k == NodeKind::kLightingVolume; }, "a lighting_volume node",
      scene.lighting));
  if (spec.has_light()) {
    HVC_RETURN_IF_ERROR(check_vector3(spec.light().direction(), where + ": light.direction", true));
    if (!(spec.light().intensity() >= 0.0 && std::isfinite(spec.light().intensity()))) {
      return invalid_argument(where + ": light.intensity must be finite and >= 0");
    }
  } else if (scattering) {
    return invalid_argument(where + ": light is needed for SINGLE_SCATTERING");
  }
  {
    const auto& tf =
        scene.nodes[static_cast<std::size_t>(scene.transfer_function)].spec.transfer_function();
    const float shell = tf.shell_thickness_bohr() > 0
                            ? static_cast<float>(tf.shell_thickness_bohr())
                            : TransferFunctionParams{}.shell_thickness;
    auto look = scene_look(spec.look(), spec.light(), shell);
    if (!look.ok()) return look.status().with_context(where);
    scene.look = *look;
  }
  if (!scene.series) return invalid_argument(where + ": has no field series");
  for (int i = 0; i < spec.probes_size(); ++i) {
    const auto& p = spec.probes(i);
    const std::string pw = where + ": probes[" + std::to_string(i) + "] ('" + p.id() + "')";
    if (!valid_id(p.id()))
      return invalid_argument(pw + ": id must be 1-64 letters, digits, '-' or '_'");
    if (scene.find_probe(p.id()) != nullptr) return invalid_argument(pw + ": id is used twice");
    if (p.has_ray()) {
      HVC_RETURN_IF_ERROR(check_vector3(p.ray().origin(), pw + ": ray.origin", false));
      HVC_RETURN_IF_ERROR(check_vector3(p.ray().direction(), pw + ": ray.direction", true));
    } else if (p.bond().empty()) {
      return invalid_argument(pw + ": needs a bond or a ray");
    }
    // Elements and atom count do not change along a series: the first frame's molecule decides.
    auto target = resolve_probe(p, scene.series->frame(0).atoms);
    if (!target.ok()) return target.status().with_context(where);
    scene.probes.push_back(std::move(target).value());
  }
  auto sound = sound_params(spec.sound());
  if (!sound.ok()) return sound.status().with_context(where);
  scene.sound = *sound;
  switch (spec.time_interpolation()) {
    case hvcast::v1::Scene::CROSSFADE:
      scene.time_interpolation = TimeInterpolation::kCrossfade;
      break;
    case hvcast::v1::Scene::MOTION_COMPENSATED_LINEAR:
      scene.time_interpolation = TimeInterpolation::kMotionCompensatedLinear;
      break;
    default:
      scene.time_interpolation = TimeInterpolation::kMotionCompensated;
  }
  for (const SceneTreeNode& n : scene.nodes) {
    if (n.kind == NodeKind::kAtomSpheres && n.spec.atom_spheres().radius_scale() > 0) {
      scene.atom_radius_scale = n.spec.atom_spheres().radius_scale();
    }
  }
  return scene;
}

namespace {

StatusOr<std::string> read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) return not_found(path + ": cannot open the scene file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

StatusOr<std::shared_ptr<const FieldSeries>> load_series(const std::string& ref,
                                                         const std::string& scene_path) {
  if (ref == "builtin:hcn-hnc") {
    // One copy of the built-in series per process: every scene on it shares the frames.
    static std::mutex mutex;
    static std::shared_ptr<const FieldSeries> shared;
    std::lock_guard<std::mutex> lock(mutex);
    if (!shared) {
      HVC_ASSIGN_OR_RETURN(FieldSeries s, load_builtin_reaction_path());
      shared = std::make_shared<const FieldSeries>(std::move(s));
    }
    return shared;
  }
  if (ref.empty()) return invalid_argument(scene_path + ": 'series' is empty");
  if (ref.rfind("builtin:", 0) == 0)
    return not_found(scene_path + ": series: no built-in series '" + ref + "'");
  const auto path = std::filesystem::path(scene_path).parent_path() / ref;
  HVC_ASSIGN_OR_RETURN(FieldSeries s, FieldSeries::load_manifest(path.string()));
  return std::make_shared<const FieldSeries>(std::move(s));
}

}  // namespace

StatusOr<Scene> load_scene_spec(const hvcast::v1::Scene& spec, const std::string& origin_path) {
  HVC_ASSIGN_OR_RETURN(auto series, load_series(spec.series(), origin_path));
  auto scene = compile_scene(spec, std::move(series));
  if (!scene.ok()) return scene.status().with_context(origin_path);
  return scene;
}

StatusOr<Scene> parse_scene_json(const std::string& text, const std::string& origin_path) {
  Spec spec;
  HVC_RETURN_IF_ERROR(parse_json_message(text, spec, origin_path));
  return load_scene_spec(spec, origin_path);
}

StatusOr<Scene> load_scene_file(const std::string& path) {
  HVC_ASSIGN_OR_RETURN(const std::string text, read_text(path));
  return parse_scene_json(text, path);
}

StatusOr<Scene> load_builtin_scene(const std::string& name) {
  if (name != "hcn-hnc") return not_found("no built-in scene '" + name + "' (built-in: hcn-hnc)");
  return load_scene_file(builtin_data_dir() + "/scenes/" + name + ".json");
}

StatusOr<Scene> load_scene(const std::string& name_or_path) {
  if (name_or_path.find('/') == std::string::npos &&
      name_or_path.find(".json") == std::string::npos) {
    return load_builtin_scene(name_or_path);
  }
  return load_scene_file(name_or_path);
}

}  // namespace hvc
