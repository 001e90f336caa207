// A streaming client for the benchmarks and the soak test: one Interact stream that attaches,
// sends camera updates at a rate and counts the frames and update-to-frame latencies that come
// back, over real gRPC.
#pragma once

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "hvcast/v1/service.grpc.pb.h"

namespace hvc::streamtest {

namespace v1 = hvcast::v1;
using Clock = std::chrono::steady_clock;

inline std::int64_t now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now().time_since_epoch())
      .count();
}

inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size() - 1) + 0.5))];
}

inline v1::Camera orbit_camera(double azimuth) {
  v1::Camera c;
  c.set_frame_scene(true);
  c.set_azimuth_deg(azimuth);
  c.set_elevation_deg(25);
  return c;
}

struct ClientResult {
  int frames = 0;
  double seconds = 0;
  std::vector<double> latency_ms;
  std::uint64_t skipped = 0;
  // Over the measured frames: the server's GPU kernel time (negative per frame on the CPU) and
  // JPEG encoding time, as each frame's timings report them.
  double kernel_ms = 0, encode_ms = 0;
  bool ok = true;
  std::string error;
  double fps() const { return seconds > 0 ? frames / seconds : 0; }
};

// What the client's updates move: the camera (orbiting), or the scene's time (a sweep along the
// path, every update a new time, so every frame follows a re-evaluation).
enum class ClientMoves { kCamera, kTime };

// One Interact stream: attaches, sends updates at `rate` Hz (0: none) for `seconds`, and counts
// what arrives.
inline ClientResult run_client(std::shared_ptr<grpc::Channel> channel, const v1::Attach& attach,
                               double rate, double seconds,
                               ClientMoves moves = ClientMoves::kCamera) {
  ClientResult r;
  auto stub = v1::HvcastService::NewStub(channel);
  grpc::ClientContext ctx;
  auto stream = stub->Interact(&ctx);
  v1::ClientUpdate first;
  first.set_client_sequence(1);
  *first.mutable_attach() = attach;
  if (!stream->Write(first)) {
    r.ok = false;
    r.error = stream->Finish().error_message();
    return r;
  }
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration<double>(seconds);
  std::thread writer([&] {
    std::uint64_t seq = 1;
    auto next = Clock::now();
    const auto period = std::chrono::nanoseconds(rate > 0 ? static_cast<long long>(1e9 / rate) : 0);
    while (Clock::now() < end) {
      if (rate > 0) {
        v1::ClientUpdate u;
        u.set_client_sequence(++seq);
        u.set_client_time_us(now_us());
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        if (moves == ClientMoves::kTime) {
          u.set_time(0.05 + 0.9 * std::fmod(static_cast<double>(seq) * 0.00137, 1.0));
        } else {
          *u.mutable_camera() = orbit_camera(20.0 + 30.0 * elapsed);
        }
        if (!stream->Write(u)) break;
        next += period;
        std::this_thread::sleep_until(next);
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    stream->WritesDone();
  });
  v1::ServerEvent e;
  std::uint64_t last = 0;
  const auto measure_from = start + std::chrono::milliseconds(300);  // warm-up excluded
  int frames_after = 0;
  while (stream->Read(&e)) {
    if (!e.has_frame()) continue;
    const auto now = Clock::now();
    const auto& f = e.frame();
    if (now >= measure_from && now <= end) {
      ++frames_after;
      r.kernel_ms += f.timings().kernel_ms();
      r.encode_ms += f.timings().encode_ms();
    }
    r.skipped = f.frames_skipped();
    if (f.update_sequence() > last && f.update_client_time_us() > 0) {
      last = f.update_sequence();
      if (now >= measure_from)
        r.latency_ms.push_back(double(now_us() - f.update_client_time_us()) / 1e3);
    }
  }
  writer.join();
  const grpc::Status s = stream->Finish();
  if (!s.ok()) {
    r.ok = false;
    r.error = s.error_message();
  }
  r.frames = frames_after;
  r.seconds = std::chrono::duration<double>(end - measure_from).count();
  return r;
}

}  // namespace hvc::streamtest
