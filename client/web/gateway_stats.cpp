#include "client/web/gateway_stats.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "core/util/json_writer.h"

namespace hvc::web {

std::int64_t steady_now_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void GatewayStats::record_frame_delay(std::int64_t microseconds) {
  std::lock_guard lock(delay_mutex_);
  delays_[delay_count_ % kDelaySamples] = microseconds;
  ++delay_count_;
}

void GatewayStats::reset_frame_delays() {
  std::lock_guard lock(delay_mutex_);
  delay_count_ = 0;
}

namespace {

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double percentile_ms(std::vector<std::int64_t>& v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = std::min(v.size() - 1, static_cast<std::size_t>(p * double(v.size() - 1) + 0.5));
  return double(v[i]) / 1e3;
}

}  // namespace

std::string GatewayStats::json(int grpc_calls_in_flight) const {
  std::vector<std::int64_t> delays;
  {
    std::lock_guard lock(delay_mutex_);
    delays.assign(delays_.begin(), delays_.begin() + std::min(delay_count_, kDelaySamples));
  }
  const auto frames = frames_forwarded.load();
  const double cpu = process_cpu_seconds();
  JsonWriter w;
  w.begin_object();
  w.key("tabs_open").value(tabs_open.load());
  w.key("tabs_total").value(static_cast<long long>(tabs_total.load()));
  w.key("tabs_refused").value(static_cast<long long>(tabs_refused.load()));
  w.key("tabs_closed_unread").value(static_cast<long long>(tabs_closed_unread.load()));
  w.key("requests_refused").value(static_cast<long long>(requests_refused.load()));
  w.key("server_connections").value(server_connections.load());
  w.key("frames_forwarded").value(static_cast<long long>(frames));
  w.key("frames_dropped").value(static_cast<long long>(frames_dropped.load()));
  w.key("audio_forwarded").value(static_cast<long long>(audio_forwarded.load()));
  w.key("audio_dropped").value(static_cast<long long>(audio_dropped.load()));
  w.key("updates_forwarded").value(static_cast<long long>(updates_forwarded.load()));
  w.key("updates_refused").value(static_cast<long long>(updates_refused.load()));
  w.key("bytes_to_tabs").value(static_cast<long long>(bytes_to_tabs.load()));
  w.key("grpc_calls_in_flight").value(grpc_calls_in_flight);
  w.key("cpu_seconds").value(cpu);
  w.key("frame_delay_samples").value(static_cast<long long>(delays.size()));
  w.key("frame_delay_p50_ms").value(percentile_ms(delays, 0.5));
  w.key("frame_delay_p99_ms").value(percentile_ms(delays, 0.99));
  w.end_object();
  return w.str();
}

}  // namespace hvc::web
