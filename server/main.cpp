// hvcast-server: serves HyperVolume scenes as JPEG frames and Opus audio over gRPC.
#include <cctype>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "core/util/api_token.h"
#include "core/util/cli_args.h"
#include "core/util/log.h"
#include "core/util/tool_main.h"
#include "server/server.h"

namespace {

constexpr const char* kUsage =
    "usage: hvcast-server [--listen ADDR] [--metrics-listen ADDR] [--backend cpu|cuda|auto]\n"
    "                     [--devices all|N,M,...] [--scenes DIR] [--replica-id NAME]\n"
    "                     [--max-side PX] [--max-pixels N] [--max-sessions N] [--max-viewers N]\n"
    "                     [--max-message-mb N] [--max-update-rate N] [--encode-threads N]\n"
    "                     [--render-workers N] [--batch-workers N] [--max-frame-gsamples G]\n"
    "                     [--max-upload-mb-per-client N] [--max-upload-mb N]\n"
    "                     [--max-upload-files-per-client N] [--upload-expiry-s S]\n"
    "                     [--api-token-file FILE | --api-token TOKEN]\n"
    "                     [--tls-cert PEM --tls-key PEM [--tls-client-ca PEM]]\n"
    "                     [--log-level debug|info|warn]\n"
    "  Serves the built-in scenes (and the *.json scene files of DIR) on ADDR\n"
    "  (default 127.0.0.1:50051). CUDA where a GPU exists, else the CPU backend (auto).\n"
    "  --devices: the CUDA devices to render on (default all); each session is placed on the\n"
    "  least loaded one.\n"
    "  With a token, every call needs 'authorization: Bearer TOKEN' metadata; the token is the\n"
    "  first line of --api-token-file, else $HVCAST_API_TOKEN, else --api-token (which ps shows).\n"
    "  --tls-cert/--tls-key serve TLS; --tls-client-ca also requires client certificates.\n"
    "  --metrics-listen HOST:PORT serves Prometheus' /metrics there (plain HTTP: keep it inside).\n"
    "  --replica-id NAME: this server behind a proxy; shared sessions are routed to it by name.\n"
    "  Each flag may come from the environment instead: HVCAST_LISTEN, HVCAST_TLS_CERT, ...\n"
    "  --max-frame-gsamples: frames whose cost bound is higher are refused (0: the backend's).\n"
    "  Uploads (Upload, MakeScene) live in memory: per client 1024 MiB and 1000 files, 4096 MiB\n"
    "  in all; a file no loaded scene uses goes after --upload-expiry-s (3600).\n"
    "  SIGINT/SIGTERM end every stream with UNAVAILABLE and stop.\n";

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

}  // namespace

// Every flag may also come from the environment, as a container is configured: HVCAST_LISTEN for
// --listen, HVCAST_TLS_CERT for --tls-cert, and so on (the token from $HVCAST_API_TOKEN or
// HVCAST_API_TOKEN_FILE, a mounted secret). Flags on the command line come after, and win.
static std::vector<std::string> environment_flags() {
  static const char* const kFlags[] = {"listen",         "metrics-listen",
                                       "backend",        "devices",
                                       "scenes",         "replica-id",
                                       "max-side",       "max-pixels",
                                       "max-sessions",   "max-viewers",
                                       "max-message-mb", "max-update-rate",
                                       "encode-threads", "render-workers",
                                       "batch-workers",  "max-frame-gsamples",
                                       "api-token-file", "tls-cert",
                                       "tls-key",        "tls-client-ca",
                                       "log-level",      "max-upload-mb-per-client",
                                       "max-upload-mb",  "max-upload-files-per-client",
                                       "upload-expiry-s"};
  std::vector<std::string> out;
  for (const char* flag : kFlags) {
    std::string name = "HVCAST_";
    for (const char* c = flag; *c != 0; ++c) name += *c == '-' ? '_' : char(std::toupper(*c));
    if (const char* value = std::getenv(name.c_str()); value != nullptr && *value != 0) {
      out.push_back(std::string("--") + flag);
      out.push_back(value);
    }
  }
  return out;
}

