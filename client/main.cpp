// hvcast-client: the thin command-line client. It speaks the generated API only (no renderer):
// lists scenes, fetches frames, runs sweeps to a folder of JPEGs plus an Ogg Opus file, drives a
// scripted interactive session and reports fps and latency, creates and joins shared sessions.
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "client/connection.h"
#include "client/uploader.h"
#include "core/audio/ogg_opus.h"
#include "core/util/cli_args.h"
#include "core/util/tool_main.h"
#include "hvcast/v1/service.grpc.pb.h"

namespace {

namespace v1 = hvcast::v1;

constexpr const char* kUsage =
    "usage: hvcast-client [CONNECTION FLAGS] COMMAND [OPTIONS]\n"
    "commands:\n"
    "  list                                  the scenes the server serves\n"
    "  describe SCENE                        time range, atoms, probes, effects, field ranges\n"
    "  frame  [--scene S] [--time T] [--size WxH] [--orbit AZ,EL] [--quality Q]\n"
    "         [--jpeg-quality N] --out FILE.jpg\n"
    "  sweep  [--scene S] [--from T0] [--to T1] [--frames N] [--orbit-deg D] [--size WxH]\n"
    "         [--quality Q] [--audio-probe ID --audio-seconds S] --out DIR\n"
    "         frames to DIR/frame-NNNN.jpg, audio to DIR/audio.opus\n"
    "  interact [--scene S] [--size WxH] [--seconds D] [--update-rate HZ] [--orbit-deg-per-s D]\n"
    "         [--audio] [--out DIR]   a scripted orbit; prints fps and latency p50/p99\n"
    "  create [--scene S] [--size WxH] [--time T]   a shared session; prints its id and tokens\n"
    "  present --session ID --token T [--seconds D] [--orbit-deg-per-s D] [--play RATE]\n"
    "         [--take-over]   (take the session over from a presenter already attached)\n"
    "  join   --session ID --token T [--seconds D] [--out DIR]   watch and save what arrives\n"
    "  load NAME FILE... [--replace]         uploads your files (density and ESP cubes, .gz too,\n"
    "         and a multi-frame XYZ of the path), makes scene NAME from them and prints what\n"
    "         it guessed; then frame, sweep and interact take --scene NAME. --save-json FILE\n"
    "         keeps the made scene's JSON (edit it, load it with LoadScene)\n"
    "  stats                                 the server's counters\n"
    "quality is draft, interactive, final or reference.\n"
    "connection flags:\n";

std::string usage() { return std::string(kUsage) + hvc::client::kConnectionUsage; }

struct Args {
  std::map<std::string, std::string> values;
  std::vector<std::string> positional;
  std::string get(const std::string& k, const std::string& fallback = "") const {
    const auto it = values.find(k);
    return it == values.end() ? fallback : it->second;
  }
  bool has(const std::string& k) const { return values.count(k) > 0; }
};

[[noreturn]] void die(const std::string& message, int code = 2) {
  std::fprintf(stderr, "hvcast-client: %s\n", message.c_str());
  std::exit(code);
}

// The flags each command takes (besides the connection flags): any other is an error, so a
// mistyped flag is never silently ignored.
const std::map<std::string, std::set<std::string>>& command_flags() {
  static const std::map<std::string, std::set<std::string>> flags = {
      {"list", {}},
      {"describe", {"scene"}},
      {"frame", {"scene", "time", "size", "orbit", "quality", "jpeg-quality", "out"}},
      {"sweep",
       {"scene", "from", "to", "frames", "orbit-deg", "size", "quality", "jpeg-quality",
        "audio-probe", "audio-seconds", "out"}},
      {"interact",
       {"scene", "size", "seconds", "update-rate", "orbit-deg-per-s", "audio", "out", "quality",
        "jpeg-quality"}},
      {"create", {"scene", "size", "time", "quality", "jpeg-quality"}},
      {"present", {"session", "token", "seconds", "orbit-deg-per-s", "play", "take-over", "out"}},
      {"join", {"session", "token", "seconds", "out"}},
      {"load", {"replace", "save-json"}},
      {"stats", {}},
  };
  return flags;
}

// Parsed as every hvcast tool parses numbers and sizes (core/util/cli_args.h).
double number(const Args& a, const std::string& key, double fallback) {
  if (!a.has(key)) return fallback;
  auto v = hvc::parse_number_arg("--" + key, a.get(key));
  if (!v.ok()) die(v.status().message());
  return *v;
}

std::pair<int, int> image_size(const Args& a, int w, int h) {
  if (!a.has("size")) return {w, h};
  auto v = hvc::parse_size_arg("--size", a.get("size"));
  if (!v.ok()) die(v.status().message());
  return {v->width, v->height};
}

v1::Quality quality(const Args& a) {
  const std::string q = a.get("quality", "");
  if (q.empty()) return v1::QUALITY_UNSPECIFIED;
  if (q == "draft") return v1::DRAFT;
  if (q == "interactive") return v1::INTERACTIVE;
  if (q == "final") return v1::FINAL;
  if (q == "reference") return v1::REFERENCE;
  die("--quality: expected draft, interactive, final or reference, got '" + q + "'");
}

v1::ImageOptions image_options(const Args& a, int w, int h) {
  v1::ImageOptions o;
  const auto [x, y] = image_size(a, w, h);
  o.set_width(x);
  o.set_height(y);
  o.set_quality(quality(a));
  o.set_jpeg_quality(static_cast<int>(number(a, "jpeg-quality", 0)));
  return o;
}

v1::Camera framing(double azimuth, double elevation) {
  v1::Camera c;
  c.set_frame_scene(true);
  c.set_azimuth_deg(azimuth);
  c.set_elevation_deg(elevation);
  return c;
}

std::int64_t now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void write_file(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!f) die("cannot write '" + p.string() + "'", 1);
}

