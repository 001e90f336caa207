#include "core/scene/evaluator.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include "core/chem/elements.h"
#include "core/field/volume_layout.h"
#include "core/util/log.h"
#include "kernels/field/trilinear.h"
#include "kernels/optics/transfer_function.h"
#include "kernels/sdf/sdf_ops.h"
#include "kernels/sdf/sdf_primitives.h"

namespace hvc {

const NodeVolume* EvaluatedScene::volume(int node) const {
  const auto it = volumes.find(node);
  return it == volumes.end() ? nullptr : it->second.get();
}

bool SceneEvaluator::Key::operator<(const Key& o) const {
  if (node != o.node) return node < o.node;
  if (time != o.time) return time < o.time;
  if (bands != o.bands) return bands < o.bands;
  return std::memcmp(light, o.light, sizeof light) < 0;
}

TransferFunctionParams transfer_function_params(const hvcast::v1::TransferFunction& spec) {
  TransferFunctionParams p;
  if (spec.surface_extinction() > 0)
    p.surface_extinction = static_cast<float>(spec.surface_extinction());
  if (spec.shell_thickness_bohr() > 0)
    p.shell_thickness = static_cast<float>(spec.shell_thickness_bohr());
  p.band_count = static_cast<float>(spec.band_count());
  p.colour_min = static_cast<float>(spec.colour_min());
  p.colour_max = static_cast<float>(spec.colour_max());
  return p;
}

SceneEvaluator::SceneEvaluator(std::shared_ptr<const Scene> scene, Backend& backend,
                               std::size_t max_resident_bytes)
    : scene_(std::move(scene)), backend_(backend), max_resident_bytes_(max_resident_bytes) {
  layout_ = volume_layout(scene_->series->grid());
  const bool series_moves = scene_->series->frame_count() > 1;
  time_dependent_.assign(scene_->nodes.size(), false);
  for (std::size_t i = 0; i < scene_->nodes.size(); ++i) {
    const SceneTreeNode& n = scene_->nodes[i];
    bool dep = (n.kind == NodeKind::kField || n.kind == NodeKind::kAtomSpheres ||
                n.kind == NodeKind::kBondSticks) &&
               series_moves;
    for (int in : n.inputs) dep = dep || time_dependent_[static_cast<std::size_t>(in)];
    time_dependent_[i] = dep;
  }
}

std::vector<int> SceneEvaluator::plan(const EvalRequest& request) const {
  std::set<int> needed;
  std::function<void(int)> collect = [&](int node) {
    if (node < 0 || !needed.insert(node).second) return;
    for (int in : scene_->nodes[static_cast<std::size_t>(node)].inputs) collect(in);
  };
  if (request.image) {
    const hvcast::v1::Effects& fx = request.effects ? *request.effects : scene_->spec.effects();
    collect(scene_->geometry);
    collect(scene_->transfer_function);
    if (fx.balls_and_sticks()) collect(scene_->overlay);
    if (fx.optical_model() == hvcast::v1::Effects::SINGLE_SCATTERING) collect(scene_->lighting);
  }
  // Audio probes are measured on the analytic atom spheres: no node volume is needed.
  return {needed.begin(), needed.end()};  // node indices are in topological order
}

SceneEvaluator::Key SceneEvaluator::key_for(int node, const EvalRequest& request,
                                            Vec3f light) const {
  Key k{node, time_dependent(node) ? request.time : 0.0, {0, 0, 0}, false};
  if (scene_->nodes[static_cast<std::size_t>(node)].kind == NodeKind::kLightingVolume) {
    k.light[0] = light.x;
    k.light[1] = light.y;
    k.light[2] = light.z;
    k.bands = light_sees_bands(node, request);
  }
  return k;
}

TransferFunctionParams SceneEvaluator::light_extinction_params(int lighting_node,
                                                               const EvalRequest& request) const {
  const SceneTreeNode& lighting = scene_->nodes[static_cast<std::size_t>(lighting_node)];
  const SceneTreeNode& tf = scene_->nodes[static_cast<std::size_t>(lighting.inputs[0])];
  TransferFunctionParams params = transfer_function_params(tf.spec.transfer_function());
  scene_->look.apply_highlight(params);
  // The light is dimmed by what the view ray sees: the bands too where they are drawn.
  const hvcast::v1::Effects& fx = request.effects ? *request.effects : scene_->spec.effects();
  if (!fx.isosurface_highlight()) params.band_count = 0;
  return params;
}

bool SceneEvaluator::light_sees_bands(int lighting_node, const EvalRequest& request) const {
  return light_extinction_params(lighting_node, request).band_count > 0;
}

std::size_t SceneEvaluator::planned_bytes(const std::vector<int>& plan) const {
  std::size_t bytes = 0;
  for (int n : plan) {
    const SceneTreeNode& node = scene_->nodes[static_cast<std::size_t>(n)];
    if (node.kind == NodeKind::kTransferFunction) continue;
    double scale = 1.0;
    if (node.kind == NodeKind::kLightingVolume &&
        node.spec.lighting_volume().resolution_scale() > 0) {
      scale = node.spec.lighting_volume().resolution_scale();
    }
    bytes += static_cast<std::size_t>(static_cast<double>(layout_.dims.count()) * scale * scale *
                                      scale) *
             sizeof(float);
  }
  return bytes;
}

void SceneEvaluator::evict_for(std::size_t needed, const std::vector<Key>& keep) {
  auto kept = [&](const Key& k) {
    return std::any_of(keep.begin(), keep.end(),
                       [&](const Key& q) { return !(q < k) && !(k < q); });
  };
  while (counters_.bytes_resident + needed > max_resident_bytes_) {
    auto victim = cache_.end();
    for (auto it = cache_.begin(); it != cache_.end(); ++it) {
      if (kept(it->first)) continue;
      if (victim == cache_.end() || it->second.last_used < victim->second.last_used) victim = it;
    }
    if (victim == cache_.end()) return;
    counters_.bytes_resident -= victim->second.volume->bytes();
    cache_.erase(victim);
    ++counters_.evictions;
  }
}

StatusOr<EvaluatedScene> SceneEvaluator::evaluate(const EvalRequest& request) {
  EvaluatedScene out;
  HVC_ASSIGN_OR_RETURN(out.atoms, scene_->series->atoms_at(request.time));
  const Vec3f light =
      request.light_direction ? *request.light_direction : scene_->light_direction();
  if (!(std::isfinite(light.x) && std::isfinite(light.y) && std::isfinite(light.z)) ||
      !(dot(light, light) > 0.0f)) {
    return invalid_argument("light direction must be a finite, non-zero vector");
  }
  out.planned = plan(request);
  const std::size_t total = planned_bytes(out.planned);
  if (total > max_resident_bytes_) {
    return resource_exhausted("scene '" + scene_->name + "' needs " + std::to_string(total) +
                              " bytes of node volumes for this request, over its bound of " +
                              std::to_string(max_resident_bytes_) + " bytes");
  }
  std::vector<Key> keys;
  std::size_t missing = 0;
  for (int n : out.planned) {
    if (scene_->nodes[static_cast<std::size_t>(n)].kind == NodeKind::kTransferFunction) continue;
    keys.push_back(key_for(n, request, light));
    if (!cache_.count(keys.back())) missing += planned_bytes({n});
  }
  evict_for(missing, keys);

  // The nodes to compute, queued as one batch (on a device, one graph per time change) and kept
  // once it is submitted: a chain that fails leaves nothing behind.
  std::vector<std::pair<Key, int>> made;
  std::unique_ptr<Backend::NodeBatch> batch;  // opened at the first node to compute
  for (int n : out.planned) {
    const SceneTreeNode& node = scene_->nodes[static_cast<std::size_t>(n)];
    if (node.kind == NodeKind::kTransferFunction) continue;
    const Key key = key_for(n, request, light);
    auto it = cache_.find(key);
    if (it != cache_.end()) {
      ++counters_.cache_hits;
      it->second.last_used = ++clock_;
      out.volumes[n] = it->second.volume;
      continue;
    }
    if (!batch) {
      HVC_ASSIGN_OR_RETURN(batch, backend_.begin_node_batch());
    }
    HVC_ASSIGN_OR_RETURN(out.volumes[n], compute(n, request, light, out.volumes, out.atoms));
    made.emplace_back(key, n);
  }
  if (batch) {
    HVC_RETURN_IF_ERROR(batch->submit().with_context("scene '" + scene_->name + "'"));
  }
  std::string list;  // the nodes evaluated, for the log
  for (const auto& [key, n] : made) {
    const std::shared_ptr<const NodeVolume>& volume = out.volumes.at(n);
    const std::string& id = scene_->nodes[static_cast<std::size_t>(n)].id;
    ++counters_.evaluations;
    ++counters_.evaluations_by_node[id];
    counters_.bytes_resident += volume->bytes();
    cache_[key] = {volume, ++clock_};
    list += (list.empty() ? "" : ", ") + id;
  }
  if (!list.empty()) {
    log::get("scene")->debug(
        "{} t={:.4f}: evaluated [{}]; {} evaluations, {} hits, {} bytes resident", scene_->name,
        request.time, list, counters_.evaluations, counters_.cache_hits, counters_.bytes_resident);
  }
  return out;
}

StatusOr<std::shared_ptr<const NodeVolume>> SceneEvaluator::compute(
    int index, const EvalRequest& request, Vec3f light,
    const std::map<int, std::shared_ptr<const NodeVolume>>& inputs,
    const std::vector<Atom>& atoms) {
  const SceneTreeNode& node = scene_->nodes[static_cast<std::size_t>(index)];
  auto input = [&](int k) -> const NodeVolume& {
    return *inputs.at(node.inputs[static_cast<std::size_t>(k)]);
  };
  const std::string context = "node '" + node.id + "'";
  // Each node's volume is made by the backend (resident on its device where it has one, so the
  // chain below runs device to device), or taken from the series as it is.
  auto made = [&](StatusOr<VolumePtr> v) -> StatusOr<VolumePtr> {
    if (!v.ok()) return v.status().with_context(context);
    return v;
  };
  switch (node.kind) {
    case NodeKind::kField: {
      const bool density = node.spec.field().quantity() == hvcast::v1::FieldLeaf::DENSITY;
      const TimeInterpolation how = scene_->time_interpolation;
      // Between frames the backend warps them (motion compensation); elsewhere the series has
      // the field (a frame's own, or a crossfade).
      HVC_ASSIGN_OR_RETURN(const auto plan, scene_->series->warp_plan(request.time, how, density));
      if (plan) return made(backend_.make_warp_blend(plan->blend, layout_, scene_->series));
      HVC_ASSIGN_OR_RETURN(const ScalarField f, density
                                                    ? scene_->series->density_at(request.time, how)
                                                    : scene_->series->esp_at(request.time, how));
      return VolumePtr(std::make_shared<NodeVolume>(
          layout_, std::vector<float>(f.values.begin(), f.values.end())));
    }
    case NodeKind::kDistanceTransform: {
      const auto& spec = node.spec.distance_transform();
      DistanceTransformSettings settings;
      settings.seeds.isovalue = static_cast<float>(spec.isovalue());
      settings.seeds.log_space = spec.isovalue() > 0.0;
      settings.seeds.subvoxel = spec.seeding() != hvcast::v1::DistanceTransform::VOXEL;
      return made(backend_.make_signed_distance(input(0), settings));
    }
    case NodeKind::kAtomSpheres: {
      const double scale = node.spec.atom_spheres().radius_scale() > 0
                               ? node.spec.atom_spheres().radius_scale()
                               : 0.5;
      std::vector<SdfPrimitive> spheres;
      for (const Atom& a : atoms) {
        const Vec3f c = vec_cast<float>(a.pos_bohr);
        spheres.push_back(
            {c, c, static_cast<float>(scale * covalent_radius_angstrom(a.z) * kBohrPerAngstrom)});
      }
      return made(backend_.make_primitives(layout_, spheres, grid_diagonal(layout_)));
    }
    case NodeKind::kBondSticks: {
      const float r = static_cast<float>(
          node.spec.bond_sticks().radius_bohr() > 0 ? node.spec.bond_sticks().radius_bohr() : 0.2);
      std::vector<SdfPrimitive> sticks;
      for (const Bond& b : find_bonds(atoms)) {
        sticks.push_back(
            {vec_cast<float>(atoms[b.a].pos_bohr), vec_cast<float>(atoms[b.b].pos_bohr), r});
      }
      return made(backend_.make_primitives(layout_, sticks, grid_diagonal(layout_)));
    }
    case NodeKind::kSdfOperation: {
      const auto& spec = node.spec.sdf_operation();
      const SdfCombine op =
          spec.op() == hvcast::v1::SdfOperation::UNION          ? SdfCombine::kUnion
          : spec.op() == hvcast::v1::SdfOperation::INTERSECTION ? SdfCombine::kIntersection
          : spec.op() == hvcast::v1::SdfOperation::DIFFERENCE   ? SdfCombine::kDifference
                                                                : SdfCombine::kSmoothUnion;
      VolumePtr combined = inputs.at(node.inputs[0]);
      for (std::size_t in = 1; in < node.inputs.size(); ++in) {
        HVC_ASSIGN_OR_RETURN(
            combined, made(backend_.make_combination(op, static_cast<float>(spec.smoothness_bohr()),
                                                     *combined, input(static_cast<int>(in)))));
      }
      return combined;
    }
    case NodeKind::kLightingVolume: {
      const SceneTreeNode& tf = scene_->nodes[static_cast<std::size_t>(node.inputs[0])];
      const NodeVolume& shape = *inputs.at(tf.inputs[0]);
      const TransferFunctionParams params = light_extinction_params(index, request);
      const double scale = node.spec.lighting_volume().resolution_scale() > 0
                               ? node.spec.lighting_volume().resolution_scale()
                               : 1.0;
      VolumeLayout lit = layout_;
      Vec3f ratio{1, 1, 1};
      for (int a = 0; a < 3; ++a) {
        const int n = layout_.dims[a];
        const int m = std::max(2, static_cast<int>(std::lround(n * scale)));
        (a == 0 ? lit.dims.nx : (a == 1 ? lit.dims.ny : lit.dims.nz)) = std::min(n, m);
        ratio[a] = n > 1 ? float(n - 1) / float(std::min(n, m) - 1) : 1.0f;
      }
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          lit.geometry.axes.m[r][c] = layout_.geometry.axes.m[r][c] * ratio[c];
          lit.geometry.inverse_axes.m[c][r] = layout_.geometry.inverse_axes.m[c][r] / ratio[c];
        }
      HVC_ASSIGN_OR_RETURN(const VolumePtr sigma,
                           made(backend_.make_extinction(shape, lit, ratio, params)));
      return made(backend_.make_transmittance(*sigma, light));
    }
    case NodeKind::kTransferFunction:
      break;
  }
  return internal_error("node '" + node.id + "' has no volume to evaluate");
}

}  // namespace hvc
