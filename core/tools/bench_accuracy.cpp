// hvcast-bench accuracy: what accuracy costs in time. Each knob that trades one for the other is
// moved alone from the interactive preset (0.75-voxel step pre-integrated, trilinear-derivative
// normals, termination 0.05, 0.01-voxel overlay epsilon), then the presets themselves; every image
// is compared with a reference the tool renders first (the CPU backend at the reference preset:
// step 1/16 voxel, no skipping, central-difference normals, near-zero termination). Audio knobs are
// measured against the exact pitch. Writes DIR/accuracy.md (a table), DIR/accuracy.csv (a row per
// setting, the knob first) and DIR/accuracy.svg (error against time, the Pareto front marked).
//   hvcast-bench accuracy [--backend cpu|cuda|auto] [--quick] [--size WxH] [--repeat R] --out DIR
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/audio/opus_codec.h"
#include "core/audio/pitch_estimate.h"
#include "core/field/volume_layout.h"
#include "core/image/image_io.h"
#include "core/render/renderer.h"
#include "core/tools/bench_util.h"
#include "core/util/cli_args.h"
#include "kernels/image/yuv420.h"

namespace hvc::bench {
namespace {

struct Row {
  std::string knob, setting;
  Timing time;                               // ms
  double rmse = 0, psnr = 0, max_error = 0;  // image error in [0, 1] units
  double extra = 0;                          // knob-specific (bytes, cents, samples per pixel)
  std::string extra_name;
  bool image = true;   // on the error-time plot
  double banding = 0;  // RMS of the error averaged over 3x3 pixels: rings, not noise
};

struct Error {
  double rmse = 0, psnr = 0, max = 0;
  double banding = 0;
};

// The banding metric: the error image averaged over each 3x3 neighbourhood, then its RMS. The
// step's rings are bands several pixels wide and survive the average; the jitter's interleaved
// gradient noise averages out within 3x3 pixels by design. So a method that trades rings for
// noise shows it here, where the RMSE alone would not.
double banding_error(const std::vector<float>& a, const std::vector<float>& ref, int width) {
  const int height = static_cast<int>(a.size() / 3) / width;
  double s = 0;
  long n = 0;
  for (int y = 1; y + 1 < height; ++y)
    for (int x = 1; x + 1 < width; ++x)
      for (int c = 0; c < 3; ++c) {
        double mean = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const std::size_t i = (std::size_t(y + dy) * width + (x + dx)) * 3 + c;
            mean += double(a[i]) - double(ref[i]);
          }
        mean /= 9.0;
        s += mean * mean;
        ++n;
      }
  return n > 0 ? std::sqrt(s / double(n)) : 0.0;
}

// width: the image's, for the banding metric (0: not measured).
Error image_error(const std::vector<float>& a, const std::vector<float>& ref, int width = 0) {
  Error e;
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = double(a[i]) - double(ref[i]);
    s += d * d;
    e.max = std::max(e.max, std::fabs(d));
  }
  e.rmse = std::sqrt(s / double(a.size()));
  e.psnr = e.rmse > 0 ? 20.0 * std::log10(1.0 / e.rmse) : 99.0;
  if (width > 0) e.banding = banding_error(a, ref, width);
  return e;
}

struct Context {
  Backend* backend;
  std::shared_ptr<const Scene> scene;
  RenderRequest base;  // the camera, size and time every image shares
  std::vector<float> reference;
  int repeat = 5;
  std::vector<Row> rows;
};

// Renders r `repeat` times on `renderer` (after a warm-up that evaluates the scene) and records
// the ray-casting time (kernel time on CUDA) and the error against the reference.
Row measure(Context& c, SceneRenderer& renderer, RenderRequest r, const std::string& knob,
            const std::string& setting) {
  r.outputs.rgb_float = true;
  auto first = renderer.render(r);
  exit_on_error(first.status(), (knob + " " + setting).c_str());
  const Error e = image_error(first->pixels.rgb, c.reference, r.width);
  r.outputs.rgb_float = false;
  std::vector<double> ms;
  for (int i = 0; i < c.repeat; ++i) {
    auto img = renderer.render(r);
    exit_on_error(img.status(), knob.c_str());
    ms.push_back(img->kernel_ms >= 0 ? img->kernel_ms : img->render_ms);
  }
  Row row{knob, setting, summarise(ms), e.rmse, e.psnr, e.max, 0, "", true};
  row.extra = double(first->pixels.samples) / (double(r.width) * r.height);
  row.extra_name = "samples/px";
  row.banding = e.banding;
  return row;
}

