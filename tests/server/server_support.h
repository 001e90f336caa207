// End-to-end test support: a real hvcast server on a loopback port the OS picks, on the CPU
// backend unless a test hands it another (the CUDA runs of the renderer are covered by the core
// suite), and clients over real gRPC channels.
#pragma once

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "core/backend/backend.h"
#include "core/image/image_io.h"
#include "hvcast/v1/service.grpc.pb.h"
#include "server/server.h"

namespace hvc::testing {

class TestServer {
 public:
  explicit TestServer(server::ServerConfig config = {}, std::unique_ptr<Backend> backend = {}) {
    std::vector<std::unique_ptr<Backend>> one;
    one.push_back(backend ? std::move(backend) : make_cpu_backend());
    start(std::move(config), std::make_unique<server::DevicePool>(std::move(one)));
  }
  // On several devices (CPU backends standing in for GPUs, tests/server/device_pool_test.cpp).
  TestServer(server::ServerConfig config, std::unique_ptr<server::DevicePool> devices) {
    start(std::move(config), std::move(devices));
  }
  ~TestServer() {
    if (server_) server_->shutdown(1000);
  }
  const std::string& address() const { return address_; }
  server::RunningServer& server() { return *server_; }

  std::shared_ptr<grpc::Channel> channel(const grpc::ChannelArguments& extra = {}) const {
    return channel(grpc::InsecureChannelCredentials(), extra);
  }
  std::shared_ptr<grpc::Channel> channel(std::shared_ptr<grpc::ChannelCredentials> credentials,
                                         const grpc::ChannelArguments& extra = {}) const {
    grpc::ChannelArguments args = extra;
    args.SetMaxReceiveMessageSize(64 << 20);
    return grpc::CreateCustomChannel(address_, credentials, args);
  }
  std::unique_ptr<hvcast::v1::HvcastService::Stub> stub(
      const grpc::ChannelArguments& extra = {}) const {
    return hvcast::v1::HvcastService::NewStub(channel(extra));
  }

 private:
  void start(server::ServerConfig config, std::unique_ptr<server::DevicePool> devices) {
    config.listen = "127.0.0.1:0";
    config.refine_after_ms = 80;
    devices_ = std::move(devices);
    auto s = server::RunningServer::start(config, *devices_);
    EXPECT_TRUE(s.ok()) << s.status().to_string();
    server_ = std::move(s).value();
    address_ = "127.0.0.1:" + std::to_string(server_->port());
  }
  std::unique_ptr<server::DevicePool> devices_;
  std::unique_ptr<server::RunningServer> server_;
  std::string address_;
};

inline void set_deadline(grpc::ClientContext& ctx, int seconds) {
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
}

inline hvcast::v1::Camera framing(double azimuth = 20, double elevation = 25) {
  hvcast::v1::Camera c;
  c.set_frame_scene(true);
  c.set_azimuth_deg(azimuth);
  c.set_elevation_deg(elevation);
  return c;
}

inline hvcast::v1::ImageOptions small_image(int w = 64, int h = 48,
                                            hvcast::v1::Quality q = hvcast::v1::DRAFT) {
  hvcast::v1::ImageOptions o;
  o.set_width(w);
  o.set_height(h);
  o.set_quality(q);
  return o;
}

// Share of pixels that differ from the background colour by more than a few levels: the
// molecule's footprint in the image.
inline double molecule_share(const Rgb8Image& img) {
  const int bg[3] = {15, 15, 20};  // RenderParams' background (0.06, 0.06, 0.08) in 8 bits
  std::size_t hits = 0;
  for (std::size_t p = 0; p + 2 < img.pixels.size(); p += 3) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(img.pixels[p + c]) - bg[c]));
    hits += d > 12 ? 1 : 0;
  }
  return double(hits) / double(img.pixels.size() / 3);
}

inline hvcast::v1::ClientUpdate attach_private(const std::string& scene = "hcn-hnc",
                                               bool audio = false) {
  hvcast::v1::ClientUpdate u;
  u.set_client_sequence(1);
  auto* a = u.mutable_attach();
  a->set_scene(scene);
  a->set_time(0.5);
  *a->mutable_camera() = framing();
  *a->mutable_image() = small_image();
  a->set_audio(audio);
  return u;
}

// Reads an Interact stream on a thread, collecting frames until told to stop.
struct StreamReader {
  std::unique_ptr<grpc::ClientContext> ctx = std::make_unique<grpc::ClientContext>();
  std::unique_ptr<grpc::ClientReaderWriter<hvcast::v1::ClientUpdate, hvcast::v1::ServerEvent>>
      stream;
  std::thread thread;
  std::atomic<int> frames{0}, audio{0}, finals{0};
  std::atomic<bool> paused{false};
  std::mutex mutex;
  std::set<std::string> jpegs;
  std::vector<std::string> roles;
  std::uint64_t last_skipped = 0;
  grpc::Status status;

  void open(hvcast::v1::HvcastService::Stub& stub, const hvcast::v1::ClientUpdate& attach) {
    stream = stub.Interact(ctx.get());
    ASSERT_TRUE(stream->Write(attach));
    thread = std::thread([this] {
      hvcast::v1::ServerEvent e;
      for (;;) {
        while (paused) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        if (!stream->Read(&e)) break;
        std::lock_guard<std::mutex> lock(mutex);
        if (e.has_frame()) {
          ++frames;
          if (e.frame().quality() == hvcast::v1::FINAL) ++finals;
          jpegs.insert(e.frame().jpeg());
          last_skipped = e.frame().frames_skipped();
        } else if (e.has_audio()) {
          ++audio;
        } else if (e.has_notice()) {
          roles.push_back(e.notice().role());
        }
      }
    });
  }
  void close() {
    stream->WritesDone();
    thread.join();
    status = stream->Finish();
  }
  bool wait_for(const std::function<bool()>& done, int ms = 10000) {
    for (int i = 0; i < ms / 10; ++i) {
      if (done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return done();
  }
};

// An attach to a shared session with one of its tokens.
inline hvcast::v1::ClientUpdate join_shared(const hvcast::v1::SessionTokens& tokens,
                                            const std::string& token) {
  hvcast::v1::ClientUpdate u;
  u.mutable_attach()->set_session_id(tokens.session_id());
  u.mutable_attach()->set_token(token);
  return u;
}

inline hvcast::v1::ClientUpdate camera_update(std::uint64_t seq, double azimuth) {
  hvcast::v1::ClientUpdate u;
  u.set_client_sequence(seq);
  *u.mutable_camera() = framing(azimuth, 20);
  return u;
}

}  // namespace hvc::testing