void write_file(const std::filesystem::path& p, const std::vector<std::uint8_t>& bytes) {
  write_file(p, std::string(bytes.begin(), bytes.end()));
}

int fail(const grpc::Status& s) {
  std::fprintf(stderr, "hvcast-client: %s: %s\n",
               s.error_code() == grpc::StatusCode::UNAVAILABLE ? "server unavailable" : "error",
               s.error_message().c_str());
  return 1;
}

void progress(int done, int total) {
  if (!isatty(STDERR_FILENO) || total <= 0) return;
  const int width = 40, filled = done * width / total;
  std::fprintf(stderr, "\r[%s%s] %d/%d frames", std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), done, total);
  if (done == total) std::fputc('\n', stderr);
}

// The generated stub over the shared connection (client/connection.h).
class Client {
 public:
  explicit Client(hvc::client::OpenChannel channel)
      : channel_(std::move(channel)), stub_(v1::HvcastService::NewStub(channel_.channel)) {}
  void prepare(grpc::ClientContext& ctx, int deadline_s = 0) const {
    channel_.prepare(ctx, deadline_s);
  }
  v1::HvcastService::Stub& stub() { return *stub_; }
  const hvc::client::OpenChannel& channel() const { return channel_; }

 private:
  hvc::client::OpenChannel channel_;
  std::unique_ptr<v1::HvcastService::Stub> stub_;
};

int cmd_list(Client& c) {
  grpc::ClientContext ctx;
  c.prepare(ctx, 10);
  v1::ListScenesResponse r;
  if (auto s = c.stub().ListScenes(&ctx, {}, &r); !s.ok()) return fail(s);
  for (const auto& s : r.scenes()) {
    std::printf("%-20s %s%s\n", s.name().c_str(), s.builtin() ? "[built in] " : "",
                s.description().c_str());
  }
  return 0;
}