void knob(Context& c, const std::string& name, const std::string& setting,
          const std::function<void(QualitySettings&)>& edit) {
  SceneRenderer renderer(c.scene, *c.backend);
  RenderRequest r = c.base;
  QualitySettings q = quality_settings(QualityPreset::kInteractive);
  edit(q);
  r.settings = q;
  c.rows.push_back(measure(c, renderer, r, name, setting));
}

// A scene variant (SDF seeding, lighting resolution, grid resolution): its evaluation time is the
// knob's cost, so the time column holds evaluation + ray casting after a time change.
void scene_knob(Context& c, const std::string& name, const std::string& setting,
                const std::function<void(hvcast::v1::Scene&)>& edit,
                std::shared_ptr<const FieldSeries> series = nullptr) {
  hvcast::v1::Scene spec = c.scene->spec;
  edit(spec);
  auto compiled = compile_scene(spec, series ? series : c.scene->series);
  exit_on_error(compiled.status(), name.c_str());
  auto variant = std::make_shared<const Scene>(std::move(compiled).value());
  std::vector<double> ms;
  Error e;
  double spp = 0;
  for (int i = 0; i <= c.repeat; ++i) {
    SceneRenderer renderer(variant, *c.backend);  // fresh: nothing cached
    RenderRequest r = c.base;
    r.quality = QualityPreset::kInteractive;
    r.outputs.rgb_float = i == 0;
    auto img = renderer.render(r);
    exit_on_error(img.status(), name.c_str());
    if (i == 0) {
      e = image_error(img->pixels.rgb, c.reference, r.width);
      spp = double(img->pixels.samples) / (double(r.width) * r.height);
      continue;
    }
    ms.push_back(img->evaluate_ms + (img->kernel_ms >= 0 ? img->kernel_ms : img->render_ms));
  }
  c.rows.push_back(
      {name, setting, summarise(ms), e.rmse, e.psnr, e.max, spp, "samples/px", true, e.banding});
}

// Every `factor`-th grid point of each frame: the same fields on a coarser grid.
std::shared_ptr<const FieldSeries> coarser_series(const FieldSeries& s, int factor) {
  std::vector<SeriesFrame> frames;
  for (int f = 0; f < s.frame_count(); ++f) {
    const SeriesFrame& in = s.frame(f);
    SeriesFrame out = in;
    const Grid& g = in.density.grid;
    const GridDims d{(g.dims.nx - 1) / factor + 1, (g.dims.ny - 1) / factor + 1,
                     (g.dims.nz - 1) / factor + 1};
    auto grid = Grid::create(d, g.origin(), g.axis(0) * double(factor), g.axis(1) * double(factor),
                             g.axis(2) * double(factor));
    exit_on_error(grid.status(), "coarser grid");
    for (ScalarField* field : {&out.density, &out.esp}) {
      const ScalarField& src = field == &out.density ? in.density : in.esp;
      field->grid = *grid;
      field->values.assign(d.count(), 0.0);
      for (int k = 0; k < d.nz; ++k)
        for (int j = 0; j < d.ny; ++j)
          for (int i = 0; i < d.nx; ++i) {
            field->values[voxel_index(d, i, j, k)] =
                src.values[voxel_index(g.dims, i * factor, j * factor, k * factor)];
          }
    }
    frames.push_back(std::move(out));
  }
  auto series = FieldSeries::create(std::move(frames));
  exit_on_error(series.status(), "coarser series");
  return std::make_shared<const FieldSeries>(std::move(series).value());
}

