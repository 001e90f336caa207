// The gateway's counters, shared by its tabs (atomics: tabs update them from their strands and
// gRPC threads), and the time frames spend inside the gateway, from the server's last byte to
// the tab's socket, over the most recent frames.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

namespace hvc::web {

class GatewayStats {
 public:
  std::atomic<int> tabs_open{0};
  std::atomic<std::uint64_t> tabs_total{0}, tabs_refused{0};
  // Tabs closed because their messages waited beyond the bound (they stopped reading).
  std::atomic<std::uint64_t> tabs_closed_unread{0};
  // HTTP requests refused for their Host or Origin.
  std::atomic<std::uint64_t> requests_refused{0};
  // Connections to the server: one for the HTTP API, and the tabs' (one a tab with a stream,
  // kept for the next tab when it goes).
  std::atomic<int> server_connections{1};
  std::atomic<std::uint64_t> frames_forwarded{0}, frames_dropped{0};
  std::atomic<std::uint64_t> audio_forwarded{0}, audio_dropped{0};
  std::atomic<std::uint64_t> updates_forwarded{0}, updates_refused{0};
  std::atomic<std::uint64_t> bytes_to_tabs{0};

  // received_us to written_us of one frame (steady clock).
  void record_frame_delay(std::int64_t microseconds);
  // Forgets the delays recorded so far (a benchmark's round starts).
  void reset_frame_delays();

  // The counters, the delay's p50/p99 over the last frames, the process's CPU time per
  // forwarded frame and the gRPC calls in flight (counted elsewhere), as a JSON object.
  std::string json(int grpc_calls_in_flight) const;

 private:
  static constexpr std::size_t kDelaySamples = 4096;
  mutable std::mutex delay_mutex_;
  std::array<std::int64_t, kDelaySamples> delays_{};
  std::size_t delay_count_ = 0;  // ever recorded; the ring holds the last kDelaySamples
};

std::int64_t steady_now_us();

}  // namespace hvc::web
