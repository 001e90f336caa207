// hvcast-bench: benchmarks that print figures (never timed tests).
//   hvcast-bench sdf [--backend cpu|cuda|auto] [--size N] [--repeat R]
// Signed distance transform of an N^3 field with a known surface (time and error), the lighting
// volume for axis-aligned and oblique light, and the built-in scene's re-evaluation after a time
// change. Times: median (min..max) of R runs; GPU kernel times exclude transfers and name the card.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "core/backend/backend.h"
#include "core/field/grid.h"
#include "core/field/volume_layout.h"
#include "core/scene/evaluator.h"
#include "core/tools/bench_util.h"
#include "core/util/numbers.h"
#include "kernels/lighting/light_sweep.h"
#include "kernels/sdf/sdf_primitives.h"

namespace {

constexpr const char* kUsage =
    "usage: hvcast-bench sdf [--backend cpu|cuda|auto] [--size N] [--repeat R]\n"
    "       hvcast-bench render [--backend cpu|cuda|auto] [--size WxH] [--repeat R]\n"
    "                           [--quality PRESET] [--time T] [--effects ea,shading,...]\n"
    "                           [--step VOXELS] [--padded N]\n"
    "       hvcast-bench audio\n"
    "       hvcast-bench series\n"
    "       hvcast-bench accuracy [--backend cpu|cuda|auto] [--quick] [--size WxH] [--repeat R]"
    " --out DIR\n";

using hvc::bench::now_ms;
using hvc::bench::summarise;
using hvc::bench::Timing;

// Runs fn R times; wall times, and kernel times where the backend reports them.
std::pair<Timing, Timing> time_runs(int repeat, hvc::Backend& b,
                                    const std::function<hvc::Status()>& fn) {
  std::vector<double> wall, kernel;
  for (int r = 0; r < repeat; ++r) {
    const double t0 = now_ms();
    const hvc::Status s = fn();
    if (!s.ok()) {
      std::fprintf(stderr, "hvcast-bench: %s\n", s.to_string().c_str());
      std::exit(1);
    }
    wall.push_back(now_ms() - t0);
    kernel.push_back(b.last_kernel_ms());
  }
  return {summarise(wall), summarise(kernel)};
}

void print_row(const char* what, const std::pair<Timing, Timing>& t, const std::string& extra) {
  std::printf("%-34s wall %9.3f ms (%.3f..%.3f)", what, t.first.median, t.first.min, t.first.max);
  if (t.second.median >= 0)
    std::printf("  kernels %8.3f ms (%.3f..%.3f)", t.second.median, t.second.min, t.second.max);
  std::printf("  %s\n", extra.c_str());
}

// The largest absolute difference between two volumes' values (a schedule against the default).
double largest_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double most = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
    most = std::max(most, double(std::fabs(a[i] - b[i])));
  return most;
}

// The baselines of a CUDA run, measured in the same run (null elsewhere): `loop`, the light sweep
// launched slice by slice and the distance transform's x pass by the envelope scan;
// `slice_graph`, the light sweep as one CUDA graph of a launch per slice (before the tiles);
// and `node_graph`, another schedule: a time change's node operations captured as one CUDA graph.
struct Baselines {
  hvc::Backend* loop = nullptr;
  hvc::Backend* slice_graph = nullptr;
  hvc::Backend* node_graph = nullptr;
};

