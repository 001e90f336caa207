// hvcast-bench-stream: the streaming service under load, over real gRPC on loopback, with the
// server in this process and clients on threads (they receive JPEGs; decoding is the client's
// business and is not counted). Prints the card or CPU it renders on.
//   single   one interactive client sending camera updates (or, with --moves time, time
//            updates, each a re-evaluation) at --update-rate: fps received and latency from
//            update to the frame that reflects it (p50, p99); --node-graph on evaluates a time
//            change as one CUDA graph (BackendOptions::cuda_node_graph)
//   many     N independent sessions (--clients 10,25,50,...) each updating at --fps: the
//            largest N whose sessions all receive at least 90% of --fps with p99 under
//            --p99-ms
//   viewers  one shared session driven at --fps, N viewers (--viewers 10,50,...): the frames
//            each viewer receives per second
//   pool     frames per second and pool hits with the buffer pool and glibc's thresholds on
//            (as the server runs) against off (malloc's defaults: frames fault in again)
// --jpeg-from picks the encoder of 4:2:0 frames: gpu (the default: nvJPEG on the CUDA backend
// where it loads, else as yuv), yuv (the backend's YUV planes to libjpeg-turbo) or rgb (RGB to
// libjpeg-turbo, the first baseline). --texels half reads the CUDA backend's volumes through
// textures of 16-bit texels (BackendOptions::cuda_half_texels).
#include <grpcpp/grpcpp.h>
#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/util/cli_args.h"
#include "core/util/log.h"
#include "server/server.h"
#include "server/tools/stream_client.h"

namespace {

namespace v1 = hvcast::v1;
using hvc::streamtest::ClientMoves;
using hvc::streamtest::ClientResult;
using hvc::streamtest::now_us;
using hvc::streamtest::orbit_camera;
using hvc::streamtest::percentile;
using hvc::streamtest::run_client;

// "10,25,50" (--clients, --viewers): counts from 1 to 100000.
hvc::StatusOr<std::vector<int>> parse_list(std::string_view flag, const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, item, 1, 100000));
    out.push_back(static_cast<int>(n));
  }
  if (out.empty())
    return hvc::invalid_argument(std::string(flag) + " needs a list such as 10,25,50");
  return out;
}