// Between two frames there is no computed field to compare with, so the series leaves the frame
// nearest the base time out and makes it from its neighbours: the error against the same render
// of the real frame is the interpolation's alone. The time is evaluation + ray casting after a
// time change (fresh renderers, nothing cached).
void time_interpolation_knobs(Context& c) {
  const FieldSeries& s = *c.scene->series;
  int left_out = 1;
  for (int f = 1; f + 1 < s.frame_count(); ++f) {
    if (std::fabs(s.time_of_frame(f) - c.base.time) <
        std::fabs(s.time_of_frame(left_out) - c.base.time))
      left_out = f;
  }
  std::vector<SeriesFrame> kept;
  for (int f = 0; f < s.frame_count(); ++f)
    if (f != left_out) kept.push_back(s.frame(f));
  SeriesOptions as_they_are;  // aligned and on one grid already
  as_they_are.align_frames = false;
  auto without = FieldSeries::create(std::move(kept), as_they_are);
  exit_on_error(without.status(), "series without a frame");
  auto series = std::make_shared<const FieldSeries>(std::move(without).value());
  RenderRequest r = c.base;
  r.time = s.time_of_frame(left_out);
  r.quality = QualityPreset::kInteractive;
  r.outputs.rgb_float = true;
  SceneRenderer truth_renderer(c.scene, *c.backend);
  auto truth = truth_renderer.render(r);
  exit_on_error(truth.status(), "the left-out frame");
  const std::string knob = "time interpolation (" + s.frame(left_out).name + " left out)";
  const std::pair<hvcast::v1::Scene::TimeInterpolation, const char*> settings[] = {
      {hvcast::v1::Scene::CROSSFADE, "crossfade (baseline)"},
      {hvcast::v1::Scene::MOTION_COMPENSATED_LINEAR, "motion-compensated, trilinear"},
      {hvcast::v1::Scene::MOTION_COMPENSATED, "motion-compensated, tricubic (scene)"}};
  for (const auto& [how, name] : settings) {
    hvcast::v1::Scene spec = c.scene->spec;
    spec.set_time_interpolation(how);
    auto compiled = compile_scene(spec, series);
    exit_on_error(compiled.status(), name);
    auto variant = std::make_shared<const Scene>(std::move(compiled).value());
    std::vector<double> ms;
    Error e;
    for (int i = 0; i <= c.repeat; ++i) {
      SceneRenderer renderer(variant, *c.backend);
      RenderRequest q = r;
      q.outputs.rgb_float = i == 0;
      auto img = renderer.render(q);
      exit_on_error(img.status(), name);
      if (i == 0) {
        e = image_error(img->pixels.rgb, truth->pixels.rgb, q.width);
        continue;
      }
      ms.push_back(img->evaluate_ms + (img->kernel_ms >= 0 ? img->kernel_ms : img->render_ms));
    }
    c.rows.push_back({knob, name, summarise(ms), e.rmse, e.psnr, e.max, 0, "", true, e.banding});
  }
}

// IEEE half precision, round to nearest even (what a half-float volume would hold).
float round_to_half(float v) {
  if (!std::isfinite(v)) return v;
  const float a = std::fabs(v);
  if (a >= 65520.0f) return std::copysign(INFINITY, v);
  if (a < 5.96e-8f) return std::copysign(0.0f, v);
  int e = 0;
  std::frexp(a, &e);  // a = m 2^e, m in [0.5, 1)
  const int exponent = std::max(e - 1, -14);
  const float quantum = std::ldexp(1.0f, exponent - 10);
  return std::copysign(std::nearbyint(a / quantum) * quantum, v);
}

