#include "core/backend/backend.h"

#include <algorithm>
#include <cmath>

#include "core/util/log.h"
#include "kernels/lighting/light_sweep.h"

namespace hvc {

const char* backend_kind_name(BackendKind kind) {
  switch (kind) {
    case BackendKind::kCpu:
      return "cpu";
    case BackendKind::kCuda:
      return "cuda";
    case BackendKind::kAuto:
      return "auto";
  }
  return "?";
}

StatusOr<BackendKind> parse_backend_kind(std::string_view text) {
  if (text == "cpu") return BackendKind::kCpu;
  if (text == "cuda") return BackendKind::kCuda;
  if (text == "auto") return BackendKind::kAuto;
  return invalid_argument("backend must be cpu, cuda or auto, not '" + std::string(text) + "'");
}

namespace {
// Operations run as they are called; nothing is left to submit, once.
class ImmediateBatch final : public Backend::NodeBatch {
 public:
  Status submit() override {
    if (submitted_) return failed_precondition("this node batch was already submitted");
    submitted_ = true;
    return ok_status();
  }

 private:
  bool submitted_ = false;
};
}  // namespace

StatusOr<std::unique_ptr<Backend::NodeBatch>> Backend::begin_node_batch() {
  return std::unique_ptr<NodeBatch>(std::make_unique<ImmediateBatch>());
}

Status check_volume(const NodeVolume& volume, const char* what) {
  const VolumeLayout& layout = volume.layout;
  if (layout.dims.count() == 0) return invalid_argument(std::string(what) + ": empty grid");
  if (volume.size() != layout.dims.count()) {
    return invalid_argument(std::string(what) + ": " + std::to_string(volume.size()) +
                            " values for a grid of " + std::to_string(layout.dims.count()));
  }
  return ok_status();
}

Status check_brick_grid(const NodeVolume& volume, const BrickGrid& grid) {
  HVC_RETURN_IF_ERROR(check_volume(volume, "brick summary"));
  if (grid.size < 1 || !(grid.dims == volume.layout.dims) ||
      !(grid.bricks == brick_grid(grid.dims, grid.size).bricks)) {
    return invalid_argument("brick summary: a brick grid of size " + std::to_string(grid.size) +
                            " that does not fit the volume's grid");
  }
  return ok_status();
}

float grid_diagonal(const VolumeLayout& layout) {
  const GridDims d = layout.dims;
  const Vec3f far =
      layout.geometry.world_from_index({float(d.nx - 1), float(d.ny - 1), float(d.nz - 1)});
  return std::max(length(far - layout.geometry.origin), 1e-3f);
}

Status plan_light_transmittance(const NodeVolume& extinction, Vec3f light_direction,
                                LightSweep& sweep, int& na, int& nb) {
  HVC_RETURN_IF_ERROR(check_volume(extinction, "lighting volume input"));
  const VolumeLayout& layout = extinction.layout;
  if (!plan_light_sweep(layout.geometry, layout.dims, light_direction, sweep)) {
    return invalid_argument("light direction must be a finite, non-zero vector");
  }
  na = sweep.axis == 0 ? layout.dims.ny : layout.dims.nx;
  nb = sweep.axis == 2 ? layout.dims.ny : layout.dims.nz;
  return ok_status();
}

Status check_output_formats(const OutputFormats& formats) {
  if (formats.jpeg_quality < 0 || formats.jpeg_quality > 100) {
    return invalid_argument("render: JPEG quality " + std::to_string(formats.jpeg_quality) +
                            " outside 1..100 (0 for none)");
  }
  if (!formats.rgb8 && !formats.rgb_float && !formats.yuv420 && formats.jpeg_quality == 0) {
    return invalid_argument(
        "render: no output format asked for (rgb8, rgb_float, yuv420 or jpeg_quality)");
  }
  return ok_status();
}

Status check_combine_sdf(const NodeVolume& a, const NodeVolume& b) {
  if (a.size() != b.size()) {
    return invalid_argument("SDF operation: inputs of " + std::to_string(a.size()) + " and " +
                            std::to_string(b.size()) + " voxels");
  }
  return ok_status();
}

Status check_extinction_volume(const NodeVolume& shape, const VolumeLayout& lit, Vec3f ratio) {
  HVC_RETURN_IF_ERROR(check_volume(shape, "extinction input"));
  const VolumeLayout& shape_layout = shape.layout;
  for (int a = 0; a < 3; ++a) {
    if (lit.dims[a] < 1 || !(ratio[a] > 0.0f) ||
        (lit.dims[a] - 1) * ratio[a] > float(shape_layout.dims[a] - 1) + 1e-3f) {
      return invalid_argument("extinction: the lighting grid does not lie within the shape's");
    }
  }
  return ok_status();
}

Status check_render_frame(const RenderFrame& frame) {
  const RenderParams& p = frame.params;
  if (!frame.geometry || !frame.colour) {
    return invalid_argument("render: the geometry and colour volumes are required");
  }
  HVC_RETURN_IF_ERROR(check_volume(*frame.geometry, "geometry"));
  HVC_RETURN_IF_ERROR(check_volume(*frame.colour, "colour"));
  // The kernels index these volumes with the geometry's index-space position (one transform
  // per sample for all of them).
  auto same_grid = [&](const NodeVolume& v) {
    return same_layout(v.layout, frame.geometry->layout);
  };
  if (!same_grid(*frame.colour))
    return invalid_argument("render: colour volume is on another grid");
  if (frame.overlay) {
    HVC_RETURN_IF_ERROR(check_volume(*frame.overlay, "overlay"));
    if (!same_grid(*frame.overlay)) {
      return invalid_argument("render: overlay volume is on another grid");
    }
  }
  for (const auto& g : frame.gradient) {
    if (!g) continue;
    HVC_RETURN_IF_ERROR(check_volume(*g, "gradient"));
    if (!same_grid(*g)) return invalid_argument("render: gradient volume is on another grid");
  }
  if (frame.lighting) {
    HVC_RETURN_IF_ERROR(check_volume(*frame.lighting, "lighting"));
  }
  if (p.camera.width < 1 || p.camera.height < 1 || p.camera.width > kMaxImageSide ||
      p.camera.height > kMaxImageSide) {
    return invalid_argument("render: image size " + std::to_string(p.camera.width) + "x" +
                            std::to_string(p.camera.height) + " is outside 1.." +
                            std::to_string(kMaxImageSide) + " per side");
  }
  if (!(p.march.step > 0.0f) || !std::isfinite(p.march.step)) {
    return invalid_argument("render: march step must be a positive length");
  }
  if (!(p.march.termination >= 0.0f && p.march.termination < 1.0f)) {
    return invalid_argument("render: termination transmittance must lie in [0, 1)");
  }
  if (!(p.march.trace_epsilon > 0.0f) || !(p.march.skip_margin >= 0.0f)) {
    return invalid_argument("render: trace epsilon must be > 0 and skip margin >= 0");
  }
  return ok_status();
}

namespace {
// A host volume of `values` (copied: the host entry points below are for tests and tools).
NodeVolume host_volume(const VolumeLayout& layout, const std::vector<float>& values) {
  return NodeVolume(layout, values);
}
// The result's values into `out`.
Status bring_back(const StatusOr<VolumePtr>& made, std::vector<float>& out) {
  if (!made.ok()) return made.status();
  const VolumePtr& v = *made;
  HVC_RETURN_IF_ERROR(v->wait_ready());
  out = v->values();
  return ok_status();
}
}  // namespace

float correction_band_squared(const DistanceTransformSettings& settings,
                              const VolumeLayout& layout) {
  const float band = settings.correction_band_voxels;
  if (!(band > 0.0f)) return kCorrectEverywhere;
  float spacing = 0.0f;
  for (int a = 0; a < 3; ++a) spacing = std::max(spacing, length(layout.geometry.axes.col(a)));
  return band * spacing * band * spacing;
}

Status Backend::signed_distance(const VolumeLayout& layout, const std::vector<float>& field,
                                const DistanceTransformSettings& settings,
                                std::vector<float>& sdf) {
  return bring_back(make_signed_distance(host_volume(layout, field), settings), sdf);
}

Status Backend::light_transmittance(const VolumeLayout& layout,
                                    const std::vector<float>& extinction, Vec3f light_direction,
                                    std::vector<float>& transmittance) {
  return bring_back(make_transmittance(host_volume(layout, extinction), light_direction),
                    transmittance);
}

Status Backend::warp_blend(const WarpBlend& blend, std::vector<float>& out) {
  return bring_back(make_warp_blend(blend, volume_layout(blend.dims, blend.geometry), nullptr),
                    out);
}

Status Backend::voxelise_primitives(const VolumeLayout& layout,
                                    const std::vector<SdfPrimitive>& primitives, float empty,
                                    std::vector<float>& out) {
  return bring_back(make_primitives(layout, primitives, empty), out);
}

Status Backend::combine_sdf(SdfCombine op, float smoothness, const std::vector<float>& a,
                            const std::vector<float>& b, std::vector<float>& out) {
  // The inputs' own lengths are what the operation checks; their layouts are only a carrier.
  VolumeLayout la, lb;
  la.dims = {static_cast<int>(a.size()), 1, 1};
  lb.dims = {static_cast<int>(b.size()), 1, 1};
  if (a.empty() && b.empty()) {
    out.clear();
    return ok_status();
  }
  return bring_back(make_combination(op, smoothness, host_volume(la, a), host_volume(lb, b)), out);
}

Status Backend::extinction_volume(const VolumeLayout& shape_layout, const std::vector<float>& shape,
                                  const VolumeLayout& lit, Vec3f ratio,
                                  const TransferFunctionParams& tf, std::vector<float>& sigma) {
  return bring_back(make_extinction(host_volume(shape_layout, shape), lit, ratio, tf), sigma);
}

void log_backend_info(const std::string& message) { log::get("backend")->info(message); }
void log_backend_warning(const std::string& message) { log::get("backend")->warn(message); }

bool cuda_compiled() { return HVCAST_HAVE_CUDA != 0; }

StatusOr<std::unique_ptr<Backend>> make_backend(BackendKind requested,
                                                const BackendOptions& options) {
  if (requested == BackendKind::kCpu) return make_cpu_backend(options);
#if HVCAST_HAVE_CUDA
  if (requested == BackendKind::kCuda) return make_cuda_backend(options);
  if (cuda_device_count() > 0) {
    auto cuda = make_cuda_backend(options);
    if (cuda.ok()) return cuda;
    log::get("backend")->warn("CUDA device present but unusable ({}); using the CPU backend",
                              cuda.status().message());
  } else {
    log::get("backend")->info("no CUDA device found; using the CPU backend");
  }
#else
  (void)options;
  if (requested == BackendKind::kCuda) {
    return failed_precondition("the CUDA backend was asked for, but this build has no CUDA");
  }
  log::get("backend")->info("built without CUDA; using the CPU backend");
#endif
  return make_cpu_backend(options);
}

}  // namespace hvc