int cmd_describe(Client& c, const Args& a) {
  if (a.positional.size() < 2) die("describe needs a scene name");
  grpc::ClientContext ctx;
  c.prepare(ctx, 10);
  v1::DescribeSceneRequest req;
  req.set_scene(a.positional[1]);
  v1::SceneDescription d;
  if (auto s = c.stub().DescribeScene(&ctx, req, &d); !s.ok()) return fail(s);
  std::printf("scene %s: %s\n  time %.1f..%.1f over %d frames, grid %dx%dx%d\n", d.name().c_str(),
              d.description().c_str(), d.time_min(), d.time_max(), d.frame_count(), d.grid_dims(0),
              d.grid_dims(1), d.grid_dims(2));
  for (const auto& at : d.atoms()) {
    std::printf("  atom %-2s (%9.4f %9.4f %9.4f) bohr\n", at.symbol().c_str(),
                at.position_bohr().x(), at.position_bohr().y(), at.position_bohr().z());
  }
  for (const auto& p : d.probes()) {
    std::printf("  probe %s: %s, %.4f bohr -> %.2f Hz at t=0\n", p.id().c_str(),
                p.description().c_str(), p.length_bohr_at_start(), p.pitch_hz_at_start());
  }
  for (const auto& f : d.fields()) {
    std::printf("  %-8s %.4g .. %.4g\n", f.quantity().c_str(), f.min(), f.max());
  }
  return 0;
}

int cmd_frame(Client& c, const Args& a) {
  if (!a.has("out")) die("frame needs --out FILE.jpg");
  v1::FrameRequest req;
  req.set_scene(a.get("scene", "hcn-hnc"));
  req.set_time(number(a, "time", 0.0));
  double az = 20, el = 25;
  if (a.has("orbit") && std::sscanf(a.get("orbit").c_str(), "%lf,%lf", &az, &el) != 2) {
    die("--orbit: expected AZIMUTH,ELEVATION");
  }
  *req.mutable_camera() = framing(az, el);
  *req.mutable_image() = image_options(a, 640, 480);
  grpc::ClientContext ctx;
  c.prepare(ctx, 120);
  v1::Frame f;
  if (auto s = c.stub().RenderFrame(&ctx, req, &f); !s.ok()) return fail(s);
  write_file(a.get("out"), f.jpeg());
  std::printf("%s: %dx%d, t=%.4f, render %.2f ms, encode %.2f ms, %zu bytes\n",
              a.get("out").c_str(), f.width(), f.height(), f.scene_time(), f.timings().render_ms(),
              f.timings().encode_ms(), f.jpeg().size());
  return 0;
}

int cmd_sweep(Client& c, const Args& a) {
  if (!a.has("out")) die("sweep needs --out DIR");
  const std::filesystem::path dir = a.get("out");
  std::filesystem::create_directories(dir);
  v1::SequenceRequest req;
  req.set_scene(a.get("scene", "hcn-hnc"));
  req.set_time_from(number(a, "from", 0.0));
  req.set_time_to(number(a, "to", 1.0));
  req.set_frame_count(static_cast<int>(number(a, "frames", 24)));
  req.set_orbit_deg(number(a, "orbit-deg", 0.0));
  *req.mutable_camera() = framing(20, 25);
  *req.mutable_image() = image_options(a, 640, 480);
  if (a.has("audio-probe")) {
    req.set_audio_probe(a.get("audio-probe"));
    req.set_audio_seconds(number(a, "audio-seconds", 4.0));
  }
  grpc::ClientContext ctx;
  c.prepare(ctx);
  auto reader = c.stub().RenderSequence(&ctx, req);
  v1::SequenceItem item;
  std::optional<hvc::OggOpusWriter> ogg;
  int frames = 0;
  double first_length = 0, last_length = 0, first_pitch = 0, last_pitch = 0;
  while (reader->Read(&item)) {
    if (item.has_frame()) {
      char name[64];
      std::snprintf(name, sizeof name, "frame-%04d.jpg", ++frames);
      write_file(dir / name, item.frame().jpeg());
      progress(frames, req.frame_count());
    } else if (item.has_audio()) {
      const auto& p = item.audio();
      if (!ogg) {
        ogg.emplace(1, p.pre_skip(), 48000);
        first_length = p.length_bohr();
        first_pitch = p.pitch_hz();
      }
      last_length = p.length_bohr();
      last_pitch = p.pitch_hz();
      const auto* data = reinterpret_cast<const std::uint8_t*>(p.opus().data());
      if (auto s = ogg->add_packet(data, p.opus().size(), p.samples()); !s.ok()) {
        die(s.message(), 1);
      }
    }
  }
  if (auto s = reader->Finish(); !s.ok()) return fail(s);
  std::printf("%d frames in %s\n", frames, dir.string().c_str());
  if (ogg) {
    const auto samples = static_cast<std::int64_t>(std::llround(req.audio_seconds() * 48000.0));
    if (auto s = ogg->finish(samples); !s.ok()) die(s.message(), 1);
    write_file(dir / "audio.opus", ogg->bytes());
    std::printf("audio: %s/audio.opus (%.2f s), probe %.4f -> %.4f bohr, %.2f -> %.2f Hz\n",
                dir.string().c_str(), req.audio_seconds(), first_length, last_length, first_pitch,
                last_pitch);
  }
  return 0;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size() - 1) + 0.5))];
}