void storage_precision(Context& c) {
  SceneRenderer renderer(c.scene, *c.backend);
  RenderRequest r = c.base;
  r.quality = QualityPreset::kInteractive;
  auto frame = renderer.prepare(r);
  exit_on_error(frame.status(), "prepare");
  for (bool half : {false, true}) {
    RenderFrame f = *frame;
    if (half) {
      for (auto* v : {&f.geometry, &f.colour, &f.overlay, &f.lighting}) {
        if (!*v) continue;
        auto copy = std::make_shared<NodeVolume>(**v);
        for (float& x : copy->mutable_values()) x = round_to_half(x);
        *v = copy;
      }
    }
    RenderOutput out;
    exit_on_error(c.backend->render(f, {.rgb8 = true, .rgb_float = true}, out), "render");
    const Error e = image_error(out.rgb, c.reference, out.width);
    std::vector<double> ms;
    for (int i = 0; i < c.repeat; ++i) {
      const double t0 = now_ms();
      exit_on_error(c.backend->render(f, {}, out), "render");
      ms.push_back(out.kernel_ms >= 0 ? out.kernel_ms : now_ms() - t0);
    }
    const double spp = double(out.samples) / (double(out.width) * out.height);
    c.rows.push_back({"storage precision", half ? "half (values rounded)" : "float", summarise(ms),
                      e.rmse, e.psnr, e.max, spp, "samples/px", true, e.banding});
  }
}

void jpeg_knobs(Context& c, const RenderOutput& image) {
  std::vector<float> exact(image.rgb8.size());
  for (std::size_t i = 0; i < exact.size(); ++i) exact[i] = image.rgb8[i] / 255.0f;
  JpegEncoder encoder;
  auto measure = [&](const std::string& setting,
                     const std::function<Status(std::vector<std::uint8_t>&)>& encode) {
    std::vector<std::uint8_t> bytes;
    std::vector<double> ms;
    for (int i = 0; i < std::max(c.repeat, 3); ++i) {
      const double t0 = now_ms();
      exit_on_error(encode(bytes), "jpeg");
      ms.push_back(now_ms() - t0);
    }
    auto decoded = decode_jpeg(bytes.data(), bytes.size());
    exit_on_error(decoded.status(), "jpeg decode");
    std::vector<float> back(decoded->pixels.size());
    for (std::size_t i = 0; i < back.size(); ++i) back[i] = decoded->pixels[i] / 255.0f;
    const Error e = image_error(back, exact, image.width);
    c.rows.push_back({"jpeg", setting, summarise(ms), e.rmse, e.psnr, e.max, double(bytes.size()),
                      "bytes", false, e.banding});
  };
  for (ChromaSubsampling sub : {ChromaSubsampling::k420, ChromaSubsampling::k444}) {
    for (int q : {50, 75, 90, 95}) {
      measure(
          "q" + std::to_string(q) + (sub == ChromaSubsampling::k420 ? " 4:2:0" : " 4:4:4"),
          [&](std::vector<std::uint8_t>& bytes) {
            return encoder.encode(image.rgb8.data(), image.width, image.height, {q, sub}, bytes);
          });
    }
  }
  // What the server does with 4:2:0 frames: the backend converts, the encoder skips colour
  // conversion and downsampling. (Planes made here on the host, as the CPU backend makes them.)
  const Yuv420Layout l = yuv420_layout(image.width, image.height);
  std::vector<std::uint8_t> planes(l.total_bytes());
  rgb_to_yuv420_rows(image.rgb8.data(), l, 0, l.chroma_height, planes.data());
  measure("q90 4:2:0 from YUV planes", [&](std::vector<std::uint8_t>& bytes) {
    return encoder.encode_yuv420(planes.data(), image.width, image.height, 90, bytes);
  });
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

void audio_knobs(Context& c, bool quick) {
  const std::vector<double> pitches =
      quick ? std::vector<double>{110.3, 440.7, 1500.5}
            : std::vector<double>{82.4, 110.3, 220.0, 440.7, 880.2, 1500.5, 2000.0};
  for (auto m : {FractionalDelayMethod::kLinear, FractionalDelayMethod::kLagrange3,
                 FractionalDelayMethod::kAllpass}) {
    double worst = 0;
    double cpu = 0, audio_s = 0;
    for (double f : pitches) {
      SoundParams p = c.scene->sound;
      p.method = m;
      p.decay_seconds = 10;
      StringVoice v(p);
      v.set_pitch(f);
      v.pluck();
      std::vector<float> y(48000);
      const double t0 = cpu_seconds();
      v.render(y.data(), int(y.size()));
      cpu += cpu_seconds() - t0;
      audio_s += 1.0;
      worst = std::max(worst, std::fabs(cents(estimate_f0(y, 48000, f, 4800), f)));
    }
    const char* name = m == FractionalDelayMethod::kLinear
                           ? "linear"
                           : (m == FractionalDelayMethod::kLagrange3 ? "lagrange3" : "allpass");
    const double us_per_s = 1e6 * cpu / audio_s;
    c.rows.push_back({"audio fractional delay",
                      name,
                      {us_per_s, us_per_s, us_per_s},
                      0,
                      0,
                      0,
                      worst,
                      "max |cents|",
                      false});
  }
}

std::vector<bool> pareto(const std::vector<Row>& rows) {
  std::vector<bool> front(rows.size(), false);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].image) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < rows.size() && !dominated; ++j) {
      if (i == j || !rows[j].image) continue;
      dominated = rows[j].time.median <= rows[i].time.median && rows[j].rmse <= rows[i].rmse &&
                  (rows[j].time.median < rows[i].time.median || rows[j].rmse < rows[i].rmse);
    }
    front[i] = !dominated;
  }
  return front;
}