int bench_sdf(hvc::Backend& backend, Baselines baselines, int n, int repeat) {
  hvc::Backend* loop = baselines.loop;
  const float h = 8.0f / static_cast<float>(n);
  const hvc::Grid g = *hvc::Grid::create({n, n, n}, {-4, -4, -4}, {h, 0, 0}, {0, h, 0}, {0, 0, h});
  const hvc::VolumeLayout l = hvc::volume_layout(g);
  const hvc::Vec3f c{0.137f, -0.071f, 0.043f};
  std::vector<float> field(l.dims.count()), exact(l.dims.count());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const hvc::Vec3f p = l.geometry.world_from_index({float(i), float(j), float(k)});
        const std::size_t idx = hvc::voxel_index(l.dims, i, j, k);
        exact[idx] = hvc::sdf_sphere(p, c, 2.5f);
        field[idx] = 1e-3f * std::exp(-2.0f * exact[idx]);  // exponential decay like a density
      }
  std::printf(
      "== signed distance transform, %d^3 (%zu voxels), sphere r = 2.5 bohr, spacing %.4f bohr, "
      "%s\n",
      n, l.dims.count(), h, backend.describe().c_str());
  // Each node operation two ways: device to device (the input resident where the backend
  // computes, the result left there and waited for: what the evaluator's chain does), and
  // through host copies (uploaded, computed, brought back: what every call did before volumes
  // stayed on the device), the baseline in the same run. On the CPU the two are one path.
  const auto field_volume = std::make_shared<const hvc::NodeVolume>(l, field);
  auto resident_field = backend.make_resident(field_volume);
  if (!resident_field.ok()) {
    std::fprintf(stderr, "hvcast-bench: %s\n", resident_field.status().to_string().c_str());
    return 1;
  }
  // Runs `op` and waits for its result; `host` also brings the values back.
  auto run_op = [](const std::function<hvc::StatusOr<hvc::VolumePtr>()>& op, bool host,
                   hvc::VolumePtr& out) -> hvc::Status {
    HVC_ASSIGN_OR_RETURN(out, op());
    if (host) (void)out->values();
    return out->wait_ready();
  };
  const bool device = backend.kind() == hvc::BackendKind::kCuda;
  // Error against the exact distance, in voxels: within two voxels of the surface (what
  // rendering and skipping lean on most), within eight, and over the whole grid.
  auto errors = [&](const std::vector<float>& sdf, double band) {
    double sum = 0, worst = 0, over = 0;
    int count = 0;
    for (std::size_t i = 0; i < sdf.size(); ++i) {
      if (std::fabs(exact[i]) > band * h) continue;
      const double e = (sdf[i] - exact[i]) / h;
      sum += std::fabs(e);
      worst = std::max(worst, std::fabs(e));
      over = std::max(over, e);
      ++count;
    }
    return std::array<double, 3>{sum / std::max(count, 1), worst, over};
  };
  auto error_text = [&](const std::vector<float>& sdf) {
    const auto e2 = errors(sdf, 2), e8 = errors(sdf, 8), all = errors(sdf, 1e30);
    char text[200];
    std::snprintf(text, sizeof text,
                  "error mean %.4f max %.4f (2 voxels, largest overestimate %.4f), mean %.4f max "
                  "%.4f (8 voxels), mean %.4f max %.4f (all, largest overestimate %.4f)",
                  e2[0], e2[1], e2[2], e8[0], e8[1], all[0], all[1], all[2]);
    return std::string(text);
  };
  auto correction_text = [](const hvc::DistanceTransformSettings& s) {
    char text[80];
    if (s.correction_passes == 0) return std::string("no correction pass");
    if (s.correction_band_voxels > 0) {
      const int far = std::clamp(s.far_correction_passes, 1, s.correction_passes);
      std::snprintf(text, sizeof text, "%d correction pass%s within %g voxels%s",
                    s.correction_passes, s.correction_passes == 1 ? "" : "es",
                    s.correction_band_voxels,
                    far < s.correction_passes ? (far == 1 ? ", 1 beyond" : ", fewer beyond") : "");
    } else {
      std::snprintf(text, sizeof text, "%d correction pass%s everywhere", s.correction_passes,
                    s.correction_passes == 1 ? "" : "es");
    }
    return std::string(text);
  };
  for (const bool subvoxel : {true, false}) {
    hvc::DistanceTransformSettings s;
    s.seeds.isovalue = 1e-3f;
    s.seeds.subvoxel = subvoxel;
    hvc::VolumePtr result;
    const auto t = time_runs(repeat, backend, [&] {
      return run_op([&] { return backend.make_signed_distance(**resident_field, s); }, false,
                    result);
    });
    const std::vector<float>& sdf = result->values();
    print_row(subvoxel ? "EDT, sub-voxel seeds" : "EDT, binary mask (voxel seeds)", t,
              correction_text(s) + ": " + error_text(sdf));
    if (subvoxel) {
      // What accuracy costs in time: the corrections over the 26 neighbours everywhere (the
      // default before the band), in a narrower and a wider band, fewer of them.
      std::vector<hvc::DistanceTransformSettings> variants(6, s);
      variants[0].correction_band_voxels = 0;
      variants[1].correction_band_voxels = 4;
      variants[2].correction_band_voxels = 16;
      variants[3].correction_passes = 1;
      variants[4].correction_passes = 0;
      // Beyond the band one pass where the default makes two (or two where it makes one).
      variants[5].far_correction_passes = s.far_correction_passes >= 2 ? 1 : 2;
      for (const hvc::DistanceTransformSettings& other : variants) {
        hvc::VolumePtr made;
        const auto tp = time_runs(repeat, backend, [&] {
          return run_op([&] { return backend.make_signed_distance(**resident_field, other); },
                        false, made);
        });
        print_row("EDT, sub-voxel seeds", tp,
                  correction_text(other) + ": " + error_text(made->values()));
      }
    }
    if (device && subvoxel) {
      hvc::VolumePtr copied;
      const auto th = time_runs(repeat, backend, [&] {
        return run_op([&] { return backend.make_signed_distance(*field_volume, s); }, true, copied);
      });
      print_row("EDT, sub-voxel seeds", th, "through host copies (baseline)");
    }
    if (loop != nullptr && subvoxel) {
      hvc::VolumePtr baseline;
      const auto tb = time_runs(repeat, *loop, [&] {
        return run_op([&] { return loop->make_signed_distance(*field_volume, s); }, true, baseline);
      });
      char extra[120];
      std::snprintf(
          extra, sizeof extra,
          "x pass by the envelope scan, host copies (baseline); largest difference %.3g bohr",
          largest_difference(sdf, baseline->values()));
      print_row("EDT, sub-voxel seeds", tb, extra);
    }
    // The separable passes with a thread per line, or more parts a line, than the default.
    for (int parts = 1; device && subvoxel && parts <= 4; ++parts) {
      if (parts == hvc::BackendOptions{}.cuda_edt_line_parts) continue;
      auto other = hvc::make_backend(hvc::BackendKind::kCuda, {.cuda_edt_line_parts = parts});
      auto own_field = other.ok() ? (*other)->make_resident(field_volume)
                                  : hvc::StatusOr<hvc::VolumePtr>(other.status());
      if (own_field.ok()) {
        hvc::VolumePtr made;
        const auto tw = time_runs(repeat, **other, [&] {
          return run_op([&] { return (*other)->make_signed_distance(**own_field, s); }, false,
                        made);
        });
        char extra[140];
        std::snprintf(extra, sizeof extra,
                      "separable passes in %d part%s a line (another schedule); largest "
                      "difference %.3g bohr",
                      parts, parts == 1 ? "" : "s", largest_difference(sdf, made->values()));
        print_row("EDT, sub-voxel seeds", tw, extra);
      }
    }
  }
  std::printf("== lighting volume, %d^3\n", n);
  std::vector<float> sigma(l.dims.count());
  for (std::size_t i = 0; i < sigma.size(); ++i) sigma[i] = exact[i] < 0 ? 2.0f : 0.0f;
  const auto sigma_volume = std::make_shared<const hvc::NodeVolume>(l, sigma);
  for (const auto& [name, dir] :
       {std::pair<const char*, hvc::Vec3f>{"sweep, axis-aligned light", {0, 0, 1}},
        {"sweep, oblique light", {0.4f, -0.5f, 0.77f}}}) {
    hvc::VolumePtr made;
    const auto sweep = [&](hvc::Backend& b, bool host) {
      auto input =
          host ? hvc::StatusOr<hvc::VolumePtr>(sigma_volume) : b.make_resident(sigma_volume);
      if (!input.ok()) std::exit(1);
      return time_runs(repeat, b, [&] {
        return run_op([&] { return b.make_transmittance(**input, dir); }, host, made);
      });
    };
    hvc::LightSweep planned;
    if (!hvc::plan_light_sweep(l.geometry, l.dims, dir, planned)) std::exit(1);
    char tiles[96];
    std::snprintf(
        tiles, sizeof tiles, "tiles of %d slices per launch, one CUDA graph, device to device",
        hvc::plan_sweep_launch(planned, hvc::BackendOptions{}.cuda_sweep_slices_per_launch).slices);
    print_row(name, sweep(backend, false), device ? tiles : "");
    if (!device) continue;
    const std::vector<float> tiled = made->values();
    print_row(name, sweep(backend, true), "tiles, one CUDA graph, host copies (baseline)");
    // The same values whatever the schedule: each voxel reads only the slice before it.
    auto differs = [&] {
      char text[120];
      std::snprintf(text, sizeof text, "; largest difference from the tiles %.3g",
                    largest_difference(tiled, made->values()));
      return std::string(text);
    };
    // The tile launches overlapping the one before (a programmatic dependent launch) or not,
    // whichever the default is not.
    const bool overlap = !hvc::BackendOptions{}.cuda_sweep_overlap;
    if (auto other = hvc::make_backend(hvc::BackendKind::kCuda, {.cuda_sweep_overlap = overlap});
        other.ok()) {
      print_row(name, sweep(**other, false),
                std::string(overlap ? "tiles, each launch overlapping the one before"
                                    : "tiles, each launch starting when the one before ends") +
                    " (another schedule)" + differs());
    }
    // Other slice counts per launch, to show the default's place: more slices mean fewer
    // launches but, for a light that leans, larger halos made again.
    for (int asked : {4, 12, 16}) {
      auto other =
          hvc::make_backend(hvc::BackendKind::kCuda, {.cuda_sweep_slices_per_launch = asked});
      if (!other.ok()) continue;
      const auto t = sweep(**other, false);
      char text[96];
      std::snprintf(text, sizeof text, "tiles of %d slices per launch (another schedule)",
                    hvc::plan_sweep_launch(planned, asked).slices);
      print_row(name, t, text + differs());
    }
    if (baselines.slice_graph != nullptr) {
      const auto t = sweep(*baselines.slice_graph, false);
      print_row(name, t, "a launch per slice, one CUDA graph (baseline)" + differs());
    }
    if (loop != nullptr) {
      const auto t = sweep(*loop, false);
      print_row(name, t, "a launch per slice (baseline)" + differs());
    }
  }
  // Re-evaluation of the built-in scene after a time change.
  auto scene = hvc::load_builtin_scene("hcn-hnc");
  if (!scene.ok()) {
    std::fprintf(stderr, "hvcast-bench: %s\n", scene.status().to_string().c_str());
    return 1;
  }
  auto shared = std::make_shared<const hvc::Scene>(std::move(scene).value());
  const hvc::GridDims d = shared->series->grid().dims;
  std::printf("== built-in scene hcn-hnc (%dx%dx%d), all effects, after a time change\n", d.nx,
              d.ny, d.nz);
  // Each change evaluated, then waited for (the work done, not only queued); the kernel time is
  // the batch's graph's, where it is one. At least 20 changes: each takes about a millisecond.
  const int changes = std::max(repeat, 20);
  auto reevaluate = [&](hvc::Backend& b, const char* what) {
    hvc::SceneEvaluator ev(shared, b);
    std::vector<double> wall, kernel, queued;
    for (int r = 0; r <= changes; ++r) {
      hvc::EvalRequest req;
      req.time = 0.05 + 0.9 * r / (changes + 1.0);
      req.effects = hvc::bench::all_effects();
      const double t0 = now_ms();
      auto evaluated = ev.evaluate(req);
      const double returned = now_ms() - t0;
      if (!evaluated.ok()) {
        std::fprintf(stderr, "hvcast-bench: %s\n", evaluated.status().to_string().c_str());
        return false;
      }
      for (const auto& [node, volume] : evaluated->volumes)
        if (!volume->wait_ready().ok()) return false;
      if (r == 0) continue;  // the first loads the frames and instantiates the graph
      wall.push_back(now_ms() - t0);
      queued.push_back(returned);
      kernel.push_back(b.node_graph_counters().launched > 0 ? b.last_kernel_ms() : -1.0);
    }
    const hvc::Backend::NodeGraphCounters graphs = b.node_graph_counters();
    char text[160];
    std::snprintf(text, sizeof text, "%zu node evaluations per change, queued in %.3f ms",
                  static_cast<std::size_t>(ev.counters().evaluations / (changes + 1)),
                  summarise(queued).median);
    std::string extra = text;
    if (graphs.launched > 0) {
      std::snprintf(text, sizeof text, "; %llu graphs: %llu instantiated, %llu updated",
                    static_cast<unsigned long long>(graphs.launched),
                    static_cast<unsigned long long>(graphs.instantiated),
                    static_cast<unsigned long long>(graphs.updated));
      extra += text;
    }
    print_row(what, {summarise(wall), summarise(kernel)}, extra);
    return true;
  };
  if (!reevaluate(backend, "re-evaluation")) return 1;
  if (baselines.node_graph != nullptr &&
      !reevaluate(*baselines.node_graph, "re-evaluation, one CUDA graph")) {
    return 1;
  }
  return 0;
}

}  // namespace