int main(int argc, char** argv) {
  hvc::server::ServerConfig config;
  std::string level = "info", token_flag, token_file;
  std::vector<std::string> from_environment = environment_flags();
  std::vector<char*> merged{argv[0]};
  for (auto& a : from_environment) merged.push_back(a.data());
  for (int i = 1; i < argc; ++i) merged.push_back(argv[i]);
  hvc::ArgCursor args(static_cast<int>(merged.size()), merged.data());
  auto parse = [&]() -> hvc::Status {
    while (!args.done()) {
      const std::string flag(args.flag());
      HVC_ASSIGN_OR_RETURN(const std::string_view v, args.value());
      if (flag == "--listen") {
        config.listen = v;
      } else if (flag == "--metrics-listen") {
        config.metrics_listen = v;
      } else if (flag == "--replica-id") {
        HVC_RETURN_IF_ERROR(hvc::server::check_replica_id(v));
        config.replica_id = v;
      } else if (flag == "--backend") {
        HVC_ASSIGN_OR_RETURN(config.backend, hvc::parse_backend_kind(v));
      } else if (flag == "--devices") {
        if (v.empty())
          return hvc::invalid_argument("--devices: expected 'all' or ordinals like 0,2");
        config.devices = v;
      } else if (flag == "--scenes") {
        config.scenes_dir = v;
      } else if (flag == "--max-side") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 16, 8192));
        config.max_side = static_cast<int>(n);
      } else if (flag == "--max-pixels") {
        HVC_ASSIGN_OR_RETURN(config.max_pixels,
                             hvc::parse_integer_arg(flag, v, 256, 8192LL * 8192));
      } else if (flag == "--max-sessions") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 1, 100000));
        config.max_sessions = static_cast<int>(n);
      } else if (flag == "--max-viewers") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 1, 100000));
        config.max_viewers = static_cast<int>(n);
      } else if (flag == "--max-message-mb") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 4, 1024));
        config.max_message_bytes = static_cast<int>(n << 20);
      } else if (flag == "--max-update-rate") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 1, 1000000));
        config.max_updates_per_second = double(n);
      } else if (flag == "--encode-threads") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 1, 256));
        config.encode_threads = static_cast<int>(n);
      } else if (flag == "--render-workers") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 1, 64));
        config.render_workers = static_cast<int>(n);
      } else if (flag == "--batch-workers") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 1, 64));
        config.batch_workers = static_cast<int>(n);
      } else if (flag == "--max-frame-gsamples") {
        HVC_ASSIGN_OR_RETURN(const double g, hvc::parse_number_arg(flag, v));
        if (!(g >= 0.0 && g <= 1e6)) {
          return hvc::invalid_argument("--max-frame-gsamples must be in [0, 1e6]");
        }
        config.max_frame_samples = g * 1e9;
      } else if (flag == "--max-upload-mb-per-client" || flag == "--max-upload-mb") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 1, 1 << 20));
        (flag == "--max-upload-mb" ? config.max_upload_bytes : config.max_upload_bytes_per_client) =
            static_cast<std::size_t>(n) << 20;
      } else if (flag == "--max-upload-files-per-client") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 1, 1000000));
        config.max_upload_files_per_client = static_cast<int>(n);
      } else if (flag == "--upload-expiry-s") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 1, 86400 * 365));
        config.upload_expiry_s = static_cast<int>(n);
      } else if (flag == "--api-token") {
        token_flag = v;
      } else if (flag == "--api-token-file") {
        token_file = v;
      } else if (flag == "--tls-cert") {
        config.tls_cert_file = v;
      } else if (flag == "--tls-key") {
        config.tls_key_file = v;
      } else if (flag == "--tls-client-ca") {
        config.tls_client_ca_file = v;
      } else if (flag == "--log-level") {
        level = v;
      } else {
        return hvc::invalid_argument("unknown option '" + flag + "'");
      }
    }
    HVC_ASSIGN_OR_RETURN(config.api_token, hvc::resolve_api_token(token_flag, token_file));
    return hvc::ok_status();
  };
  auto run = [&] {
    hvc::log::init(level);
    hvc::server::keep_large_buffers_mapped();
    auto devices = hvc::server::make_device_pool(config.backend, config.devices);
    if (!devices.ok()) return hvc::tool_failure("hvcast-server", devices.status());
    hvc::log::get("server")->info("rendering on {}", (*devices)->describe());
    auto server = hvc::server::RunningServer::start(config, **devices);
    if (!server.ok()) return hvc::tool_failure("hvcast-server", server.status());
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    hvc::log::get("server")->info("shutting down");
    (*server)->shutdown();
    return 0;
  };
  return hvc::tool_main("hvcast-server", kUsage, argc, argv, parse, run);
}