void write_svg(const std::string& path, const std::vector<Row>& rows, const std::string& title) {
  const auto front = pareto(rows);
  double tmin = 1e30, tmax = 0, emin = 1e30, emax = 0;
  for (const Row& r : rows) {
    if (!r.image) continue;
    tmin = std::min(tmin, r.time.median);
    tmax = std::max(tmax, r.time.median);
    emin = std::min(emin, std::max(r.rmse, 1e-5));
    emax = std::max(emax, std::max(r.rmse, 1e-5));
  }
  const double W = 900, H = 560, L = 80, R = 250, T = 40, B = 60;
  auto x = [&](double t) {
    return L + (std::log10(t) - std::log10(tmin * 0.8)) /
                   (std::log10(tmax * 1.25) - std::log10(tmin * 0.8)) * (W - L - R);
  };
  auto y = [&](double e) {
    e = std::max(e, 1e-5);
    return T + (std::log10(emax * 1.5) - std::log10(e)) /
                   (std::log10(emax * 1.5) - std::log10(emin * 0.6)) * (H - T - B);
  };
  std::ofstream f(path);
  f << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='11'>\n<rect width='100%' height='100%' "
       "fill='white'/>\n";
  f << "<text x='" << L << "' y='20' font-size='14'>" << title << "</text>\n";
  f << "<line x1='" << L << "' y1='" << H - B << "' x2='" << W - R << "' y2='" << H - B
    << "' stroke='black'/><line x1='" << L << "' y1='" << T << "' x2='" << L << "' y2='" << H - B
    << "' stroke='black'/>\n";
  f << "<text x='" << (L + W - R) / 2 << "' y='" << H - 20
    << "' text-anchor='middle'>time per frame, ms (log)</text>\n";
  f << "<text x='20' y='" << (T + H - B) / 2 << "' transform='rotate(-90 20 " << (T + H - B) / 2
    << ")' text-anchor='middle'>image RMSE against the reference (log)</text>\n";
  for (double t : {0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0, 300.0, 1000.0, 3000.0}) {
    if (t < tmin * 0.8 || t > tmax * 1.25) continue;
    f << "<text x='" << x(t) << "' y='" << H - B + 15 << "' text-anchor='middle'>" << t
      << "</text>\n";
  }
  for (double e : {1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1}) {
    if (e < emin * 0.6 || e > emax * 1.5) continue;
    f << "<text x='" << L - 5 << "' y='" << y(e) + 4 << "' text-anchor='end'>" << e << "</text>\n";
  }
  // The front as a line, points coloured by knob.
  std::vector<std::size_t> on;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (front[i]) on.push_back(i);
  std::sort(on.begin(), on.end(), [&](std::size_t a, std::size_t b) {
    return rows[a].time.median < rows[b].time.median;
  });
  f << "<polyline fill='none' stroke='#d33' stroke-width='1.5' points='";
  for (std::size_t i : on) f << x(rows[i].time.median) << "," << y(rows[i].rmse) << " ";
  f << "'/>\n";
  const char* palette[] = {"#1f77b4", "#2ca02c", "#9467bd", "#8c564b", "#e377c2",
                           "#7f7f7f", "#bcbd22", "#17becf", "#ff7f0e", "#000000"};
  std::vector<std::string> knobs;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    if (!r.image) continue;
    auto it = std::find(knobs.begin(), knobs.end(), r.knob);
    if (it == knobs.end()) knobs.push_back(r.knob);
    const std::size_t k =
        static_cast<std::size_t>(std::find(knobs.begin(), knobs.end(), r.knob) - knobs.begin());
    f << "<circle cx='" << x(r.time.median) << "' cy='" << y(r.rmse) << "' r='"
      << (front[i] ? 5 : 3.5) << "' fill='" << palette[k % 10] << "'"
      << (front[i] ? " stroke='#d33' stroke-width='2'" : "") << "><title>" << r.knob << ": "
      << r.setting << "</title></circle>\n";
  }
  for (std::size_t k = 0; k < knobs.size(); ++k) {
    f << "<circle cx='" << W - R + 20 << "' cy='" << T + 16 * k << "' r='4' fill='"
      << palette[k % 10] << "'/><text x='" << W - R + 30 << "' y='" << T + 16 * k + 4 << "'>"
      << knobs[k] << "</text>\n";
  }
  f << "<text x='" << W - R + 20 << "' y='" << T + 16 * knobs.size() + 12
    << "' fill='#d33'>red ring and line: Pareto front</text>\n</svg>\n";
}

}  // namespace