// User and system CPU time of this process (server and clients), seconds.
double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
  hvc::log::init("warn");
  std::string mode = argc > 1 ? argv[1] : "";
  hvc::BackendKind kind = hvc::BackendKind::kAuto;
  hvc::ImageSize size{0, 0};
  double seconds = 4, rate = 0, p99_limit = 50, fps_target = 30;
  std::vector<int> clients = {10, 25, 50, 100}, viewers = {10, 50, 100, 200};
  int encode_threads = 0, render_workers = 0;
  bool planar = true;
  bool share_frames = true;                  // ServerConfig::share_frame_bytes
  hvc::BackendOptions backend_options;       // nvJPEG where the CUDA backend finds it
  std::string devices = "all";               // the CUDA devices (server/device_pool.h)
  ClientMoves moves = ClientMoves::kCamera;  // what single mode's client updates
  hvc::ArgCursor args(argc, argv, 2);
  while (!args.done()) {
    const std::string flag(args.flag());
    auto v = args.value();
    if (!v.ok()) {
      std::fprintf(stderr, "hvcast-bench-stream: %s\n", v.status().message().c_str());
      return 2;
    }
    hvc::Status s = hvc::ok_status();
    if (flag == "--backend") {
      auto k = hvc::parse_backend_kind(*v);
      s = k.status();
      if (k.ok()) kind = *k;
    } else if (flag == "--size") {
      auto z = hvc::parse_size_arg(flag, *v);
      s = z.status();
      if (z.ok()) size = *z;
    } else if (flag == "--seconds") {
      auto x = hvc::parse_number_arg(flag, *v);
      s = x.status();
      if (x.ok()) seconds = *x;
    } else if (flag == "--update-rate") {
      auto x = hvc::parse_number_arg(flag, *v);
      s = x.status();
      if (x.ok()) rate = *x;
    } else if (flag == "--fps") {
      auto x = hvc::parse_number_arg(flag, *v);
      s = x.status();
      if (x.ok()) fps_target = *x;
    } else if (flag == "--p99-ms") {
      auto x = hvc::parse_number_arg(flag, *v);
      s = x.status();
      if (x.ok()) p99_limit = *x;
    } else if (flag == "--clients") {
      auto l = parse_list(flag, std::string(*v));
      s = l.status();
      if (l.ok()) clients = *l;
    } else if (flag == "--viewers") {
      auto l = parse_list(flag, std::string(*v));
      s = l.status();
      if (l.ok()) viewers = *l;
    } else if (flag == "--encode-threads") {
      auto x = hvc::parse_integer_arg(flag, *v, 1, 256);
      s = x.status();
      if (x.ok()) encode_threads = static_cast<int>(*x);
    } else if (flag == "--devices") {
      devices = *v;
    } else if (flag == "--share-frames") {
      auto c = hvc::parse_choice_arg(flag, *v, {"on", "off"});
      s = c.status();
      if (c.ok()) share_frames = *c == 0;
    } else if (flag == "--render-workers") {
      auto x = hvc::parse_integer_arg(flag, *v, 1, 256);
      s = x.status();
      if (x.ok()) render_workers = static_cast<int>(*x);
    } else if (flag == "--jpeg-from") {
      auto c = hvc::parse_choice_arg(flag, *v, {"gpu", "yuv", "rgb"});
      s = c.status();
      if (c.ok()) {
        planar = *c != 2;
        backend_options.cuda_jpeg = *c == 0;
      }
    } else if (flag == "--moves") {
      auto c = hvc::parse_choice_arg(flag, *v, {"camera", "time"});
      s = c.status();
      if (c.ok()) moves = *c == 0 ? ClientMoves::kCamera : ClientMoves::kTime;
    } else if (flag == "--node-graph") {
      auto c = hvc::parse_choice_arg(flag, *v, {"off", "on"});
      s = c.status();
      if (c.ok()) backend_options.cuda_node_graph = *c == 1;
    } else if (flag == "--texels") {
      auto c = hvc::parse_choice_arg(flag, *v, {"float", "half"});
      s = c.status();
      if (c.ok()) backend_options.cuda_half_texels = *c == 1;
    } else {
      s = hvc::invalid_argument("unknown option '" + flag + "'");
    }
    if (!s.ok()) {
      std::fprintf(stderr, "hvcast-bench-stream: %s\n", s.message().c_str());
      return 2;
    }
  }
  if (mode != "single" && mode != "many" && mode != "viewers" && mode != "pool") {
    std::fprintf(stderr,
                 "usage: hvcast-bench-stream single|many|viewers|pool [--backend B] [--size WxH]\n"
                 "       [--seconds S] [--update-rate HZ] [--fps F] [--p99-ms MS]\n"
                 "       [--clients 10,25,...] [--viewers 10,50,...] [--encode-threads N]\n"
                 "       [--render-workers N] [--jpeg-from gpu|yuv|rgb] [--devices all|0,1,...]\n"
                 "       [--share-frames on|off] [--texels float|half] [--moves camera|time]\n"
                 "       [--node-graph off|on]\n");
    return 2;
  }
  const bool pool_off = mode == "pool" && std::getenv("HVCAST_BENCH_POOL_OFF") != nullptr;
  if (!pool_off) hvc::server::keep_large_buffers_mapped();
  auto pool = hvc::server::make_device_pool(kind, devices, backend_options);
  if (!pool.ok()) {
    std::fprintf(stderr, "hvcast-bench-stream: %s\n", pool.status().to_string().c_str());
    return 1;
  }
  const bool gpu = (*pool)->kind() == hvc::BackendKind::kCuda;
  hvc::server::ServerConfig config;
  config.listen = "127.0.0.1:0";
  config.max_sessions = 4096;
  config.max_viewers = 4096;
  config.encode_threads = encode_threads;
  config.max_updates_per_second = 1e6;
  config.pool_buffers = !pool_off;
  config.planar_jpeg = planar;
  config.render_workers = render_workers;
  config.share_frame_bytes = share_frames;
  auto server = hvc::server::RunningServer::start(config, **pool);
  if (!server.ok()) {
    std::fprintf(stderr, "hvcast-bench-stream: %s\n", server.status().to_string().c_str());
    return 1;
  }
  const std::string address = "127.0.0.1:" + std::to_string((*server)->port());
  auto channel = [&] {
    grpc::ChannelArguments a;
    a.SetMaxReceiveMessageSize(64 << 20);
    // A channel per client, as separate machines would have.
    a.SetInt("hvcast.bench.unique", static_cast<int>(now_us() & 0x7fffffff));
    return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), a);
  };
  auto attach_private = [&](int w, int h) {
    v1::Attach a;
    a.set_scene("hcn-hnc");
    a.set_time(0.5);
    *a.mutable_camera() = orbit_camera(20);
    a.mutable_image()->set_width(w);
    a.mutable_image()->set_height(h);
    return a;
  };
  const bool gpu_jpeg = planar && !(*pool)->backend(0).jpeg_encoder().empty();
  std::printf("== streaming, built-in scene, %s, %s mode, loopback gRPC, JPEG %s\n",
              (*pool)->describe().c_str(), mode.c_str(),
              gpu_jpeg
                  ? "by nvJPEG on the GPU from YUV planes"
                  : (planar ? "by libjpeg-turbo from YUV planes" : "by libjpeg-turbo from RGB"));

  if (mode == "single" || mode == "pool") {
    if (size.width == 0) size = gpu ? hvc::ImageSize{1920, 1080} : hvc::ImageSize{640, 480};
    if (rate == 0) rate = 1000;
    const ClientResult r =
        run_client(channel(), attach_private(size.width, size.height), rate, seconds, moves);
    if (!r.ok) std::printf("client error: %s\n", r.error.c_str());
    std::printf(
        "one client %dx%d, %s updates at %.0f Hz: %.1f fps, latency p50 %.2f ms p99 %.2f ms "
        "(%zu updates answered), %llu frames skipped\n",
        size.width, size.height, moves == ClientMoves::kTime ? "time" : "camera", rate, r.fps(),
        percentile(r.latency_ms, 0.5), percentile(r.latency_ms, 0.99), r.latency_ms.size(),
        static_cast<unsigned long long>(r.skipped));
    if (mode == "pool") {
      hvcast::v1::ServerStats st;
      grpc::ClientContext ctx;
      v1::HvcastService::NewStub(channel())->GetStats(&ctx, {}, &st);
      std::printf("buffer pool %s: %llu hits, %llu misses\n", pool_off ? "off" : "on",
                  static_cast<unsigned long long>(st.buffer_pool_hits()),
                  static_cast<unsigned long long>(st.buffer_pool_misses()));
    }
  } else if (mode == "many") {
    if (size.width == 0) size = gpu ? hvc::ImageSize{1280, 720} : hvc::ImageSize{320, 240};
    int sustained = 0;
    for (int n : clients) {
      std::vector<ClientResult> results(static_cast<std::size_t>(n));
      std::vector<std::thread> threads;
      for (int i = 0; i < n; ++i) {
        threads.emplace_back([&, i] {
          results[static_cast<std::size_t>(i)] =
              run_client(channel(), attach_private(size.width, size.height), fps_target, seconds);
        });
      }
      for (auto& t : threads) t.join();
      double min_fps = 1e9, mean_fps = 0, kernel_ms = 0, encode_ms = 0, seconds_measured = 0;
      long long frames = 0;
      std::vector<double> all;
      int errors = 0;
      for (const auto& r : results) {
        min_fps = std::min(min_fps, r.fps());
        mean_fps += r.fps() / n;
        all.insert(all.end(), r.latency_ms.begin(), r.latency_ms.end());
        errors += r.ok ? 0 : 1;
        kernel_ms += r.kernel_ms;
        encode_ms += r.encode_ms;
        frames += r.frames;
        seconds_measured = std::max(seconds_measured, r.seconds);
      }
      const double p99 = percentile(all, 0.99);
      const bool pass = errors == 0 && min_fps >= 0.9 * fps_target && p99 < p99_limit;
      if (pass) sustained = n;
      std::printf(
          "%4d sessions %dx%d at %.0f fps asked: fps min %.1f mean %.1f, latency p50 %.2f "
          "p99 %.2f ms, %d errors: %s\n",
          n, size.width, size.height, fps_target, min_fps, mean_fps, percentile(all, 0.5), p99,
          errors, pass ? "sustained" : "not sustained");
      // How busy the device was: the frames' kernel time per second of the run (1000 ms: one
      // GPU's worth, unless kernels of several streams overlap), and encoding per frame.
      if (gpu && frames > 0 && seconds_measured > 0) {
        std::printf(
            "      render kernels %.0f ms per second of the run (%.3f ms per frame), JPEG %.3f ms "
            "per frame\n",
            kernel_ms / seconds_measured, kernel_ms / double(frames), encode_ms / double(frames));
      }
      if (!pass) break;
    }
    std::printf("sessions sustained at %.0f fps with p99 < %.0f ms: %d (of those tried)\n",
                fps_target, p99_limit, sustained);
  } else {
    if (size.width == 0) size = gpu ? hvc::ImageSize{1920, 1080} : hvc::ImageSize{320, 240};
    int fed = 0;
    for (int n : viewers) {
      v1::CreateSessionRequest create;
      create.set_scene("hcn-hnc");
      create.mutable_image()->set_width(size.width);
      create.mutable_image()->set_height(size.height);
      v1::SessionTokens tokens;
      grpc::ClientContext ctx;
      if (!v1::HvcastService::NewStub(channel())->CreateSession(&ctx, create, &tokens).ok())
        return 1;
      v1::Attach presenter, viewer;
      presenter.set_session_id(tokens.session_id());
      presenter.set_token(tokens.presenter_token());
      viewer.set_session_id(tokens.session_id());
      viewer.set_token(tokens.viewer_token());
      std::vector<ClientResult> results(static_cast<std::size_t>(n));
      std::vector<std::thread> threads;
      ClientResult driver;
      const double cpu0 = process_cpu_seconds();
      threads.emplace_back([&] { driver = run_client(channel(), presenter, fps_target, seconds); });
      for (int i = 0; i < n; ++i) {
        threads.emplace_back([&, i] {
          results[static_cast<std::size_t>(i)] = run_client(channel(), viewer, 0, seconds);
        });
      }
      for (auto& t : threads) t.join();
      const double cpu = process_cpu_seconds() - cpu0;
      double min_fps = 1e9, mean_fps = 0, forwarded = 0;
      for (const auto& r : results) {
        min_fps = std::min(min_fps, r.fps());
        mean_fps += r.fps() / n;
        forwarded += r.fps() * seconds;
      }
      const bool pass = min_fps >= 0.9 * fps_target;
      if (pass) fed = n;
      // The process's CPU time (server and clients) per frame a viewer received: what one more
      // viewer's frame costs, rendering included once per presenter frame.
      std::printf(
          "%4d viewers of one %dx%d session driven at %.0f fps: presenter %.1f fps, viewers "
          "min %.1f mean %.1f fps, %.0f us CPU per forwarded frame (frame bytes %s): %s\n",
          n, size.width, size.height, fps_target, driver.fps(), min_fps, mean_fps,
          forwarded > 0 ? 1e6 * cpu / forwarded : 0.0, share_frames ? "shared" : "copied",
          pass ? "fed" : "not fed");
      if (!pass) break;
    }
    std::printf("viewers fed at %.0f fps: %d (of those tried)\n", fps_target, fed);
  }
  (*server)->shutdown(1000);
  return 0;
}
