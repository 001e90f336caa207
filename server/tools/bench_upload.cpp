// hvcast-bench-upload: what "my files -> on screen" costs. Over loopback, in one run:
//   1. throughput: N MiB uploaded by hvcast-client's uploader (SHA-256, CheckUploads, 1 MiB
//      chunks) against a plain TCP copy of the same bytes (the baseline: what the loopback and
//      one memcpy cost), as a ratio;
//   2. from the last byte to the first frame: MakeScene over uploaded cubes (reading, pairing,
//      ordering, resampling, compiling) and the new scene's first frame, split in their parts.
//   hvcast-bench-upload [--backend cpu|cuda|auto] [--mib N] [--repeat R] [--size WxH]
//                       [--files CUBE...]   (default: the built-in path's 22 cubes as a user's)
#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <boost/asio.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <thread>

#include "client/uploader.h"
#include "core/data/builtin.h"
#include "core/util/cli_args.h"
#include "core/util/log.h"
#include "server/server.h"

namespace {

namespace v1 = hvcast::v1;
namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// The baseline: `bytes` sent over a loopback TCP connection and read into one buffer.
double plain_socket_copy_s(const std::string& bytes) {
  asio::io_context io;
  asio::ip::tcp::acceptor acceptor(io, {asio::ip::make_address("127.0.0.1"), 0});
  const auto port = acceptor.local_endpoint().port();
  std::string received;
  std::thread reader([&] {
    asio::ip::tcp::socket s = acceptor.accept();
    received.resize(bytes.size());
    asio::read(s, asio::buffer(received));
  });
  const auto t0 = Clock::now();
  asio::ip::tcp::socket out(io);
  out.connect({asio::ip::make_address("127.0.0.1"), port});
  asio::write(out, asio::buffer(bytes));
  reader.join();
  const double s = seconds_since(t0);
  if (received != bytes) std::fprintf(stderr, "hvcast-bench-upload: the copy differs\n");
  return s;
}

std::vector<std::string> builtin_cubes() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(hvc::builtin_data_dir() + "/hcn-hnc")) {
    if (e.path().string().find(".cube") != std::string::npos) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  hvc::log::init("warn");
  std::string backend = "auto";
  long long mib = 128, repeat = 5;
  int width = 1280, height = 720;
  std::vector<std::string> files;
  hvc::ArgCursor args(argc, argv);
  while (!args.done()) {
    const std::string flag(args.flag());
    if (flag == "--files") {  // every argument after it, up to the next flag
      args.skip();
      while (!args.done() && args.flag().rfind("--", 0) != 0) {
        files.emplace_back(args.flag());
        args.skip();
      }
      continue;
    }
    auto v = args.value();
    hvc::Status s = v.status();
    if (s.ok() && flag == "--backend") {
      backend = std::string(*v);
    } else if (s.ok() && (flag == "--mib" || flag == "--repeat")) {
      auto n = hvc::parse_integer_arg(flag, *v, 1, 16384);
      s = n.status();
      if (n.ok()) (flag == "--mib" ? mib : repeat) = *n;
    } else if (s.ok() && flag == "--size") {
      auto size = hvc::parse_size_arg(flag, *v);
      s = size.status();
      if (size.ok()) width = size->width, height = size->height;
    } else if (s.ok()) {
      s = hvc::invalid_argument("unknown option '" + flag + "'");
    }
    if (!s.ok()) {
      std::fprintf(stderr,
                   "hvcast-bench-upload: %s\nusage: hvcast-bench-upload [--backend B] [--mib N] "
                   "[--repeat R] [--size WxH] [--files CUBE...]\n",
                   s.message().c_str());
      return 2;
    }
  }
  auto kind = hvc::parse_backend_kind(backend);
  if (!kind.ok()) {
    std::fprintf(stderr, "hvcast-bench-upload: %s\n", kind.status().message().c_str());
    return 2;
  }
  auto pool = hvc::server::make_device_pool(*kind, "all");
  if (!pool.ok()) {
    std::fprintf(stderr, "hvcast-bench-upload: %s\n", pool.status().to_string().c_str());
    return 1;
  }
  hvc::server::ServerConfig config;
  config.listen = "127.0.0.1:0";
  // Every round's file stays (in memory) until the run ends.
  config.max_upload_bytes_per_client = std::size_t(mib * repeat + 256) << 20;
  config.max_upload_bytes = config.max_upload_bytes_per_client;
  config.max_scene_bytes_total = config.max_upload_bytes + (std::size_t(8) << 30);
  config.max_scenes_per_client = 64;
  auto server = hvc::server::RunningServer::start(config, **pool);
  if (!server.ok()) {
    std::fprintf(stderr, "hvcast-bench-upload: %s\n", server.status().to_string().c_str());
    return 1;
  }
  hvc::client::OpenChannel channel;
  grpc::ChannelArguments a;
  a.SetMaxReceiveMessageSize(64 << 20);
  channel.channel = grpc::CreateCustomChannel("127.0.0.1:" + std::to_string((*server)->port()),
                                              grpc::InsecureChannelCredentials(), a);
  auto stub = v1::HvcastService::NewStub(channel.channel);
  std::printf("== uploads over loopback gRPC, %s\n", (*pool)->describe().c_str());

  // 1. Throughput, each round a fresh file (new bytes, new digest) against the socket copy.
  std::mt19937_64 random(42);
  std::vector<double> socket_mibs, upload_mibs, digest_mibs;
  for (long long r = 0; r < repeat; ++r) {
    hvc::client::LocalFile f;
    f.name = "random-" + std::to_string(r) + ".bin";
    f.bytes.resize(std::size_t(mib) << 20);
    for (std::size_t i = 0; i + 8 <= f.bytes.size(); i += 8) {
      const std::uint64_t x = random();
      std::memcpy(f.bytes.data() + i, &x, 8);
    }
    socket_mibs.push_back(double(mib) / plain_socket_copy_s(f.bytes));
    const auto t_digest = Clock::now();
    f.sha256 = hvc::client::sha256_hex(f.bytes);
    digest_mibs.push_back(double(mib) / seconds_since(t_digest));
    const auto t0 = Clock::now();
    auto sent = hvc::client::upload_files(*stub, channel, {f});
    if (!sent.ok()) {
      std::fprintf(stderr, "hvcast-bench-upload: %s\n", sent.status().to_string().c_str());
      return 1;
    }
    upload_mibs.push_back(double(mib) / seconds_since(t0));
  }
  const double socket = median(socket_mibs), upload = median(upload_mibs);
  std::printf(
      "throughput, %lld MiB, median of %lld: plain TCP copy %.0f MiB/s; upload (1 MiB "
      "chunks, server checks SHA-256) %.0f MiB/s = %.2fx the copy; the client's own SHA-256 "
      "%.0f MiB/s beforehand\n",
      mib, repeat, socket, upload, upload / socket, median(digest_mibs));

  // 2. The last byte to the first frame.
  if (files.empty()) files = builtin_cubes();
  auto local = hvc::client::read_local_files(files);
  if (!local.ok()) {
    std::fprintf(stderr, "hvcast-bench-upload: %s\n", local.status().message().c_str());
    return 1;
  }
  std::size_t bytes = 0;
  for (const auto& f : *local) bytes += f.bytes.size();
  std::vector<double> upload_ms, make_ms, frame_ms, total_ms;
  for (long long r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    auto sent = hvc::client::upload_files(*stub, channel, *local);
    if (!sent.ok()) return 1;
    upload_ms.push_back(1e3 * seconds_since(t0));
    const auto last_byte = Clock::now();
    const std::string name = "bench-" + std::to_string(r);
    auto made = hvc::client::make_scene(*stub, channel, name, *local, true);
    if (!made.ok()) {
      std::fprintf(stderr, "hvcast-bench-upload: %s\n", made.status().to_string().c_str());
      return 1;
    }
    make_ms.push_back(1e3 * seconds_since(last_byte));
    const auto t_frame = Clock::now();
    grpc::ClientContext ctx;
    v1::FrameRequest frame;
    frame.set_scene(name);
    frame.set_time(0.5);
    frame.mutable_camera()->set_frame_scene(true);
    frame.mutable_image()->set_width(width);
    frame.mutable_image()->set_height(height);
    frame.mutable_image()->set_quality(v1::INTERACTIVE);
    v1::Frame out;
    const grpc::Status s = stub->RenderFrame(&ctx, frame, &out);
    if (!s.ok()) {
      std::fprintf(stderr, "hvcast-bench-upload: RenderFrame: %s\n", s.error_message().c_str());
      return 1;
    }
    frame_ms.push_back(1e3 * seconds_since(t_frame));
    total_ms.push_back(1e3 * seconds_since(last_byte));
    grpc::ClientContext unload_ctx;
    v1::UnloadSceneRequest unload;
    unload.set_scene(name);
    v1::UnloadSceneResponse ignored;
    (void)stub->UnloadScene(&unload_ctx, unload, &ignored);
  }
  std::printf(
      "last byte to first frame, %zu files (%.1f MiB), %dx%d interactive, median of %lld: "
      "MakeScene %.0f ms + first frame %.0f ms = %.0f ms (the upload itself %.0f ms the "
      "first time, then held: %.1f ms)\n",
      local->size(), double(bytes) / (1 << 20), width, height, repeat, median(make_ms),
      median(frame_ms), median(total_ms), upload_ms.front(),
      upload_ms.size() > 1 ? median(std::vector<double>(upload_ms.begin() + 1, upload_ms.end()))
                           : upload_ms.front());
  (*server)->shutdown();
  return 0;
}
