#include "core/render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/chem/elements.h"

namespace hvc {
namespace {

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

RenderEffects render_effects(const hvcast::v1::Effects& fx) {
  RenderEffects e;
  e.single_scattering = fx.optical_model() == hvcast::v1::Effects::SINGLE_SCATTERING;
  e.shading = fx.shading();
  e.highlight = fx.isosurface_highlight();
  e.overlay = fx.balls_and_sticks();
  return e;
}

}  // namespace

float voxel_size(const VolumeLayout& layout) {
  float s = INFINITY;
  for (int a = 0; a < 3; ++a) s = std::min(s, length(layout.geometry.axes.col(a)));
  return s;
}

SceneRenderer::SceneRenderer(std::shared_ptr<const Scene> scene, Backend& backend,
                             std::size_t max_resident_bytes)
    : backend_(backend), evaluator_(std::move(scene), backend, max_resident_bytes) {}

EvalCounters SceneRenderer::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return evaluator_.counters();
}

StatusOr<RenderFrame> SceneRenderer::prepare(const RenderRequest& request, double* evaluate_ms) {
  const QualitySettings q =
      request.settings ? *request.settings : quality_settings(request.quality);
  HVC_RETURN_IF_ERROR(check_quality_settings(q));
  HVC_ASSIGN_OR_RETURN(const CameraModel camera,
                       make_camera_model(request.camera, request.width, request.height));
  const Scene& scene = evaluator_.scene();
  const hvcast::v1::Effects fx = request.effects ? *request.effects : scene.spec.effects();

  EvalRequest eval;
  eval.time = request.time;
  eval.image = true;
  eval.effects = fx;
  eval.light_direction = request.light_direction;
  const auto t0 = std::chrono::steady_clock::now();
  EvaluatedScene evaluated;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    HVC_ASSIGN_OR_RETURN(evaluated, evaluator_.evaluate(eval));
  }
  if (evaluate_ms != nullptr) *evaluate_ms = elapsed_ms(t0);

  RenderFrame frame;
  frame.priority = request.priority;
  RenderParams& p = frame.params;
  p.camera = camera;
  p.effects = render_effects(fx);
  const SceneTreeNode& tf = scene.nodes[static_cast<std::size_t>(scene.transfer_function)];
  p.tf = transfer_function_params(tf.spec.transfer_function());
  scene.look.apply_highlight(p.tf);
  p.shading = scene.look.shading;
  p.scattering = scene.look.scattering;
  p.light_radiance = scene.look.light_radiance;
  frame.geometry = evaluated.volumes.at(tf.inputs[0]);
  frame.colour = evaluated.volumes.at(tf.inputs[1]);
  if (p.effects.overlay && scene.overlay >= 0) frame.overlay = evaluated.volumes.at(scene.overlay);
  if (p.effects.single_scattering && scene.lighting >= 0) {
    frame.lighting = evaluated.volumes.at(scene.lighting);
  }
  if (q.gradient == GradientMethod::kPrecomputed && p.effects.shading) {  // normals are for shading
    HVC_ASSIGN_OR_RETURN(const StoredGradient g,
                         gradients_.try_get(frame.geometry, [&](const NodeVolume& sdf) {
                           return backend_.make_gradient(sdf);
                         }));
    for (int a = 0; a < 3; ++a) frame.gradient[a] = g[static_cast<std::size_t>(a)];
  }
  const VolumeLayout& layout = frame.geometry->layout;
  const float voxel = voxel_size(layout);
  p.march.step = q.step_voxels * voxel;
  p.march.termination = q.termination;
  p.march.skip_empty = q.skip_empty;
  p.march.skip_margin = q.skip_margin_voxels * voxel;
  p.march.trace_epsilon = q.trace_epsilon_voxels * voxel;
  p.gradient = q.gradient;
  p.march.opacity_correction = q.opacity_correction;
  p.march.jitter = q.jitter;
  p.march.preintegrate = q.preintegrate;
  HVC_RETURN_IF_ERROR(bound_active_boxes(frame));
  p.shading.depth_scale = grid_diagonal(layout);
  const Vec3f light = request.light_direction ? *request.light_direction : scene.light_direction();
  p.to_light = light * (-1.0f / length(light));
  for (const Atom& a : evaluated.atoms) {
    const ElementColour c = element_colour(a.z);
    frame.atoms.push_back({vec_cast<float>(a.pos_bohr), {c.r, c.g, c.b}});
  }
  return frame;
}

Status SceneRenderer::bound_active_boxes(RenderFrame& frame) {
  MarchParams& m = frame.params.march;
  using Summary = std::shared_ptr<const BrickRanges>;
  auto bricks_of = [&](const std::shared_ptr<const NodeVolume>& v) {
    return bricks_.try_get(v, [&](const NodeVolume& n) -> StatusOr<Summary> {
      HVC_ASSIGN_OR_RETURN(BrickRanges r, summarise_bricks(backend_, n));
      return Summary(std::make_shared<const BrickRanges>(std::move(r)));
    });
  };
  if (m.skip_empty) {
    const SkipBand band = skip_band(frame.params.tf, m);
    HVC_ASSIGN_OR_RETURN(const Summary geometry, bricks_of(frame.geometry));
    m.band_box = index_box_where(*geometry, -band.inside, band.outside);
  }
  if (frame.overlay) {
    HVC_ASSIGN_OR_RETURN(const Summary overlay, bricks_of(frame.overlay));
    m.overlay_box = index_box_where(*overlay, -INFINITY, m.trace_epsilon);
  }
  return ok_status();
}

StatusOr<RenderedImage> SceneRenderer::render(const RenderRequest& request) {
  RenderedImage out;
  HVC_RETURN_IF_ERROR(render_into(request, out));
  return out;
}

Status SceneRenderer::render_into(const RenderRequest& request, RenderedImage& out) {
  HVC_ASSIGN_OR_RETURN(const RenderFrame frame, prepare(request, &out.evaluate_ms));
  const auto t0 = std::chrono::steady_clock::now();
  HVC_RETURN_IF_ERROR(backend_.render(frame, request.outputs, out.pixels));
  out.render_ms = elapsed_ms(t0);
  out.kernel_ms = out.pixels.kernel_ms;
  out.step_bohr = frame.params.march.step;
  return ok_status();
}

}  // namespace hvc
