// The compute backend: the same per-sample functions (kernels/) run on CPU threads or as CUDA
// kernels, chosen at run time. CPU is the reference and the fallback. This header is the
// interface only; the data it takes and returns is core/backend/render_data.h.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/backend/render_data.h"
#include "core/backend/work_priority.h"
#include "core/util/status.h"
#include "kernels/field/grid_geometry.h"
#include "kernels/field/grid_index.h"
#include "kernels/field/motion_warp.h"
#include "kernels/math/vec3.h"
#include "kernels/render/ray_march.h"
#include "kernels/render/value_bricks.h"
#include "kernels/sdf/node_ops.h"
#include "kernels/sdf/surface_seeds.h"

namespace hvc {

enum class BackendKind { kCpu, kCuda, kAuto };

const char* backend_kind_name(BackendKind kind);
// "cpu", "cuda", "auto"; anything else is an error naming the value.
StatusOr<BackendKind> parse_backend_kind(std::string_view text);

struct DistanceTransformSettings {
  SeedParams seeds;
  int correction_passes = 2;  // feature-transform corrections over the 26 neighbours
  // Where the separable passes put the nearest seed voxel within this many voxels (of the
  // largest spacing), the corrections look at the 26 neighbours; beyond it, at the 6 face
  // neighbours, which keep the largest overestimate of the 26 there (most of a grid is far from
  // the surface, and the 26 are the EDT's dearest step). 0: the 26 everywhere.
  float correction_band_voxels = 8.0f;
  // How many of the correction passes (the last ones; the last always) also correct beyond the
  // band; in the passes before them a voxel there keeps its feature. Far from the surface the
  // passes cost the most (most of a grid is there): one there, on an H100 at cf6d1cd, took 0.91x
  // the EDT time of two (1.406 against 1.544 ms at 256^3, the same error within the band;
  // hvcast-bench sdf), but far from the surface the error grows toward the skip margin (tests:
  // the largest far error 0.35 -> 0.44 voxel on a sphere, a skewed grid's overestimate 0.92 ->
  // 1.12 voxel), so both passes stay the default.
  int far_correction_passes = 2;
};
// Whether correction pass `pass` (0-based, of settings.correction_passes) corrects beyond the
// band.
inline bool corrects_far(const DistanceTransformSettings& settings, int pass) {
  return pass >= settings.correction_passes - settings.far_correction_passes;
}
// The band's radius squared in bohr^2 for the corrections (kCorrectEverywhere where it is 0 or not
// a positive number).
float correction_band_squared(const DistanceTransformSettings& settings,
                              const VolumeLayout& layout);

using VolumePtr = std::shared_ptr<const NodeVolume>;

class Backend {
 public:
  virtual ~Backend() = default;
  virtual BackendKind kind() const = 0;
  // "cpu (2 threads)", "cuda (NVIDIA H100 80GB HBM3, sm_90)".
  virtual std::string describe() const = 0;
  // The JPEG encoder this backend runs where it renders ("nvjpeg"), or empty where it has none
  // and the caller encodes (OutputFormats::jpeg_quality).
  virtual std::string jpeg_encoder() const { return {}; }

  // Trilinear samples of a float volume at index-space points.
  virtual Status sample_points(const std::vector<float>& volume, GridDims dims,
                               const std::vector<Vec3f>& points, std::vector<float>& out) = 0;

