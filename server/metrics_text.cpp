#include "server/metrics_text.h"

#include <grpcpp/support/status.h>

#include <cstdio>

namespace hvc::server {
namespace {

const char* reason_name(int reason) {
  static const char* const kNames[kRefusalReasons] = {"OK",
                                                      "CANCELLED",
                                                      "UNKNOWN",
                                                      "INVALID_ARGUMENT",
                                                      "DEADLINE_EXCEEDED",
                                                      "NOT_FOUND",
                                                      "ALREADY_EXISTS",
                                                      "PERMISSION_DENIED",
                                                      "RESOURCE_EXHAUSTED",
                                                      "FAILED_PRECONDITION",
                                                      "ABORTED",
                                                      "OUT_OF_RANGE",
                                                      "UNIMPLEMENTED",
                                                      "INTERNAL",
                                                      "UNAVAILABLE",
                                                      "DATA_LOSS",
                                                      "UNAUTHENTICATED",
                                                      "update_rate_limit"};
  return kNames[reason];
}

void family(std::string& out, const char* name, const char* type, const char* help) {
  out += "# HELP ";
  out += name;
  out += ' ';
  out += help;
  out += "\n# TYPE ";
  out += name;
  out += ' ';
  out += type;
  out += '\n';
}

void sample(std::string& out, const std::string& name, double value) {
  char number[64];
  std::snprintf(number, sizeof number, "%.17g", value);
  out += name;
  out += ' ';
  out += number;
  out += '\n';
}

void counter(std::string& out, const char* name, const char* help, std::uint64_t value) {
  family(out, name, "counter", help);
  sample(out, name, double(value));
}

void gauge(std::string& out, const char* name, const char* help, double value) {
  family(out, name, "gauge", help);
  sample(out, name, value);
}

void histogram(std::string& out, const char* name, const char* help, const Histogram& h) {
  family(out, name, "histogram", help);
  std::uint64_t cumulative = 0;
  for (std::size_t b = 0; b <= Histogram::kBoundsMs.size(); ++b) {
    cumulative += h.bucket(b);
    char le[32];
    if (b < Histogram::kBoundsMs.size()) {
      std::snprintf(le, sizeof le, "%g", Histogram::kBoundsMs[b] / 1000.0);
    } else {
      std::snprintf(le, sizeof le, "+Inf");
    }
    sample(out, std::string(name) + "_bucket{le=\"" + le + "\"}", double(cumulative));
  }
  sample(out, std::string(name) + "_sum", h.sum_ms() / 1000.0);
  sample(out, std::string(name) + "_count", double(cumulative));
}

}  // namespace

std::string prometheus_label(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out;
}

std::string prometheus_text(const Metrics& m, const MetricsGauges& g) {
  std::string out;
  family(out, "hvcast_info", "gauge", "The backend rendering and the JPEG encoder, as labels.");
  sample(out,
         "hvcast_info{backend=\"" + prometheus_label(g.backend) + "\",jpeg_encoder=\"" +
             prometheus_label(g.jpeg_encoder) + "\"}",
         1);
  gauge(out, "hvcast_sessions", "Live sessions, private and shared.", g.sessions);
  gauge(out, "hvcast_shared_sessions", "Live shared sessions.", g.shared_sessions);
  gauge(out, "hvcast_clients", "Open Interact and RenderSequence streams.", m.clients.load());
  counter(out, "hvcast_frames_rendered_total", "Frames ray cast.", m.frames_rendered);
  counter(out, "hvcast_frames_sent_total", "Frames sent to clients.", m.frames_sent);
  counter(out, "hvcast_frames_skipped_total",
          "Frames a slow stream did not receive (latest frame wins).", m.frames_skipped);
  counter(out, "hvcast_audio_packets_sent_total", "Opus packets sent.", m.audio_packets_sent);
  histogram(out, "hvcast_render_seconds", "Time to ray cast one frame, wall clock.", m.render_ms);
  histogram(out, "hvcast_encode_seconds", "Time to JPEG-encode one frame.", m.encode_ms);
  family(out, "hvcast_requests_refused_total", "counter",
         "Requests and updates refused, by the gRPC status they got or the update rate limit.");
  for (int r = 0; r < kRefusalReasons; ++r) {
    const std::uint64_t n = m.refused_by[static_cast<std::size_t>(r)];
    if (n == 0 && r != static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT)) continue;
    sample(out, std::string("hvcast_requests_refused_total{reason=\"") + reason_name(r) + "\"}",
           double(n));
  }
  counter(out, "hvcast_buffer_pool_hits_total", "Frame buffers reused.", m.pool_hits);
  counter(out, "hvcast_buffer_pool_misses_total", "Frame buffers allocated.", m.pool_misses);
  if (g.gpu_memory_used_bytes && g.gpu_memory_total_bytes) {
    gauge(out, "hvcast_gpu_memory_used_bytes", "Device memory in use (all processes).",
          double(*g.gpu_memory_used_bytes));
    gauge(out, "hvcast_gpu_memory_total_bytes", "Device memory.",
          double(*g.gpu_memory_total_bytes));
  }
  if (!g.devices.empty()) {
    family(out, "hvcast_device_sessions", "gauge", "Sessions placed on each device.");
    for (std::size_t i = 0; i < g.devices.size(); ++i) {
      sample(out, "hvcast_device_sessions{device=\"" + std::to_string(i) + "\"}",
             g.devices[i].sessions);
    }
    family(out, "hvcast_device_requests", "gauge",
           "Unary frames and sequences rendering on each device.");
    for (std::size_t i = 0; i < g.devices.size(); ++i) {
      sample(out, "hvcast_device_requests{device=\"" + std::to_string(i) + "\"}",
             g.devices[i].requests);
    }
  }
  return out;
}

}  // namespace hvc::server