// Drives (or watches) an Interact stream for `seconds`; an orbit of `orbit_rate` degrees per
// second sent at `update_rate` Hz when driving.
int run_stream(Client& c, const Args& a, const v1::Attach& attach, bool drive, bool save_all) {
  const double seconds = number(a, "seconds", 5.0);
  const double update_rate = number(a, "update-rate", 120.0);
  const double orbit_rate = number(a, "orbit-deg-per-s", 45.0);
  const std::filesystem::path dir = a.get("out", "");
  if (!dir.empty()) std::filesystem::create_directories(dir);
  grpc::ClientContext ctx;
  c.prepare(ctx);
  // Behind a proxy, the session's id routes the stream to the replica that holds it.
  if (!attach.session_id().empty()) ctx.AddMetadata("hvcast-session", attach.session_id());
  auto stream = c.stub().Interact(&ctx);
  std::atomic<std::uint64_t> seq{0};
  v1::ClientUpdate first;
  first.set_client_sequence(++seq);
  first.set_client_time_us(now_us());
  *first.mutable_attach() = attach;
  if (!stream->Write(first)) return fail(stream->Finish());
  const auto start = std::chrono::steady_clock::now();
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    if (drive && a.has("play")) {
      v1::ClientUpdate u;
      u.set_client_sequence(++seq);
      u.set_client_time_us(now_us());
      u.mutable_play()->set_rate(number(a, "play", 0.1));
      u.mutable_play()->set_loop(true);
      stream->Write(u);
    }
    const auto period = std::chrono::microseconds(static_cast<long long>(1e6 / update_rate));
    auto next = std::chrono::steady_clock::now();
    while (!stop &&
           std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds)) {
      if (drive && orbit_rate != 0) {
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        v1::ClientUpdate u;
        u.set_client_sequence(++seq);
        u.set_client_time_us(now_us());
        *u.mutable_camera() = framing(20 + orbit_rate * t, 25);
        if (!stream->Write(u)) break;
      }
      next += period;
      std::this_thread::sleep_until(next);
    }
    stream->WritesDone();
  });
  v1::ServerEvent event;
  int frames = 0, refined = 0;
  std::uint64_t last_update = 0, skipped = 0;
  std::vector<double> latency_ms;
  std::optional<hvc::OggOpusWriter> ogg;
  std::string last_jpeg;
  while (stream->Read(&event)) {
    if (event.has_frame()) {
      const auto& f = event.frame();
      ++frames;
      if (f.quality() == v1::FINAL) ++refined;
      skipped = f.frames_skipped();
      if (f.update_sequence() > last_update && f.update_client_time_us() > 0) {
        last_update = f.update_sequence();
        latency_ms.push_back(double(now_us() - f.update_client_time_us()) / 1000.0);
      }
      if (!dir.empty() && save_all) {
        char name[64];
        std::snprintf(name, sizeof name, "frame-%05d.jpg", frames);
        write_file(dir / name, f.jpeg());
      }
      last_jpeg = f.jpeg();
    } else if (event.has_audio()) {
      const auto& p = event.audio();
      if (!ogg) ogg.emplace(1, p.pre_skip(), 48000);
      if (auto s = ogg->add_packet(reinterpret_cast<const std::uint8_t*>(p.opus().data()),
                                   p.opus().size(), p.samples());
          !s.ok()) {
        die(s.message(), 1);
      }
    } else if (event.has_notice()) {
      std::fprintf(stderr, "server: [%s] %s (session %s)\n", event.notice().role().c_str(),
                   event.notice().message().c_str(), event.notice().session_id().c_str());
    } else if (event.has_error()) {
      std::fprintf(stderr, "server refused update %llu (code %d): %s\n",
                   static_cast<unsigned long long>(event.error().client_sequence()),
                   event.error().code(), event.error().message().c_str());
    }
    if (!drive &&
        std::chrono::steady_clock::now() - start > std::chrono::duration<double>(seconds)) {
      ctx.TryCancel();  // a viewer leaves when its time is up
    }
  }
  stop = true;
  writer.join();
  const grpc::Status status = stream->Finish();
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!status.ok() && !(status.error_code() == grpc::StatusCode::CANCELLED && !drive)) {
    return fail(status);
  }
  std::printf("%d frames in %.2f s: %.1f fps (%d refined FINAL, %llu skipped by the server)\n",
              frames, elapsed, frames / elapsed, refined, static_cast<unsigned long long>(skipped));
  if (!latency_ms.empty()) {
    std::printf("update -> frame latency: p50 %.2f ms, p99 %.2f ms over %zu updates\n",
                percentile(latency_ms, 0.5), percentile(latency_ms, 0.99), latency_ms.size());
  }
  if (!dir.empty()) {
    if (!last_jpeg.empty()) write_file(dir / "last.jpg", last_jpeg);
    if (ogg && ogg->finish().ok()) write_file(dir / "audio.opus", ogg->bytes());
  }
  return 0;
}

