#include <atomic>
#include <cmath>

#include "core/backend/backend.h"
#if HVCAST_HAVE_PACKETS
#include "core/backend/packet/packet_render.h"
#endif
#include "core/backend/thread_pool.h"
#include "kernels/field/sample_points.h"
#include "kernels/image/yuv420.h"
#include "kernels/lighting/light_sweep.h"
#include "kernels/render/stored_gradient.h"
#include "kernels/sdf/distance_transform_1d.h"

namespace hvc {
namespace {

// Rows first, first + stride, ... of the image; returns the samples taken. Compiled twice, for
// x86-64-v3 (AVX2, FMA) and for the baseline, the CPU picking at load time: the per-sample math
// is scalar, and FMA and the wider encodings alone save a share of its instructions.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((flatten, target_clones("arch=x86-64-v3", "default")))
#endif
std::uint64_t
render_rows(const RenderParams& rp, const RenderVolumes& volumes, int first, int stride,
            unsigned char* rgb8, float* rgb) {
  std::uint64_t samples = 0;
  for (int y = first; y < rp.camera.height; y += stride)
    for (int x = 0; x < rp.camera.width; ++x)
      samples += static_cast<std::uint64_t>(render_pixel_into(rp, volumes, x, y, rgb8, rgb));
  return samples;
}

// The packet renderer where this build has it (x86-64 with GCC; core/backend/packet/), else
// the rows one ray at a time.
#if HVCAST_HAVE_PACKETS
using simd::PacketIsa;
PacketIsa packet_isa(CpuPackets asked) {
  const PacketIsa best = simd::best_packet_isa();
  if (asked == CpuPackets::kOff) return PacketIsa::kNone;
  if (asked == CpuPackets::kAvx2 && best != PacketIsa::kNone) return PacketIsa::kAvx2;
  return best;
}
const char* isa_name(PacketIsa isa) { return simd::packet_isa_name(isa); }
bool packets_fit(const RenderVolumes& v) { return simd::packet_render_fits(v); }
std::uint64_t render_some_rows(PacketIsa isa, const RenderParams& rp, const RenderVolumes& v,
                               int first, int stride, unsigned char* rgb8, float* rgb) {
  if (isa == PacketIsa::kAvx512) return simd::render_tile_rows(rp, v, first, stride, rgb8, rgb);
  if (isa == PacketIsa::kAvx2) return simd::render_tile_rows_avx2(rp, v, first, stride, rgb8, rgb);
  return render_rows(rp, v, first, stride, rgb8, rgb);
}
#else
enum class PacketIsa { kNone };
PacketIsa packet_isa(CpuPackets) { return PacketIsa::kNone; }
const char* isa_name(PacketIsa) { return "none"; }
bool packets_fit(const RenderVolumes&) { return false; }
std::uint64_t render_some_rows(PacketIsa, const RenderParams& rp, const RenderVolumes& v, int first,
                               int stride, unsigned char* rgb8, float* rgb) {
  return render_rows(rp, v, first, stride, rgb8, rgb);
}
#endif

class CpuBackend final : public Backend {
 public:
  explicit CpuBackend(const BackendOptions& options) : packets_(packet_isa(options.cpu_packets)) {}

  BackendKind kind() const override { return BackendKind::kCpu; }
  std::string describe() const override {
    return "cpu (" + std::to_string(pool_.size()) + " threads" +
           (packets_ != PacketIsa::kNone ? std::string(", ") + isa_name(packets_) + " packets)"
                                         : std::string(")"));
  }

  Status sample_points(const std::vector<float>& volume, GridDims dims,
                       const std::vector<Vec3f>& points, std::vector<float>& out) override {
    if (volume.size() != dims.count()) return invalid_argument("volume size does not match dims");
    out.resize(points.size());
    pool_.parallel_for(static_cast<long long>(points.size()), [&](long long b, long long e) {
      for (long long i = b; i < e; ++i) {
        sample_point(volume.data(), dims, points.data(), out.data(), static_cast<int>(i));
      }
    });
    return ok_status();
  }

  Status summarise_bricks(const NodeVolume& volume, const BrickGrid& grid,
                          std::vector<ValueRange>& ranges) override {
    HVC_RETURN_IF_ERROR(check_brick_grid(volume, grid));
    ranges.resize(grid.bricks.count());
    const BrickRangeBody body{volume.values().data(), grid};
    for_each_voxel(grid.bricks, [&](int i, int j, int k) {
      ranges[voxel_index(grid.bricks, i, j, k)] = body(i, j, k);
    });
    return ok_status();
  }

