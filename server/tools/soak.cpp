// hvcast-soak: many clients on loopback for minutes, connecting, streaming, vanishing and
// misbehaving (malformed bytes, bad and flooding updates, sessions nobody joins, enormous names,
// large batch frames), beside a few well-behaved clients that keep dragging their views. Every
// window it prints the well-behaved clients' frame rates, the process's memory and the server's
// counters; at the end it checks that every session and stream was cleaned up, that memory came
// back under its bound, and that the well-behaved clients kept their rate, and says so.
//   hvcast-soak [--backend B] [--seconds S] [--good N] [--churn N] [--size WxH] [--fps F]
//               [--window S] [--rss-growth-mb M] [--min-fps-ratio R]
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/util/cli_args.h"
#include "core/util/log.h"
#include "core/util/tool_main.h"
#include "server/server.h"
#include "server/tools/stream_client.h"

namespace {

constexpr const char* kUsage =
    "usage: hvcast-soak [--backend B] [--seconds S] [--good N] [--churn N] [--size WxH] [--fps F]\n"
    "                   [--window S] [--rss-growth-mb M] [--min-fps-ratio R]\n";

namespace v1 = hvcast::v1;
using hvc::streamtest::Clock;
using hvc::streamtest::orbit_camera;

double resident_mb() {
  std::ifstream statm("/proc/self/statm");
  long long pages = 0, resident = 0;
  statm >> pages >> resident;
  return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

struct Options {
  hvc::BackendKind backend = hvc::BackendKind::kAuto;
  double seconds = 180, window = 10, fps = 20, rss_growth_mb = 300, min_fps_ratio = 0.5;
  int good = 4, churn = 8;
  hvc::ImageSize size{160, 120};
};

v1::ClientUpdate attach_update(const Options& o) {
  v1::ClientUpdate u;
  u.set_client_sequence(1);
  auto* a = u.mutable_attach();
  a->set_scene("hcn-hnc");
  a->set_time(0.5);
  a->set_audio(true);
  *a->mutable_camera() = orbit_camera(20);
  a->mutable_image()->set_width(o.size.width);
  a->mutable_image()->set_height(o.size.height);
  return u;
}

// A well-behaved client: drags its view at `fps` updates a second for the whole run, counting
// the frames that arrive.
void good_client(std::shared_ptr<grpc::Channel> channel, const Options& o,
                 const std::atomic<bool>& stop, std::atomic<long long>& frames,
                 std::atomic<int>& failures) {
  auto stub = v1::HvcastService::NewStub(channel);
  grpc::ClientContext ctx;
  auto stream = stub->Interact(&ctx);
  if (!stream->Write(attach_update(o))) {
    ++failures;
    return;
  }
  std::thread writer([&] {
    std::uint64_t seq = 1;
    while (!stop) {
      v1::ClientUpdate u;
      u.set_client_sequence(++seq);
      *u.mutable_camera() = orbit_camera(double(seq % 360));
      if (!stream->Write(u)) break;
      std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / o.fps));
    }
    stream->WritesDone();
  });
  v1::ServerEvent e;
  while (stream->Read(&e)) {
    if (e.has_frame()) ++frames;
    if (e.has_error()) ++failures;  // a well-behaved client is never refused
  }
  writer.join();
  if (!stream->Finish().ok()) ++failures;
}

