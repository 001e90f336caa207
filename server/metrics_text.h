// The server's counters in Prometheus' text exposition format (version 0.0.4), for /metrics:
// counters end in _total, times are histograms in seconds, refusals are labelled by reason.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "server/device_pool.h"
#include "server/metrics.h"

namespace hvc::server {

// What the counters do not hold: gauges read when scraped.
struct MetricsGauges {
  int sessions = 0, shared_sessions = 0;
  std::string backend, jpeg_encoder;
  std::optional<std::uint64_t> gpu_memory_used_bytes, gpu_memory_total_bytes;  // all devices
  std::vector<DeviceLoad> devices;  // sessions and requests placed on each
};

std::string prometheus_text(const Metrics& metrics, const MetricsGauges& gauges);

// A label value escaped as the format asks (backslash, double quote, newline).
std::string prometheus_label(const std::string& value);

}  // namespace hvc::server