  StatusOr<VolumePtr> make_signed_distance(const NodeVolume& input,
                                           const DistanceTransformSettings& settings) override {
    HVC_RETURN_IF_ERROR(check_volume(input, "distance transform input"));
    const VolumeLayout& layout = input.layout;
    const std::vector<float>& field = input.values();
    const GridDims d = layout.dims;
    const std::size_t n = d.count();
    std::vector<float> d2a(n), d2b(n);
    std::vector<int> fa(n), fb(n);
    std::vector<Vec3f> seeds(n);
    for_each_voxel(d, [&](int i, int j, int k) {
      seed_voxel(field.data(), d, layout.geometry, settings.seeds, i, j, k, d2a.data(), fa.data(),
                 seeds.data());
    });
    // Three separable passes: x (a -> b), y (b -> a), z (a -> b).
    float* d2[2] = {d2a.data(), d2b.data()};
    int* feat[2] = {fa.data(), fb.data()};
    for (int axis = 0; axis < 3; ++axis) {
      const int src = axis % 2, dst = 1 - src;
      const float spacing = length(layout.geometry.axes.col(axis));
      pool_.parallel_for(edt_line_count(axis, d), [&](long long b, long long e) {
        const auto per_line = static_cast<std::size_t>(d[axis]);
        std::vector<EnvelopeEntry> entries(per_line);
        const EnvelopeScratch scratch{entries.data()};
        for (long long line = b; line < e; ++line) {
          const EdtLine l = edt_line(axis, d, line);
          squared_distance_line(d2[src] + l.start, feat[src] + l.start, d2[dst] + l.start,
                                feat[dst] + l.start, l.stride, l.n, spacing, scratch);
        }
      });
    }
    int* current = fb.data();
    int* spare = fa.data();
    const float* seed_d2 = d2b.data();  // the z pass's: each voxel's nearest seed voxel
    const float band2 = correction_band_squared(settings, layout);
    for (int pass = 0; pass + 1 < settings.correction_passes; ++pass) {
      for_each_voxel(d, [&](int i, int j, int k) {
        correct_feature(current, spare, seeds.data(), seed_d2, band2, corrects_far(settings, pass),
                        d, layout.geometry, i, j, k);
      });
      std::swap(current, spare);
    }
    const float empty = grid_diagonal(layout);
    if (settings.correction_passes > 0) {  // the last pass gives the distances
      return volume_of(layout, [&](int i, int j, int k) {
        const std::size_t idx = voxel_index(d, i, j, k);
        return corrected_signed_distance(
            VolumeNeighbours{current, seeds.data(), d, i, j, k},
            within_correction_band(seed_d2[idx], band2),
            voxel_inside(field.data(), idx, settings.seeds),
            layout.geometry.world_from_index({float(i), float(j), float(k)}), empty);
      });
    }
    return volume_of(layout, [&](int i, int j, int k) {
      return signed_distance_from_feature(current, seeds.data(), field.data(), settings.seeds, d,
                                          layout.geometry, empty, i, j, k);
    });
  }

  StatusOr<VolumePtr> make_transmittance(const NodeVolume& input, Vec3f light_direction) override {
    LightSweep sweep;
    int na = 0, nb = 0;
    HVC_RETURN_IF_ERROR(plan_light_transmittance(input, light_direction, sweep, na, nb));
    const std::vector<float>& extinction = input.values();
    const GridDims d = input.layout.dims;
    std::vector<float> transmittance(d.count(), 1.0f);
    for (int s = 0, slice = sweep.first_slice; s < d[sweep.axis]; ++s, slice += sweep.step) {
      pool_.parallel_for(nb, [&](long long b0, long long b1) {
        for (long long b = b0; b < b1; ++b)
          for (int a = 0; a < na; ++a) {
            light_sweep_voxel(extinction.data(), transmittance.data(), d, sweep, slice, a,
                              static_cast<int>(b));
          }
      });
    }
    return VolumePtr(std::make_shared<NodeVolume>(input.layout, std::move(transmittance)));
  }

  StatusOr<VolumePtr> make_warp_blend(const WarpBlend& blend, const VolumeLayout& layout,
                                      const std::shared_ptr<const void>&) override {
    if (!(layout.dims == blend.dims)) return invalid_argument("warp: layout and blend differ");
    return volume_of(layout, [&](int i, int j, int k) {
      return static_cast<float>(warp_blend_value(blend, i, j, k));
    });
  }

  StatusOr<VolumePtr> make_primitives(const VolumeLayout& layout,
                                      const std::vector<SdfPrimitive>& primitives,
                                      float empty) override {
    return volume_of(layout, PrimitivesVoxel{layout.geometry, primitives.data(),
                                             static_cast<int>(primitives.size()), empty});
  }

  StatusOr<VolumePtr> make_combination(SdfCombine op, float smoothness, const NodeVolume& va,
                                       const NodeVolume& vb) override {
    HVC_RETURN_IF_ERROR(check_combine_sdf(va, vb));
    return volume_of(va.layout, CombineVoxel{op, smoothness, va.values().data(), vb.values().data(),
                                             va.layout.dims});
  }

  StatusOr<VolumePtr> make_extinction(const NodeVolume& shape, const VolumeLayout& lit, Vec3f ratio,
                                      const TransferFunctionParams& tf) override {
    HVC_RETURN_IF_ERROR(check_extinction_volume(shape, lit, ratio));
    return volume_of(lit, ExtinctionVoxel{shape.values().data(), shape.layout.dims, ratio, tf});
  }

