// Server counters, readable through GetStats, scraped as Prometheus text (server/metrics_text.h)
// and logged on shutdown.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace hvc::server {

// Counts of observations at or below each bucket's upper bound (cumulative when written), and
// their sum: a Prometheus histogram, lock-free.
class Histogram {
 public:
  static constexpr std::array<double, 12> kBoundsMs = {0.5, 1,   2,   5,   10,   20,
                                                       50,  100, 200, 500, 1000, 5000};
  void observe(double ms) {
    std::size_t b = 0;
    while (b < kBoundsMs.size() && ms > kBoundsMs[b]) ++b;
    ++counts_[b];
    sum_us_ += static_cast<std::uint64_t>(ms > 0 ? ms * 1000.0 : 0.0);
  }
  // Observations in bucket b alone (b == kBoundsMs.size(): above the last bound).
  std::uint64_t bucket(std::size_t b) const { return counts_[b]; }
  double sum_ms() const { return double(sum_us_) / 1000.0; }

 private:
  std::array<std::atomic<std::uint64_t>, kBoundsMs.size() + 1> counts_{};
  std::atomic<std::uint64_t> sum_us_{0};
};

// Why requests were refused: the gRPC status code they got (0..16), or the update rate limit.
inline constexpr int kRefusalReasons = 18;
inline constexpr int kRefusedByRateLimit = 17;

struct Metrics {
  std::atomic<std::uint64_t> frames_rendered{0}, frames_sent{0}, frames_skipped{0};
  std::atomic<std::uint64_t> audio_packets_sent{0}, requests_refused{0};
  std::atomic<std::uint64_t> render_us_total{0}, encode_us_total{0};
  std::atomic<std::uint64_t> pool_hits{0}, pool_misses{0};
  std::atomic<int> clients{0};
  Histogram render_ms, encode_ms;
  std::array<std::atomic<std::uint64_t>, kRefusalReasons> refused_by{};

  // A refused request, by the gRPC status code it got (or kRefusedByRateLimit).
  void refuse(int reason) {
    ++requests_refused;
    ++refused_by[static_cast<std::size_t>(reason >= 0 && reason < kRefusalReasons ? reason : 2)];
  }
};

}  // namespace hvc::server