// One misbehaviour, picked at random, then gone.
void misbehave(std::shared_ptr<grpc::Channel> channel, const Options& o, std::mt19937& rng,
               std::atomic<long long>& done) {
  auto stub = v1::HvcastService::NewStub(channel);
  auto deadline = [](grpc::ClientContext& ctx, int s) {
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(s));
  };
  const int kind = std::uniform_int_distribution<int>(0, 7)(rng);
  switch (kind) {
    case 0: {  // streams a little, then vanishes without closing
      grpc::ClientContext ctx;
      auto stream = stub->Interact(&ctx);
      stream->Write(attach_update(o));
      v1::ServerEvent e;
      const auto until = Clock::now() + std::chrono::milliseconds(
                                            std::uniform_int_distribution<int>(100, 1500)(rng));
      while (Clock::now() < until && stream->Read(&e)) {
      }
      ctx.TryCancel();
      stream->Finish();
      break;
    }
    case 1: {  // bytes that are not a ClientUpdate
      grpc::GenericStub generic(channel);
      grpc::ClientContext ctx;
      deadline(ctx, 10);
      grpc::CompletionQueue cq;
      auto call = generic.PrepareCall(&ctx, "/hvcast.v1.HvcastService/Interact", &cq);
      void* tag;
      bool ok;
      call->StartCall(reinterpret_cast<void*>(1));
      cq.Next(&tag, &ok);
      std::string junk(64, '\xff');
      grpc::Slice slice(junk);
      grpc::ByteBuffer bytes(&slice, 1);
      call->Write(bytes, reinterpret_cast<void*>(2));
      cq.Next(&tag, &ok);
      grpc::Status status;
      call->Finish(&status, reinterpret_cast<void*>(3));
      while (cq.Next(&tag, &ok) && tag != reinterpret_cast<void*>(3)) {
      }
      cq.Shutdown();
      while (cq.Next(&tag, &ok)) {
      }
      break;
    }
    case 2:    // bad updates, then a clean close
    case 3: {  // a flood of updates, then vanishes
      grpc::ClientContext ctx;
      deadline(ctx, 20);
      auto stream = stub->Interact(&ctx);
      stream->Write(attach_update(o));
      std::thread reader([&] {
        v1::ServerEvent e;
        while (stream->Read(&e)) {
        }
      });
      for (int i = 0; i < (kind == 2 ? 20 : 3000); ++i) {
        v1::ClientUpdate u;
        u.set_client_sequence(2 + i);
        if (kind == 2 && i % 2 == 0) {
          u.mutable_camera()->mutable_eye()->set_x(std::nan(""));
        } else if (kind == 2) {
          u.set_probe("no-such-probe-" + std::string(5000, 'p'));
        } else {
          *u.mutable_camera() = orbit_camera(i);
        }
        if (!stream->Write(u)) break;
      }
      if (kind == 2) {
        stream->WritesDone();
      } else {
        ctx.TryCancel();
      }
      reader.join();
      stream->Finish();
      break;
    }
    case 4: {  // a shared session nobody joins
      grpc::ClientContext ctx;
      deadline(ctx, 10);
      v1::CreateSessionRequest req;
      req.set_scene("hcn-hnc");
      v1::SessionTokens t;
      stub->CreateSession(&ctx, req, &t);
      break;
    }
    case 5: {  // an enormous scene name and a zero-sized image
      grpc::ClientContext ctx;
      deadline(ctx, 10);
      v1::FrameRequest req;
      req.set_scene(std::string(100000, 'x'));
      req.mutable_image()->set_quality(v1::FINAL);
      v1::Frame f;
      stub->RenderFrame(&ctx, req, &f);
      break;
    }
    case 6: {  // a large batch frame (under the cost limit)
      grpc::ClientContext ctx;
      deadline(ctx, 60);
      v1::FrameRequest req;
      req.set_scene("hcn-hnc");
      *req.mutable_camera() = orbit_camera(60);
      req.mutable_image()->set_width(1280);
      req.mutable_image()->set_height(720);
      req.mutable_image()->set_quality(v1::FINAL);
      v1::Frame f;
      stub->RenderFrame(&ctx, req, &f);
      break;
    }
    default: {  // a viewer of a fresh shared session that vanishes
      grpc::ClientContext create_ctx;
      deadline(create_ctx, 10);
      v1::CreateSessionRequest req;
      req.set_scene("hcn-hnc");
      v1::SessionTokens t;
      if (!stub->CreateSession(&create_ctx, req, &t).ok()) break;
      grpc::ClientContext ctx;
      auto stream = stub->Interact(&ctx);
      v1::ClientUpdate u;
      u.mutable_attach()->set_session_id(t.session_id());
      u.mutable_attach()->set_token(t.viewer_token());
      stream->Write(u);
      v1::ServerEvent e;
      stream->Read(&e);
      ctx.TryCancel();
      stream->Finish();
      break;
    }
  }
  ++done;
}

