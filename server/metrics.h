// Server counters, readable through GetStats and logged on shutdown.
#pragma once

#include <atomic>
#include <cstdint>

namespace hvc::server {

struct Metrics {
  std::atomic<std::uint64_t> frames_rendered{0}, frames_sent{0}, frames_skipped{0};
  std::atomic<std::uint64_t> audio_packets_sent{0}, requests_refused{0};
  std::atomic<std::uint64_t> render_us_total{0}, encode_us_total{0};
  std::atomic<std::uint64_t> pool_hits{0}, pool_misses{0};
  std::atomic<int> clients{0};
};

}  // namespace hvc::server