int cmd_interact(Client& c, const Args& a) {
  v1::Attach attach;
  attach.set_scene(a.get("scene", "hcn-hnc"));
  attach.set_time(number(a, "time", 0.5));
  *attach.mutable_camera() = framing(20, 25);
  *attach.mutable_image() = image_options(a, 640, 480);
  attach.set_audio(a.has("audio"));
  return run_stream(c, a, attach, true, false);
}

int cmd_create(Client& c, const Args& a) {
  v1::CreateSessionRequest req;
  req.set_scene(a.get("scene", "hcn-hnc"));
  req.set_time(number(a, "time", 0.0));
  *req.mutable_image() = image_options(a, 1280, 720);
  grpc::ClientContext ctx;
  c.prepare(ctx, 10);
  v1::SessionTokens t;
  if (auto s = c.stub().CreateSession(&ctx, req, &t); !s.ok()) return fail(s);
  std::printf("session %s\npresenter token %s\nviewer token %s\n", t.session_id().c_str(),
              t.presenter_token().c_str(), t.viewer_token().c_str());
  return 0;
}

int cmd_join(Client& c, const Args& a, bool present) {
  if (!a.has("session") || !a.has("token")) die("needs --session ID and --token TOKEN");
  // gRPC aborts on metadata it cannot send, and the id travels as metadata: checked first.
  if (auto s = hvc::client::check_metadata_value("--session", a.get("session")); !s.ok()) {
    die(s.message());
  }
  v1::Attach attach;
  attach.set_session_id(a.get("session"));
  attach.set_token(a.get("token"));
  attach.set_take_over(present && a.has("take-over"));
  return run_stream(c, a, attach, present, !present);
}

// A progress line on a terminal: bytes sent of those to send.
void upload_progress(const hvc::client::UploadProgress& p) {
  if (!isatty(STDERR_FILENO) || p.total == 0) return;
  const int width = 40, filled = static_cast<int>(double(p.sent) / double(p.total) * width);
  std::fprintf(stderr, "\r[%s%s] %.1f of %.1f MiB", std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), double(p.sent) / (1 << 20),
               double(p.total) / (1 << 20));
  if (p.sent == p.total) std::fputc('\n', stderr);
}