v1::ServerStats stats(const std::shared_ptr<grpc::Channel>& channel) {
  v1::ServerStats s;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
  v1::HvcastService::NewStub(channel)->GetStats(&ctx, {}, &s);
  return s;
}

hvc::Status parse(int argc, char** argv, Options& o) {
  hvc::ArgCursor args(argc, argv);
  while (!args.done()) {
    const std::string flag(args.flag());
    HVC_ASSIGN_OR_RETURN(const std::string_view v, args.value());
    if (flag == "--backend") {
      HVC_ASSIGN_OR_RETURN(o.backend, hvc::parse_backend_kind(v));
    } else if (flag == "--size") {
      HVC_ASSIGN_OR_RETURN(o.size, hvc::parse_size_arg(flag, v));
    } else if (flag == "--good" || flag == "--churn") {
      HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 0, 1000));
      (flag == "--good" ? o.good : o.churn) = static_cast<int>(n);
    } else {
      HVC_ASSIGN_OR_RETURN(const double x, hvc::parse_number_arg(flag, v));
      if (flag == "--seconds") {
        o.seconds = x;
      } else if (flag == "--window") {
        o.window = x;
      } else if (flag == "--fps") {
        o.fps = x;
      } else if (flag == "--rss-growth-mb") {
        o.rss_growth_mb = x;
      } else if (flag == "--min-fps-ratio") {
        o.min_fps_ratio = x;
      } else {
        return hvc::invalid_argument("unknown option '" + flag + "'");
      }
    }
  }
  if (!(o.seconds > 0 && o.window > 0 && o.window <= o.seconds && o.fps > 0)) {
    return hvc::invalid_argument("--seconds, --window and --fps must be > 0, window <= seconds");
  }
  return hvc::ok_status();
}