  StatusOr<std::array<VolumePtr, 3>> make_gradient(const NodeVolume& sdf) override {
    HVC_RETURN_IF_ERROR(check_volume(sdf, "stored gradient input"));
    const GridDims d = sdf.layout.dims;
    const GradientVoxel body{sdf.values().data(), d, sdf.layout.geometry};
    std::array<std::vector<float>, 3> g;
    for (auto& v : g) v.resize(d.count());
    for_each_voxel(d, [&](int i, int j, int k) {  // one pass: the gradient once per voxel
      const Vec3f w = body(i, j, k);
      const std::size_t n = voxel_index(d, i, j, k);
      g[0][n] = w.x;
      g[1][n] = w.y;
      g[2][n] = w.z;
    });
    std::array<VolumePtr, 3> out;
    for (std::size_t a = 0; a < 3; ++a) {
      out[a] = std::make_shared<NodeVolume>(sdf.layout, std::move(g[a]));
    }
    return out;
  }

  Status render(const RenderFrame& frame, const OutputFormats& formats,
                RenderOutput& out) override {
    HVC_RETURN_IF_ERROR(check_output_formats(formats));
    HVC_RETURN_IF_ERROR(check_render_frame(frame));
    const RenderVolumes volumes = make_render_volumes(
        frame, [](const NodeVolume& v) { return v.values().data(); },
        [](const NodeVolume&) { return 0ull; }, frame.atoms.data());
    const RenderParams rp = with_render_terms(frame.params);
    const int w = rp.camera.width, h = rp.camera.height;
    out.width = w;
    out.height = h;
    // The 8-bit image is where the YUV planes come from, so it is drawn even when not returned.
    out.rgb8.resize(static_cast<std::size_t>(w) * h * 3);
    if (formats.rgb_float)
      out.rgb.resize(out.rgb8.size());
    else
      out.rgb.clear();
    float* rgb = formats.rgb_float ? out.rgb.data() : nullptr;
    // One item per four rows (a packet tile's height; one ray at a time, four rows strided over
    // the image), claimed one at a time: threads stay balanced where the molecule fills the
    // middle rows, and a batch frame yields to an interactive one within one item.
    const int items = (h + 3) / 4;
    std::atomic<std::uint64_t> samples{0};
    const PacketIsa packets = packets_fit(volumes) ? packets_ : PacketIsa::kNone;
    pool_.parallel_for(items,
                       [&](long long b, long long e) {
                         std::uint64_t local = 0;
                         for (long long p = b; p < e; ++p) {
                           local += render_some_rows(packets, rp, volumes, static_cast<int>(p),
                                                     items, out.rgb8.data(), rgb);
                         }
                         samples += local;
                       },
                       {.priority = frame.priority, .grain = 1});
    out.samples = samples.load();
    // No JPEG encoder here: a JPEG asked for comes back as planes for the caller to encode.
    out.jpeg.clear();
    if (formats.yuv420 || formats.jpeg_quality > 0) {
      const Yuv420Layout l = yuv420_layout(w, h);
      out.yuv420.resize(l.total_bytes());
      pool_.parallel_for(l.chroma_height,
                         [&](long long b, long long e) {
                           rgb_to_yuv420_rows(out.rgb8.data(), l, static_cast<int>(b),
                                              static_cast<int>(e), out.yuv420.data());
                         },
                         {.priority = frame.priority});
    } else {
      out.yuv420.clear();
    }
    if (!formats.rgb8) out.rgb8.clear();  // keeps its capacity for the next frame
    return ok_status();
  }

 private:
  // A host volume on `layout` whose voxel (i, j, k) is value(i, j, k), z slabs over the pool.
  template <typename Value>
  VolumePtr volume_of(const VolumeLayout& layout, Value&& value) {
    std::vector<float> out(layout.dims.count());
    for_each_voxel(layout.dims, [&](int i, int j, int k) {
      out[voxel_index(layout.dims, i, j, k)] = value(i, j, k);
    });
    return std::make_shared<NodeVolume>(layout, std::move(out));
  }
  // Runs fn(i, j, k) over the grid, z slabs spread over the pool.
  template <typename Fn>
  void for_each_voxel(GridDims d, Fn&& fn) {
    pool_.parallel_for(d.nz, [&](long long k0, long long k1) {
      for (long long k = k0; k < k1; ++k)
        for (int j = 0; j < d.ny; ++j)
          for (int i = 0; i < d.nx; ++i) fn(i, j, static_cast<int>(k));
    });
  }

  ThreadPool pool_;
  PacketIsa packets_;
};

}  // namespace

std::unique_ptr<Backend> make_cpu_backend(const BackendOptions& options) {
  return std::make_unique<CpuBackend>(options);
}

#if !HVCAST_HAVE_CUDA
int cuda_device_count() { return 0; }
#endif

}  // namespace hvc
