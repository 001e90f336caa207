// hvcast-bench render: the built-in scene with all its effects (single scattering, shading,
// highlight, overlay) at one size, SDF skipping against a plain fixed-step marcher at the same
// step (same early termination), both measured against the reference preset on the same
// backend in the same run. Prints time per frame (median, min..max), samples per pixel,
// achieved trilinear samples per second and the image error of each.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/field/volume_layout.h"
#include "core/render/renderer.h"
#include "core/render/value_bricks.h"
#include "core/series/field_series.h"
#include "core/tools/bench_util.h"
#include "core/util/cli_args.h"

namespace hvc::bench {
namespace {

struct RenderBenchOptions {
  BackendKind backend = BackendKind::kAuto;
  ImageSize size{0, 0};
  int repeat = 0;
  QualityPreset quality = QualityPreset::kInteractive;
  double time = 0.5;
  std::string effects;     // "" = the scene's; else a list of ea|ss, shading, highlight, overlay
  double step_voxels = 0;  // > 0 overrides the preset's step
  int padded = 0;          // > 0: the scene resampled onto a padded N^3 grid (sparse volume)
};

// "ea,shading": the optical model and the effects that are on; the rest off.
Status parse_effects(std::string_view text, hvcast::v1::Effects& fx) {
  fx = {};
  fx.set_optical_model(hvcast::v1::Effects::EMISSION_ABSORPTION);
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (item == "ea") {
      fx.set_optical_model(hvcast::v1::Effects::EMISSION_ABSORPTION);
    } else if (item == "ss") {
      fx.set_optical_model(hvcast::v1::Effects::SINGLE_SCATTERING);
    } else if (item == "shading") {
      fx.set_shading(true);
    } else if (item == "highlight") {
      fx.set_isosurface_highlight(true);
    } else if (item == "overlay") {
      fx.set_balls_and_sticks(true);
    } else {
      return invalid_argument("--effects: unknown effect '" + std::string(item) +
                              "' (ea, ss, shading, highlight, overlay)");
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return ok_status();
}

double rmse(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += double(a[i] - b[i]) * double(a[i] - b[i]);
  return std::sqrt(s / double(a.size()));
}

struct Measured {
  Timing wall, kernel, wait, unstage;
  double samples_per_pixel = 0, rmse = 0;
};

Measured measure(SceneRenderer& renderer, RenderRequest r, const std::vector<float>& reference,
                 int repeat) {
  Measured m;
  r.outputs.rgb_float = true;
  auto first = renderer.render(r);
  exit_on_error(first.status(), "render");
  m.rmse = rmse(first->pixels.rgb, reference);
  m.samples_per_pixel = double(first->pixels.samples) / (double(r.width) * r.height);
  r.outputs.rgb_float = false;
  std::vector<double> wall, kernel, wait, unstage;
  // Into one image whose buffers every frame reuses, as the server's pooled frames do: a new
  // 6 MB image per frame would add its page faults (1.7 ms on this 2-core machine) to the time.
  RenderedImage img;
  for (int i = 0; i < repeat; ++i) {
    exit_on_error(renderer.render_into(r, img), "render");
    wall.push_back(img.render_ms);
    if (img.kernel_ms >= 0) kernel.push_back(img.kernel_ms);
    wait.push_back(img.pixels.wait_ms);
    unstage.push_back(img.pixels.unstage_ms);
  }
  m.wall = summarise(wall);
  m.kernel = summarise(kernel);
  m.wait = summarise(wait);
  m.unstage = summarise(unstage);
  return m;
}

void print(const char* name, const Measured& m, double pixels) {
  std::printf("%-28s wall %8.3f ms (%.3f..%.3f)", name, m.wall.median, m.wall.min, m.wall.max);
  const double ms = m.kernel.median > 0 ? m.kernel.median : m.wall.median;
  if (m.kernel.median > 0) {
    std::printf("  kernel %7.3f ms (%.3f..%.3f)", m.kernel.median, m.kernel.min, m.kernel.max);
  }
  std::printf("  %6.1f samples/px  %7.2f G samples/s  RMSE %.5f  %.1f fps\n", m.samples_per_pixel,
              m.samples_per_pixel * pixels / (ms * 1e6), m.rmse, 1000.0 / m.wall.median);
  if (m.kernel.median > 0) {  // where a device render's wall time goes on the host (medians)
    std::printf("%-28s   waiting for the device %.3f ms, copying out %.3f ms, the rest %.3f ms\n",
                "", m.wait.median, m.unstage.median,
                m.wall.median - m.wait.median - m.unstage.median);
  }
}

Status parse(int argc, char** argv, RenderBenchOptions& o) {
  ArgCursor args(argc, argv, 2);
  while (!args.done()) {
    const std::string flag(args.flag());
    HVC_ASSIGN_OR_RETURN(const std::string_view v, args.value());
    if (flag == "--backend") {
      HVC_ASSIGN_OR_RETURN(o.backend, parse_backend_kind(v));
    } else if (flag == "--size") {
      HVC_ASSIGN_OR_RETURN(o.size, parse_size_arg(flag, v));
    } else if (flag == "--repeat") {
      HVC_ASSIGN_OR_RETURN(const long long n, parse_integer_arg(flag, v, 1, 10000));
      o.repeat = static_cast<int>(n);
    } else if (flag == "--quality") {
      HVC_ASSIGN_OR_RETURN(o.quality, parse_quality(v));
    } else if (flag == "--time") {
      HVC_ASSIGN_OR_RETURN(o.time, parse_number_arg(flag, v));
    } else if (flag == "--effects") {
      hvcast::v1::Effects fx;
      HVC_RETURN_IF_ERROR(parse_effects(v, fx));
      o.effects = v;
    } else if (flag == "--step") {
      HVC_ASSIGN_OR_RETURN(o.step_voxels, parse_number_arg(flag, v));
    } else if (flag == "--padded") {
      HVC_ASSIGN_OR_RETURN(const long long n, parse_integer_arg(flag, v, 16, 512));
      o.padded = static_cast<int>(n);
    } else {
      return invalid_argument("unknown option '" + flag + "'");
    }
  }
  return ok_status();
}

// The built-in scene at time t on a cube grid of n^3 points spanning twice the built-in grid's
// largest side, centred on it: the molecule fills about a tenth of the box, as in a cube file
// written with a wide margin, and most of every ray crosses empty space. Values beyond the
// built-in grid are its border values (density far below the isovalue). One frame.
std::shared_ptr<const Scene> padded_scene(const Scene& builtin, double t, int n) {
  const Grid& g = builtin.series->grid();
  Vec3d lo = g.origin(), hi = g.origin();
  for (int c = 0; c < 8; ++c) {
    const Vec3d p = g.world_from_voxel(c & 1 ? g.dims.nx - 1 : 0, c & 2 ? g.dims.ny - 1 : 0,
                                       c & 4 ? g.dims.nz - 1 : 0);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  }
  const Vec3d centre = (lo + hi) * 0.5;
  const double side = 2.0 * std::max(hi.x - lo.x, std::max(hi.y - lo.y, hi.z - lo.z));
  const double h = side / (n - 1);
  auto grid = Grid::create({n, n, n}, centre - Vec3d{side, side, side} * 0.5, {h, 0, 0}, {0, h, 0},
                           {0, 0, h});
  exit_on_error(grid.status(), "padded grid");
  auto density = builtin.series->density_at(t);
  auto esp = builtin.series->esp_at(t);
  auto atoms = builtin.series->atoms_at(t);
  exit_on_error(density.status(), "density");
  exit_on_error(esp.status(), "esp");
  exit_on_error(atoms.status(), "atoms");
  SeriesFrame frame;
  frame.name = frame.label = "padded";
  frame.atoms = *atoms;
  for (auto [from, to] : {std::pair{&*density, &frame.density}, std::pair{&*esp, &frame.esp}}) {
    to->grid = *grid;
    to->name = from->name;
    to->values.resize(grid->dims.count());
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
          to->at(i, j, k) = from->sample_world(grid->world_from_voxel(i, j, k));
  }
  std::vector<SeriesFrame> frames;
  frames.push_back(std::move(frame));
  auto series = FieldSeries::create(std::move(frames));
  exit_on_error(series.status(), "padded series");
  auto scene =
      compile_scene(builtin.spec, std::make_shared<const FieldSeries>(std::move(series).value()));
  exit_on_error(scene.status(), "padded scene");
  return std::make_shared<const Scene>(std::move(scene).value());
}

}  // namespace

int bench_render(int argc, char** argv) {
  RenderBenchOptions o;
  const Status parsed = parse(argc, argv, o);
  if (!parsed.ok()) {
    std::fprintf(stderr, "hvcast-bench render: %s\n", parsed.message().c_str());
    return 2;
  }
  auto backend = make_backend(o.backend);
  exit_on_error(backend.status(), "backend");
  const bool gpu = (*backend)->kind() == BackendKind::kCuda;
  if (o.size.width == 0) o.size = gpu ? ImageSize{1920, 1080} : ImageSize{640, 480};
  if (o.repeat == 0) o.repeat = gpu ? 50 : 5;
  auto scene = load_builtin_scene("hcn-hnc");
  exit_on_error(scene.status(), "scene");
  auto shared = std::make_shared<const Scene>(std::move(scene).value());
  // The camera frames the molecule (the built-in grid) either way.
  const CameraSpec camera = framing_camera(volume_layout(shared->series->grid()));
  std::string scene_name = "built-in scene hcn-hnc";
  if (o.padded > 0) {
    shared = padded_scene(*shared, o.time, o.padded);
    const Grid& g = shared->series->grid();
    scene_name = "built-in scene hcn-hnc padded onto " + std::to_string(g.dims.nx) + "^3 (" +
                 std::to_string(g.axis(0).x).substr(0, 5) + " bohr spacing)";
  }
  SceneRenderer renderer(shared, **backend);

  RenderRequest r;
  r.time = o.padded > 0 ? 0.0 : o.time;  // the padded series holds the one frame at o.time
  r.width = o.size.width;
  r.height = o.size.height;
  r.camera = camera;
  r.quality = QualityPreset::kReference;
  r.outputs.rgb_float = true;
  std::string effects_name = "all effects";
  r.effects = all_effects();
  if (!o.effects.empty()) {
    hvcast::v1::Effects fx;
    exit_on_error(parse_effects(o.effects, fx), "--effects");
    r.effects = fx;
    effects_name = "effects " + o.effects;
  }
  const double t0 = now_ms();
  auto reference = renderer.render(r);
  exit_on_error(reference.status(), "reference render");
  const double reference_ms = now_ms() - t0;

  const double pixels = double(r.width) * r.height;
  std::printf("== render, %s t=%.2f, %dx%d, %s, %s, %s preset\n", scene_name.c_str(), o.time,
              r.width, r.height, (*backend)->describe().c_str(), effects_name.c_str(),
              quality_name(o.quality));
  std::printf("reference (step 1/16 voxel, no skipping) took %.1f ms, %.1f samples/px\n",
              reference_ms, double(reference->pixels.samples) / pixels);
  QualitySettings q = quality_settings(o.quality);
  if (o.step_voxels > 0) q.step_voxels = static_cast<float>(o.step_voxels);
  exit_on_error(check_quality_settings(q), "--step");
  r.settings = q;
  const Measured skipping = measure(renderer, r, reference->pixels.rgb, o.repeat);
  q.skip_empty = false;
  r.settings = q;
  const Measured plain = measure(renderer, r, reference->pixels.rgb, o.repeat);
  print("SDF skipping", skipping, pixels);
  print("plain fixed-step marching", plain, pixels);
  const double a = plain.kernel.median > 0 ? plain.kernel.median : plain.wall.median;
  const double b = skipping.kernel.median > 0 ? skipping.kernel.median : skipping.wall.median;
  std::printf("speed-up of SDF skipping: %.2fx at RMSE %.5f vs %.5f (step %.3g voxel)\n", a / b,
              skipping.rmse, plain.rmse, q.step_voxels);
  {
    // What the band and overlay boxes cost: their brick summary, made once per geometry volume
    // (the renderer keeps it while the volume lives), and the per-frame box query.
    auto frame = renderer.prepare(r);
    exit_on_error(frame.status(), "prepare");
    const double b0 = now_ms();
    const StatusOr<BrickRanges> summary = summarise_bricks(**backend, *frame->geometry);
    exit_on_error(summary.status(), "brick summary");
    const BrickRanges& bricks = *summary;
    const double b1 = now_ms();
    (void)index_box_where(bricks, -1.0f, 1.0f);
    const double b2 = now_ms();
    std::printf(
        "band box: brick summary %.2f ms once per volume (%zu bricks of %d^3 cells), "
        "query %.3f ms per frame\n",
        b1 - b0, bricks.grid.bricks.count(), bricks.grid.size, b2 - b1);
    if (gpu) {
      // The baseline: the volume brought back and summarised on the CPU, as before the device
      // summarised it.
      const double h0 = now_ms();
      const NodeVolume host(*frame->geometry);
      const double h1 = now_ms();
      const auto cpu = make_cpu_backend();
      exit_on_error(summarise_bricks(*cpu, host, bricks.grid.size).status(), "host summary");
      const double h2 = now_ms();
      std::printf(
          "band box through the host: copy back %.2f ms + CPU summary %.2f ms = %.2f ms "
          "(%.1fx the device's)\n",
          h1 - h0, h2 - h1, h2 - h0, (h2 - h0) / std::max(b1 - b0, 1e-6));
    }
  }
  if (!gpu && (*backend)->describe().find("packets") != std::string::npos) {
    // The same frames one ray at a time, and with AVX2 packets where the best is AVX-512: what
    // the CPU's packets save.
    q.skip_empty = true;
    r.settings = q;
    for (CpuPackets path : {CpuPackets::kAvx2, CpuPackets::kOff}) {
      BackendOptions options;
      options.cpu_packets = path;
      const auto other = make_cpu_backend(options);
      if (other->describe() == (*backend)->describe()) continue;
      SceneRenderer other_renderer(shared, *other);
      const Measured m = measure(other_renderer, r, reference->pixels.rgb, o.repeat);
      const bool one_ray = path == CpuPackets::kOff;
      print(one_ray ? "SDF skipping, one ray a time" : "SDF skipping, AVX2 packets", m, pixels);
      std::printf("%s: %.2fx the time of %s at RMSE %.5f vs %.5f\n",
                  one_ray ? "one ray at a time" : "AVX2 packets",
                  m.wall.median / skipping.wall.median, (*backend)->describe().c_str(), m.rmse,
                  skipping.rmse);
    }
  }
  if (gpu) {
    // The same frames through the software filter (float weights over global memory), against
    // the default hardware-filtered textures: what the texture unit's 8-bit weights cost in
    // error, and what they save in time.
    const auto software_backend = make_software_filter_cuda_backend();
    SceneRenderer software_renderer(shared, *software_backend);
    q.skip_empty = true;
    r.settings = q;
    const Measured software = measure(software_renderer, r, reference->pixels.rgb, o.repeat);
    print("SDF skipping, software filter", software, pixels);
    const double c = software.kernel.median > 0 ? software.kernel.median : software.wall.median;
    std::printf(
        "hardware-filtered textures (default): %.2fx the software filter's time at RMSE %.5f vs "
        "%.5f\n",
        b / c, skipping.rmse, software.rmse);
    // A variant of the CUDA backend beside the default, with the same frames: its time as a
    // ratio of the default's kernel time, and its error.
    auto variant = [&](const char* name, const BackendOptions& options) {
      const auto other = make_cuda_variant(options, name);
      SceneRenderer other_renderer(shared, *other);
      const Measured m = measure(other_renderer, r, reference->pixels.rgb, o.repeat);
      print(name, m, pixels);
      std::printf("%s: %.2fx the default's kernel time at RMSE %.5f vs %.5f\n", name + 14,
                  m.kernel.median / std::max(skipping.kernel.median, 1e-9), m.rmse, skipping.rmse);
    };
    // The texels' width flipped from the default: 16-bit texels (half the texture memory, for
    // what error and time).
    const BackendOptions defaults;
    BackendOptions half = defaults;
    half.cuda_half_texels = !defaults.cuda_half_texels;
    variant(half.cuda_half_texels ? "SDF skipping, 16-bit texels" : "SDF skipping, 32-bit texels",
            half);
    // Registers against occupancy: the render kernel with the compiler's own register count and
    // capped for 4, 6 and 8 blocks an SM, beside the default (the same image expected).
    for (int blocks : kCudaRenderMinBlocksChoices) {
      if (blocks == defaults.cuda_render_min_blocks) continue;
      BackendOptions capped;
      capped.cuda_render_min_blocks = blocks;
      char name[64];
      if (blocks == 0) {
        std::snprintf(name, sizeof name, "SDF skipping, compiler's registers");
      } else {
        std::snprintf(name, sizeof name, "SDF skipping, regs for %d blocks/SM", blocks);
      }
      variant(name, capped);
    }
  }
  return 0;
}

}  // namespace hvc::bench