  // The scene tree's node operations (kernels/sdf/node_ops.h and the passes they call), each
  // returning a new node volume. A backend with a device keeps it resident there (inputs made
  // by the same backend are read where they are; host inputs are uploaded for the call), so a
  // chain of nodes runs device to device and its work is queued without waiting: values() or
  // wait_ready() on the result waits for it. The CPU backend returns host volumes.
  //
  // Signed distance (bohr, negative inside) to the isosurface of `field`: exact separable EDT
  // (feature transform) from sub-voxel seeds, then correction passes. Where no voxel crosses the
  // isovalue, +/- the grid's diagonal (outside / inside everywhere).
  virtual StatusOr<VolumePtr> make_signed_distance(const NodeVolume& field,
                                                   const DistanceTransformSettings& settings) = 0;
  // Transmittance in [0, 1] toward a directional light travelling along `light_direction`
  // (world), through `extinction` (per bohr), by one sweep of slices.
  virtual StatusOr<VolumePtr> make_transmittance(const NodeVolume& extinction,
                                                 Vec3f light_direction) = 0;
  // The field at a time between two frames of a series, warped so its nuclei follow the atoms
  // (kernels/field/motion_warp.h; FieldSeries::warp_plan makes the request), on `layout` (the
  // points of blend.dims). `frames_owner` owns the frames blend points into, and keeps them
  // unchanged while it lives: a backend may keep its copies of them until it is gone (null:
  // copied for this call only).
  virtual StatusOr<VolumePtr> make_warp_blend(const WarpBlend& blend, const VolumeLayout& layout,
                                              const std::shared_ptr<const void>& frames_owner) = 0;
  // The union of `primitives` voxelised on `layout` (`empty` where there are none).
  virtual StatusOr<VolumePtr> make_primitives(const VolumeLayout& layout,
                                              const std::vector<SdfPrimitive>& primitives,
                                              float empty) = 0;
  // a and b combined voxel by voxel.
  virtual StatusOr<VolumePtr> make_combination(SdfCombine op, float smoothness, const NodeVolume& a,
                                               const NodeVolume& b) = 0;
  // The transfer function's extinction of `shape` on the lighting grid `lit`, whose index steps
  // are `ratio` shape steps.
  virtual StatusOr<VolumePtr> make_extinction(const NodeVolume& shape, const VolumeLayout& lit,
                                              Vec3f ratio, const TransferFunctionParams& tf) = 0;
  // The stored gradient of the SDF `sdf` for the precomputed normal method
  // (kernels/render/stored_gradient.h): three volumes on its grid, the world gradient's x, y
  // and z, made where the SDF lies (resident on a device: no host copy).
  virtual StatusOr<std::array<VolumePtr, 3>> make_gradient(const NodeVolume& sdf) = 0;
  // The value range of each brick of `grid` over `volume` (kernels/render/value_bricks.h), x
  // fastest, into `ranges`: read where the volume is, so a resident volume is not brought back.
  virtual Status summarise_bricks(const NodeVolume& volume, const BrickGrid& grid,
                                  std::vector<ValueRange>& ranges) = 0;
  // `volume` where this backend computes: a resident copy on a device, the volume itself on the
  // CPU (or where it is already resident here).
  virtual StatusOr<VolumePtr> make_resident(const VolumePtr& volume) { return volume; }

  // The node operations of one evaluation (a time change's dirty chain) queued as one unit of
  // device work: those this thread calls between begin_node_batch() and the batch's submit().
  // On CUDA (BackendOptions::cuda_node_graph) their kernels are captured into one CUDA graph,
  // updated in place where the chain has the shape of one launched before, and launched at
  // submit(); the CPU runs each operation as it comes. On a device a batch holds the backend's
  // node operations for its thread (submit or drop it there): another thread's wait until it is
  // submitted or dropped. Its volumes may be read once submit() has returned (before, reading
  // one is an error); a batch dropped without submit() discards its work, and its volumes
  // report that they were never made (wait_ready, values).
  class NodeBatch {
   public:
    virtual ~NodeBatch() = default;
    virtual Status submit() = 0;
  };
  virtual StatusOr<std::unique_ptr<NodeBatch>> begin_node_batch();
  // How the batches' graphs were made: instantiated afresh, or updated from the last of their
  // shape (all zero where batches are not graphs).
  struct NodeGraphCounters {
    std::uint64_t launched = 0, instantiated = 0, updated = 0;
  };
  virtual NodeGraphCounters node_graph_counters() const { return {}; }

  // The device's memory, where the backend has a device (an error saying why not, otherwise).
  struct DeviceMemory {
    std::uint64_t used_bytes = 0, total_bytes = 0;
  };
  virtual StatusOr<DeviceMemory> device_memory() const {
    return unavailable("the " + std::string(backend_kind_name(kind())) + " backend has no device");
  }

  // Device time of the kernels of the last node operation, or of the last batch's graph, ms
  // (transfers excluded; waits for that work); negative where the backend does not measure it
  // (CPU).
  virtual double last_kernel_ms() const { return -1.0; }

  // The same operations from and to host vectors (tests, tools): each result is brought back.
  Status signed_distance(const VolumeLayout& layout, const std::vector<float>& field,
                         const DistanceTransformSettings& settings, std::vector<float>& sdf);
  Status light_transmittance(const VolumeLayout& layout, const std::vector<float>& extinction,
                             Vec3f light_direction, std::vector<float>& transmittance);
  Status warp_blend(const WarpBlend& blend, std::vector<float>& out);
  Status voxelise_primitives(const VolumeLayout& layout,
                             const std::vector<SdfPrimitive>& primitives, float empty,
                             std::vector<float>& out);
  Status combine_sdf(SdfCombine op, float smoothness, const std::vector<float>& a,
                     const std::vector<float>& b, std::vector<float>& out);
  Status extinction_volume(const VolumeLayout& shape_layout, const std::vector<float>& shape,
                           const VolumeLayout& lit, Vec3f ratio, const TransferFunctionParams& tf,
                           std::vector<float>& sigma);