// The soak itself, once the command line parsed.
int run(const Options& o) {
  hvc::log::init("error");
  hvc::server::keep_large_buffers_mapped();
  auto backend = hvc::make_backend(o.backend);
  if (!backend.ok()) {
    std::fprintf(stderr, "hvcast-soak: %s\n", backend.status().to_string().c_str());
    return 1;
  }
  hvc::server::ServerConfig config;
  config.listen = "127.0.0.1:0";
  config.max_updates_per_second = 200;  // the floods hit it
  config.unattached_session_ms = 2000;  // so that the end can check every session went
  config.shared_idle_ms = 2000;
  auto server = hvc::server::RunningServer::start(config, **backend);
  if (!server.ok()) {
    std::fprintf(stderr, "hvcast-soak: %s\n", server.status().to_string().c_str());
    return 1;
  }
  const std::string address = "127.0.0.1:" + std::to_string((*server)->port());
  auto channel = [&](int i) {
    grpc::ChannelArguments a;
    a.SetMaxReceiveMessageSize(64 << 20);
    a.SetInt("hvcast.soak.client", i);  // a connection per client, as separate machines have
    return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), a);
  };
  std::printf("== soak, %s, %d well-behaved clients %dx%d at %.0f updates/s, %d churning, %.0f s\n",
              (*backend)->describe().c_str(), o.good, o.size.width, o.size.height, o.fps, o.churn,
              o.seconds);
  const double rss_start = resident_mb();

  std::atomic<bool> stop_good{false}, stop_churn{false};
  std::vector<std::atomic<long long>> frames(static_cast<std::size_t>(o.good));
  std::atomic<int> good_failures{0};
  std::atomic<long long> misbehaved{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < o.good; ++i) {
    threads.emplace_back([&, i] {
      good_client(channel(i), o, stop_good, frames[static_cast<std::size_t>(i)], good_failures);
    });
  }
  for (int i = 0; i < o.churn; ++i) {
    threads.emplace_back([&, i] {
      std::mt19937 rng(1234u + static_cast<unsigned>(i));
      while (!stop_churn) misbehave(channel(1000 + i), o, rng, misbehaved);
    });
  }

  std::vector<double> window_min_fps;
  double rss_peak = rss_start;
  std::vector<long long> last(static_cast<std::size_t>(o.good), 0);
  const auto start = Clock::now();
  for (double t = o.window; t <= o.seconds + 1e-9; t += o.window) {
    std::this_thread::sleep_until(start + std::chrono::duration<double>(t));
    double min_fps = 1e9, mean_fps = 0;
    for (int i = 0; i < o.good; ++i) {
      const long long now = frames[static_cast<std::size_t>(i)];
      const double fps = double(now - last[static_cast<std::size_t>(i)]) / o.window;
      last[static_cast<std::size_t>(i)] = now;
      min_fps = std::min(min_fps, fps);
      mean_fps += fps / std::max(1, o.good);
    }
    if (o.good == 0) min_fps = 0;
    window_min_fps.push_back(min_fps);
    const double rss = resident_mb();
    rss_peak = std::max(rss_peak, rss);
    const v1::ServerStats s = stats(channel(-1));
    std::printf(
        "t=%5.0f s  good fps min %5.1f mean %5.1f  rss %6.1f MB  sessions %3d  streams %3d  "
        "misbehaviours %6lld  refused %6llu\n",
        t, min_fps, mean_fps, rss, s.sessions(), s.clients(), misbehaved.load(),
        static_cast<unsigned long long>(s.requests_refused()));
    std::fflush(stdout);
  }
  stop_churn = true;
  stop_good = true;
  for (auto& t : threads) t.join();
  // Streams end, sessions nobody joined expire (2 s here), the pipeline drains.
  v1::ServerStats after;
  for (int i = 0; i < 50; ++i) {
    after = stats(channel(-2));
    if (after.sessions() == 0 && after.clients() == 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const double rss_end = resident_mb();

  bool pass = true;
  const double first = window_min_fps.empty() ? 0 : window_min_fps.front();
  const double worst =
      window_min_fps.empty() ? 0 : *std::min_element(window_min_fps.begin(), window_min_fps.end());
  const bool cleaned = after.sessions() == 0 && after.clients() == 0;
  const bool memory = rss_end - rss_start <= o.rss_growth_mb;
  const bool rate = o.good == 0 || (first > 0 && worst >= o.min_fps_ratio * first);
  pass = cleaned && memory && rate && good_failures == 0;
  std::printf("cleanup: %d sessions, %d streams left after the clients went: %s\n",
              after.sessions(), after.clients(), cleaned ? "clean" : "LEFT OVER");
  std::printf(
      "memory: %.1f MB at start, peak %.1f MB, %.1f MB at the end (growth bound %.0f MB): %s\n",
      rss_start, rss_peak, rss_end, o.rss_growth_mb, memory ? "within" : "OVER");
  std::printf(
      "well-behaved clients: worst window %.1f fps against %.1f in the first (ratio %.2f, "
      "asked >= %.2f), %d refusals or failed streams: %s\n",
      worst, first, first > 0 ? worst / first : 0.0, o.min_fps_ratio, good_failures.load(),
      rate && good_failures == 0 ? "kept their rate" : "HARMED");
  std::printf("%lld misbehaviours in %.0f s: %s\n", misbehaved.load(), o.seconds,
              pass ? "PASS" : "FAIL");
  (*server)->shutdown(1000);
  return pass ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return hvc::tool_main(
      "hvcast-soak", kUsage, argc, argv, [&] { return parse(argc, argv, o); },
      [&] { return run(o); });
}