int bench_accuracy(int argc, char** argv) {
  BackendKind kind = BackendKind::kAuto;
  bool quick = false;
  std::string out_dir;
  ImageSize size{0, 0};
  int repeat = 0;
  ArgCursor args(argc, argv, 2);
  while (!args.done()) {
    const std::string flag(args.flag());
    if (flag == "--quick") {
      quick = true;
      args.skip();
      continue;
    }
    auto v = args.value();
    exit_on_error(v.status(), "arguments");
    if (flag == "--backend") {
      auto k = parse_backend_kind(*v);
      exit_on_error(k.status(), "--backend");
      kind = *k;
    } else if (flag == "--out") {
      out_dir = *v;
    } else if (flag == "--size") {
      auto s = parse_size_arg(flag, *v);
      exit_on_error(s.status(), "--size");
      size = *s;
    } else if (flag == "--repeat") {
      auto n = parse_integer_arg(flag, *v, 1, 1000);
      exit_on_error(n.status(), "--repeat");
      repeat = static_cast<int>(*n);
    } else {
      exit_on_error(invalid_argument("unknown option '" + flag + "'"), "arguments");
    }
  }
  if (out_dir.empty()) {
    std::fprintf(stderr, "hvcast-bench accuracy: --out DIR is required\n");
    return 2;
  }
  std::filesystem::create_directories(out_dir);
  auto backend = make_backend(kind);
  exit_on_error(backend.status(), "backend");
  const bool gpu = (*backend)->kind() == BackendKind::kCuda;
  if (size.width == 0)
    size = quick ? ImageSize{160, 120} : (gpu ? ImageSize{1920, 1080} : ImageSize{640, 480});
  if (repeat == 0) repeat = quick ? 2 : (gpu ? 20 : 5);
  auto loaded = load_builtin_scene("hcn-hnc");
  exit_on_error(loaded.status(), "scene");
  Context c;
  c.backend = backend->get();
  c.scene = std::make_shared<const Scene>(std::move(loaded).value());
  c.repeat = repeat;
  c.base.time = 0.6;  // the transition state: the most structured frame
  c.base.width = size.width;
  c.base.height = size.height;
  c.base.camera = framing_camera(volume_layout(c.scene->series->grid()));
  c.base.effects = all_effects();
  // The reference: always the CPU backend, at the reference preset.
  auto cpu = make_cpu_backend();
  {
    SceneRenderer reference(c.scene, *cpu);
    RenderRequest r = c.base;
    r.quality = QualityPreset::kReference;
    r.outputs.rgb_float = true;
    std::fprintf(stderr, "rendering the reference on the CPU (%dx%d)...\n", size.width,
                 size.height);
    auto img = reference.render(r);
    exit_on_error(img.status(), "reference");
    c.reference = img->pixels.rgb;
  }
  std::fprintf(stderr, "measuring on %s...\n", (*backend)->describe().c_str());
  const std::vector<float> steps = quick ? std::vector<float>{2, 1, 0.5f, 0.25f}
                                         : std::vector<float>{2, 1, 0.75f, 0.5f, 0.25f, 0.125f};
  for (float s : steps) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g voxel", s);
    knob(c, "ray-march step", buf, [s](QualitySettings& q) { q.step_voxels = s; });
  }
  knob(c, "opacity correction", "off (alpha = sigma dt)",
       [](QualitySettings& q) { q.opacity_correction = false; });
  knob(c, "opacity correction", "off, step 2 voxel", [](QualitySettings& q) {
    q.opacity_correction = false;
    q.step_voxels = 2;
  });
  knob(c, "empty-space skipping", "off", [](QualitySettings& q) { q.skip_empty = false; });
  // The rings a fixed step draws (the banding column) and the two cures, each against the plain
  // march at the same step: each ray's start jittered, and the transfer function pre-integrated
  // over each segment (the draft and interactive presets' choice), with and without the jitter.
  struct RingCure {
    const char* knob;
    const char* setting;
    bool jitter, preintegrate;
  };
  const RingCure cures[] = {{"ray jitter", "off (fixed start)", false, false},
                            {"ray jitter", "interleaved gradient", true, false},
                            {"TF pre-integration", "pre-integrated, fixed start", false, true},
                            {"TF pre-integration", "pre-integrated and jittered", true, true}};
  for (float s : {0.75f, 1.0f, 2.0f}) {
    for (const RingCure& cure : cures) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s, step %g voxel", cure.setting, s);
      knob(c, cure.knob, buf, [s, cure](QualitySettings& q) {
        q.jitter = cure.jitter;
        q.preintegrate = cure.preintegrate;
        q.step_voxels = s;
      });
    }
  }
  for (float m : {0.0f, 0.25f, 1.0f}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "margin %g voxel", m);
    knob(c, "skip band margin", buf, [m](QualitySettings& q) { q.skip_margin_voxels = m; });
  }
  for (float e : {0.05f, 0.2f, 0.5f}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g voxel", e);
    knob(c, "sphere-tracing epsilon", buf, [e](QualitySettings& q) { q.trace_epsilon_voxels = e; });
  }
  knob(c, "gradient", "central differences",
       [](QualitySettings& q) { q.gradient = GradientMethod::kCentralDifference; });
  knob(c, "gradient", "precomputed (stored central differences)",
       [](QualitySettings& q) { q.gradient = GradientMethod::kPrecomputed; });
  knob(c, "gradient", "central differences, step 0.5 voxel", [](QualitySettings& q) {
    q.gradient = GradientMethod::kCentralDifference;
    q.step_voxels = 0.5f;
  });
  for (float t : {0.01f, 0.1f}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", t);
    knob(c, "early termination", buf, [t](QualitySettings& q) { q.termination = t; });
  }
  scene_knob(c, "SDF construction", "sub-voxel seeds (scene)", [](hvcast::v1::Scene&) {});
  scene_knob(c, "SDF construction", "binary-mask EDT (voxel seeds)", [](hvcast::v1::Scene& s) {
    for (auto& n : *s.mutable_nodes())
      if (n.has_distance_transform())
        n.mutable_distance_transform()->set_seeding(hvcast::v1::DistanceTransform::VOXEL);
  });
  for (double scale : {0.5, 0.25}) {
    scene_knob(c, "lighting volume resolution", "scale " + std::to_string(scale).substr(0, 4),
               [scale](hvcast::v1::Scene& s) {
                 for (auto& n : *s.mutable_nodes())
                   if (n.has_lighting_volume())
                     n.mutable_lighting_volume()->set_resolution_scale(scale);
               });
  }
  scene_knob(
      c, "grid resolution", "0.5 bohr (every 2nd point)", [](hvcast::v1::Scene&) {},
      coarser_series(*c.scene->series, 2));
  time_interpolation_knobs(c);
  storage_precision(c);
  if (gpu) {
    // The interactive preset read through the software filter (float weights); the default
    // hardware-filtered textures' row is "ray-march step 0.75 voxel".
    const auto software_backend = make_software_filter_cuda_backend();
    SceneRenderer renderer(c.scene, *software_backend);
    RenderRequest r = c.base;
    r.settings = quality_settings(QualityPreset::kInteractive);
    c.rows.push_back(
        measure(c, renderer, r, "volume filtering", "software filter (float weights)"));
    // Half storage as the kernels read it: textures of 16-bit texels (the rows above round the
    // values but read them as floats).
    BackendOptions half_options;
    half_options.cuda_half_texels = true;
    const auto half_backend = make_cuda_variant(half_options, "CUDA backend of 16-bit texels");
    SceneRenderer half_renderer(c.scene, *half_backend);
    c.rows.push_back(
        measure(c, half_renderer, r, "storage precision", "half texels (16-bit CUDA textures)"));
  }
  for (QualityPreset p :
       {QualityPreset::kDraft, QualityPreset::kInteractive, QualityPreset::kFinal}) {
    SceneRenderer renderer(c.scene, *c.backend);
    RenderRequest r = c.base;
    r.quality = p;
    c.rows.push_back(measure(c, renderer, r, "preset", quality_name(p)));
  }
  {
    SceneRenderer renderer(c.scene, *c.backend);
    RenderRequest r = c.base;
    r.quality = QualityPreset::kFinal;
    auto img = renderer.render(r);
    exit_on_error(img.status(), "jpeg source");
    jpeg_knobs(c, img->pixels);
  }
  audio_knobs(c, quick);

  // Outputs.
  const auto front = pareto(c.rows);
  std::ofstream csv(out_dir + "/accuracy.csv");
  csv << "knob,setting,time_median_ms,time_min_ms,time_max_ms,rmse,psnr_db,max_error,banding,"
         "extra,extra_unit,pareto\n";
  std::ofstream md(out_dir + "/accuracy.md");
  md << "Backend: " << (*backend)->describe() << "; image " << size.width << "x" << size.height
     << ", built-in scene at t = 0.6, all effects; reference: CPU backend, reference preset.\n"
     << "Time: median (min..max) of " << repeat << " runs; GPU rows are kernel time. Image "
     << "error in [0, 1] units per channel; banding: RMS of the error averaged over 3x3 pixels "
     << "(rings survive it, per-pixel noise does not).\n\n"
     << "| knob | setting | time ms | RMSE | PSNR dB | max err | banding | other | front |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    const Row& r = c.rows[i];
    const bool audio = r.knob.rfind("audio", 0) == 0;
    csv << '"' << r.knob << "\",\"" << r.setting << "\"," << r.time.median << "," << r.time.min
        << "," << r.time.max << "," << r.rmse << "," << r.psnr << "," << r.max_error << ","
        << r.banding << "," << r.extra << "," << r.extra_name << "," << (front[i] ? 1 : 0) << "\n";
    char line[512];
    if (audio) {
      std::snprintf(line, sizeof line,
                    "| %s | %s | %.1f us CPU per s of audio | - | - | - | - | %.3f %s | |\n",
                    r.knob.c_str(), r.setting.c_str(), r.time.median, r.extra,
                    r.extra_name.c_str());
    } else {
      std::snprintf(line, sizeof line,
                    "| %s | %s | %.3f (%.3f..%.3f) | %.5f | %.1f | %.4f | %.5f | %.1f %s | %s |\n",
                    r.knob.c_str(), r.setting.c_str(), r.time.median, r.time.min, r.time.max,
                    r.rmse, r.psnr, r.max_error, r.banding, r.extra, r.extra_name.c_str(),
                    front[i] ? "yes" : "");
    }
    md << line;
    std::fputs(line, stdout);
  }
  write_svg(out_dir + "/accuracy.svg", c.rows,
            "hvcast accuracy against time, " + (*backend)->describe() + ", " +
                std::to_string(size.width) + "x" + std::to_string(size.height));
  std::printf("wrote %s/accuracy.md, accuracy.csv, accuracy.svg\n", out_dir.c_str());
  return 0;
}

}  // namespace hvc::bench