  // Ray casts one image (kernels/render/ray_march.h per pixel) and fills the outputs `formats`
  // asks for (at least one); the others are left empty. Safe to call from several threads.
  virtual Status render(const RenderFrame& frame, const OutputFormats& formats,
                        RenderOutput& out) = 0;
};

// The kernels' view of a frame's volumes; data_of(volume) gives the pointer the backend reads
// (host memory, or the volume's device copy) and texture_of(volume) the texture object over it
// where the backend filters in hardware (0 where not).
template <typename Volumes = RenderVolumes, typename DataOf, typename TextureOf>
Volumes make_render_volumes(const RenderFrame& f, DataOf&& data_of, TextureOf&& texture_of,
                            const AtomPaint* atoms) {
  auto view = [&](const std::shared_ptr<const NodeVolume>& v) -> typename Volumes::View {
    if (!v) return {};
    return {data_of(*v), v->layout.dims, v->layout.geometry, texture_of(*v)};
  };
  Volumes r;
  r.geometry = view(f.geometry);
  r.colour = view(f.colour);
  r.overlay = view(f.overlay);
  r.lighting = view(f.lighting);
  r.lighting_on_geometry_grid =
      f.lighting && f.geometry && same_layout(f.lighting->layout, f.geometry->layout);
  for (int a = 0; a < 3; ++a) r.gradient[a] = view(f.gradient[a]);
  r.atoms = atoms;
  r.atom_count = static_cast<int>(f.atoms.size());
  return r;
}

// Largest image side a backend renders (8K).
inline constexpr int kMaxImageSide = 8192;
// Checks a frame before either backend renders it: required volumes present and consistent,
// image size and march parameters in range.
Status check_render_frame(const RenderFrame& frame);
Status check_output_formats(const OutputFormats& formats);
// Input checks of the node operations above, shared by both backends.
Status check_combine_sdf(const NodeVolume& a, const NodeVolume& b);
Status check_extinction_volume(const NodeVolume& shape, const VolumeLayout& lit, Vec3f ratio);

// A brick summary's grid against its volume (Backend::summarise_bricks).
Status check_brick_grid(const NodeVolume& volume, const BrickGrid& grid);
// Checks shared by every backend before it runs a distance transform or a light sweep.
Status check_volume(const NodeVolume& volume, const char* what);
struct LightSweep;
// Checks the input and plans the slice sweep for both backends: the sweep, and the extents na, nb
// of the two axes within a slice.
Status plan_light_transmittance(const NodeVolume& extinction, Vec3f light_direction,
                                LightSweep& sweep, int& na, int& nb);
// The grid's diagonal length, bohr: the distance reported where a field has no surface.
float grid_diagonal(const VolumeLayout& layout);

// The backends' log (logger "backend"), for the CUDA sources, which do not include spdlog.
void log_backend_info(const std::string& message);
void log_backend_warning(const std::string& message);

// Whether this build has the CUDA backend compiled in.
bool cuda_compiled();
// Number of usable CUDA devices (0 when not compiled or none present).
int cuda_device_count();

// How the CUDA backend launches (the CPU backend has no options).
enum class CpuPackets { kBest, kAvx2, kOff };

// The register caps the CUDA render kernel is built for (BackendOptions::cuda_render_min_blocks):
// 0, the compiler's own count, or registers for that many blocks of 128 threads an SM.
inline constexpr int kCudaRenderMinBlocksChoices[] = {0, 4, 6, 8};

struct BackendOptions {
  // A node batch's operations (Backend::begin_node_batch: the evaluator's chain after a time
  // change) captured as one CUDA graph and launched at submit, the executable updated in place
  // for a chain of a shape seen before; off, each operation's kernels are launched as it is
  // called, as outside a batch. Off by default because it is slower: the device cannot start
  // the chain until the host has captured all of it, where op by op the kernels run while the
  // host queues the next ones. H100 runs at 20cb73e measured the built-in scene's re-evaluation
  // at 0.478-0.507 ms wall with the graph (0.30 ms of it the graph's device time) against
  // 0.371-0.372 ms op by op (docs/gpu-results/2026-12-22-h100-20cb73e/; hvcast-bench sdf prints
  // both).
  bool cuda_node_graph = false;
  // The light sweep's slice kernels (one per slice, each waiting on the last) as one CUDA graph
  // instead of a launch per slice; off only to measure what the graph saves.
  bool cuda_graphs = true;
  // The light sweep's slices per launch, by tiles that make a halo of that many voxels again
  // in shared memory (kernels/cuda/light_sweep.cuh): the device waits on a launch only every
  // that many slices instead of at every slice. 0: a launch per slice (the baseline); at most 16.
  // A light along a grid axis takes four times as many (it needs no halo), and a launch takes
  // fewer where a block's shared memory would not hold them (plan_sweep_launch).
  int cuda_sweep_slices_per_launch = 8;
  // Each of the sweep's tile launches after the first starts while the one before it runs and
  // loads its extinction then (a programmatic dependent launch, sm_90 and later; earlier devices
  // launch as without it), waiting only to read that launch's last slice; off, each launch starts
  // when the one before has ended. On: an H100 run of 4128950 measured 0.69x (axis-aligned
  // light) and 0.75x (oblique) the kernel time of launches that wait (docs/gpu-results/).
  bool cuda_sweep_overlap = true;
  // 4:2:0 JPEG encoded on the GPU with nvJPEG, loaded at run time where the CUDA runtime has
  // it (core/backend/nvjpeg_library.h); off, or where it is missing, the caller encodes.
  bool cuda_jpeg = true;
  // Node volumes read through 3D textures with hardware trilinear filtering (8-bit weights)
  // instead of the software filter over global memory; see kernels/cuda/texture_filter.cuh.
  // On by default: the H200 run of 2026-12-17 measured 0.69x the software filter's kernel
  // time at the same RMSE against the reference (0.00447 vs 0.00446; docs/render.md).
  bool cuda_textures = true;
  // The textures' texels as 16-bit floats (11-bit significands: a value moves by at most 1/2048
  // of itself, beside the weights' 1/512 of a step) instead of 32-bit: half the device memory of
  // the texture arrays. No faster: an H100 run at 4128950 and at 1317ef0 measured 1.00x the
  // default's 720p kernel time (hvcast-bench render prints it beside the default), so off by
  // default. No effect without cuda_textures; the exact derivative still reads the 32-bit values
  // in memory.
  bool cuda_half_texels = false;
  // The render kernel's registers capped so that this many blocks of 128 threads fit an SM
  // (4, 6 or 8; kernels/cuda/render.cuh), or 0 for the compiler's own count (168 registers, 3
  // blocks). More warps hide the march's latency; fewer registers may spill. hvcast-bench render
  // measures each beside the default: on an H200, 6 (80 registers) took 0.88x the compiler's
  // kernel time at 720p and 0.93x at 1080p for the same image; 4 made no difference.
  int cuda_render_min_blocks = 6;  // one of kCudaRenderMinBlocksChoices
  // The distance transform's seeds and x pass in one kernel, a block per line over the line's
  // seeds (coalesced), instead of a seed kernel then the scan's thread per line (which strides by
  // a row); off only to measure it.
  bool cuda_edt_block_lines = true;
  // The distance transform's separable passes with this many threads per line (1 to 4), each
  // making the lower envelope of a part of it (kernels/sdf/distance_transform_1d.h); the same
  // distances whatever the count. 4: on an H100 at cd7418f the EDT of 256^3 took 1.500 ms
  // kernel time with 4 parts, 1.540 with 3, 1.528 with 2 and 1.656 with a thread per line
  // (hvcast-bench sdf prints each beside the default).
  int cuda_edt_line_parts = 4;
  // The CPU renderer's packets (core/backend/packet/): tiles of pixels in SIMD lanes, with the
  // best instruction set the CPU has (AVX-512, else AVX2), else one ray at a time. kAvx2 asks
  // for AVX2 even where AVX-512 exists, and kOff for one ray at a time: both only to measure
  // and test the paths.
  CpuPackets cpu_packets = CpuPackets::kBest;
  // The CUDA device this backend renders on (an ordinal, 0 first); a server with several GPUs
  // makes one backend per device (server/device_pool.h).
  int cuda_device = 0;
};

// kCpu: always. kCuda: an error when CUDA was not built or no device exists (never a silent
// switch). kAuto: CUDA where a device exists, else CPU, said once in the log.
StatusOr<std::unique_ptr<Backend>> make_backend(BackendKind requested,
                                                const BackendOptions& options = {});

std::unique_ptr<Backend> make_cpu_backend(const BackendOptions& options = {});
#if HVCAST_HAVE_CUDA
StatusOr<std::unique_ptr<Backend>> make_cuda_backend(const BackendOptions& options);
#endif

}  // namespace hvc