int cmd_load(Client& c, const Args& a) {
  if (a.positional.size() < 3) die("load needs a scene name and at least one file");
  const std::string name = a.positional[1];
  const std::vector<std::string> paths(a.positional.begin() + 2, a.positional.end());
  auto files = hvc::client::read_local_files(paths);
  if (!files.ok()) die(files.status().message(), 1);
  hvc::client::UploadOptions options;
  options.progress = upload_progress;
  const auto t0 = std::chrono::steady_clock::now();
  auto sent = hvc::client::upload_files(c.stub(), c.channel(), *files, options);
  if (!sent.ok()) die(sent.status().message(), 1);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("uploaded %zu files: %.2f MiB sent in %.2f s, %.2f MiB the server held already\n",
              files->size(), double(sent->sent) / (1 << 20), seconds,
              double(sent->skipped) / (1 << 20));
  auto made = hvc::client::make_scene(c.stub(), c.channel(), name, *files, a.has("replace"));
  if (!made.ok()) die(made.status().message(), 1);
  const auto& d = made->description();
  std::printf("scene %s: %s\n  %d frames, grid %dx%dx%d\n", d.name().c_str(),
              d.description().c_str(), d.frame_count(), d.grid_dims(0), d.grid_dims(1),
              d.grid_dims(2));
  for (const auto& p : d.probes()) {
    std::printf("  probe %s: %s, %.3f bohr, %.1f Hz at t=0\n", p.id().c_str(),
                p.description().c_str(), p.length_bohr_at_start(), p.pitch_hz_at_start());
  }
  std::printf("guesses:\n");
  for (const auto& g : made->guesses()) std::printf("  - %s\n", g.c_str());
  if (a.has("save-json")) write_file(a.get("save-json"), made->scene_json());
  return 0;
}

int cmd_stats(Client& c) {
  grpc::ClientContext ctx;
  c.prepare(ctx, 10);
  v1::ServerStats s;
  if (auto st = c.stub().GetStats(&ctx, {}, &s); !st.ok()) return fail(st);
  std::printf(
      "backend %s\nJPEG by %s\nframes rendered %llu, sent %llu, skipped %llu; audio packets %llu\n"
      "render %.1f ms, encode %.1f ms in all; clients %d, sessions %d (%d shared); refused %llu\n",
      s.backend().c_str(), s.jpeg_encoder().c_str(),
      static_cast<unsigned long long>(s.frames_rendered()),
      static_cast<unsigned long long>(s.frames_sent()),
      static_cast<unsigned long long>(s.frames_skipped()),
      static_cast<unsigned long long>(s.audio_packets_sent()), s.render_ms_total(),
      s.encode_ms_total(), s.clients(), s.sessions(), s.shared_sessions(),
      static_cast<unsigned long long>(s.requests_refused()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  hvc::client::ServerConnection connection;
  static const std::set<std::string> kCommands = {"list",     "describe", "frame",   "sweep",
                                                  "interact", "create",   "present", "join",
                                                  "load",     "stats"};
  auto parse = [&]() -> hvc::Status {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg.rfind("--", 0) == 0) {
        const std::string key = arg.substr(2);
        const bool is_switch = key == "audio" || key == "take-over" || key == "replace";
        if (is_switch) {
          a.values[key] = "1";
          continue;
        }
        if (i + 1 >= argc) return hvc::invalid_argument(arg + " needs a value");
        if (!connection.set(arg, argv[i + 1])) a.values[key] = argv[i + 1];
        ++i;
      } else {
        a.positional.push_back(arg);
      }
    }
    if (a.positional.empty()) return hvc::invalid_argument("no command given");
    const std::string& cmd = a.positional[0];
    if (!kCommands.count(cmd)) return hvc::invalid_argument("unknown command '" + cmd + "'");
    if (const auto it = command_flags().find(cmd); it != command_flags().end()) {
      for (const auto& [key, value] : a.values) {
        if (!it->second.count(key)) return hvc::invalid_argument("'" + cmd + "' takes no --" + key);
      }
    }
    return hvc::ok_status();
  };
  auto run = [&] {
    auto channel = hvc::client::open_channel(connection);
    if (!channel.ok()) die(channel.status().message());
    Client c(std::move(*channel));
    const std::string& cmd = a.positional[0];
    if (cmd == "list") return cmd_list(c);
    if (cmd == "describe") return cmd_describe(c, a);
    if (cmd == "frame") return cmd_frame(c, a);
    if (cmd == "sweep") return cmd_sweep(c, a);
    if (cmd == "interact") return cmd_interact(c, a);
    if (cmd == "create") return cmd_create(c, a);
    if (cmd == "present") return cmd_join(c, a, true);
    if (cmd == "join") return cmd_join(c, a, false);
    if (cmd == "load") return cmd_load(c, a);
    return cmd_stats(c);
  };
  return hvc::tool_main("hvcast-client", usage(), argc, argv, parse, run);
}