namespace hvc::bench {
int bench_render(int argc, char** argv);
int bench_audio(int argc, char** argv);
int bench_accuracy(int argc, char** argv);
int bench_series(int argc, char** argv);
}  // namespace hvc::bench

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "render") == 0) return hvc::bench::bench_render(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "audio") == 0) return hvc::bench::bench_audio(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "series") == 0) return hvc::bench::bench_series(argc, argv);
  if (argc >= 2 && std::strcmp(argv[1], "accuracy") == 0) {
    return hvc::bench::bench_accuracy(argc, argv);
  }
  if (argc < 2 || std::strcmp(argv[1], "sdf") != 0) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  hvc::BackendKind kind = hvc::BackendKind::kAuto;
  int size = 128, repeat = 5;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (a == "--backend" && v) {
      auto k = hvc::parse_backend_kind(v);
      if (!k.ok()) {
        std::fprintf(stderr, "hvcast-bench: --backend: %s\n", k.status().message().c_str());
        return 2;
      }
      kind = *k;
      ++i;
    } else if ((a == "--size" || a == "--repeat") && v) {
      const auto n = hvc::parse_integer(v);
      if (!n || *n < (a == "--size" ? 8 : 1) || *n > 1024) {
        std::fprintf(stderr, "hvcast-bench: %s needs an integer in [%d, 1024]\n", a.c_str(),
                     a == "--size" ? 8 : 1);
        return 2;
      }
      (a == "--size" ? size : repeat) = static_cast<int>(*n);
      ++i;
    } else {
      std::fprintf(stderr, "hvcast-bench: unknown argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  auto backend = hvc::make_backend(kind);
  if (!backend.ok()) {
    std::fprintf(stderr, "hvcast-bench: %s\n", backend.status().message().c_str());
    return 1;
  }
  std::unique_ptr<hvc::Backend> loop, slice_graph, node_graph;
  if ((*backend)->kind() == hvc::BackendKind::kCuda) {
    auto b = hvc::make_backend(
        hvc::BackendKind::kCuda,
        {.cuda_graphs = false, .cuda_sweep_slices_per_launch = 0, .cuda_edt_block_lines = false});
    if (b.ok()) loop = std::move(b).value();
    auto g = hvc::make_backend(hvc::BackendKind::kCuda, {.cuda_sweep_slices_per_launch = 0});
    if (g.ok()) slice_graph = std::move(g).value();
    auto o = hvc::make_backend(hvc::BackendKind::kCuda, {.cuda_node_graph = true});
    if (o.ok()) node_graph = std::move(o).value();
  }
  return bench_sdf(**backend, {loop.get(), slice_graph.get(), node_graph.get()}, size, repeat);
}
