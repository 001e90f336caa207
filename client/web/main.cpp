// hvcast-web: serves the browser client and bridges each tab to the hvcast server.
//   hvcast-web --server 127.0.0.1:50051 --listen 127.0.0.1:8080
// then open http://127.0.0.1:8080/?scene=hcn-hnc
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

#include "client/web/gateway.h"
#include "core/util/cli_args.h"
#include "core/util/tool_main.h"

namespace {

constexpr const char* kUsage =
    "usage: hvcast-web [--listen HOST:PORT] [--web-root DIR] [--threads N] [--max-tabs N]\n"
    "                  [--allow-origin ORIGIN]... [--allow-host NAME]... [--max-tab-pixels N]\n"
    "                  [--max-upload-mb N]\n"
    "                  [--log-level L] [CONNECTION FLAGS]\n"
    "  --listen HOST:PORT   where browsers connect (127.0.0.1:8080; port 0 picks one)\n"
    "  --web-root DIR       serve the page from DIR instead of the built-in copy\n"
    "  --threads N          I/O threads (0: one per core)\n"
    "  --max-tabs N         browser tabs at once (256)\n"
    "  --allow-origin O     a page origin (scheme://host:port) that may open tabs, besides the\n"
    "                       gateway's own, and create shared sessions\n"
    "  --allow-host NAME    a host name the gateway is reached by (IP addresses and localhost\n"
    "                       always are); requests naming any other host are refused (DNS\n"
    "                       rebinding)\n"
    "  --max-tab-pixels N   the most pixels one tab's frames may have (1920x1080 = 2073600)\n"
    "  --max-upload-mb N    the largest file a page may upload (512)\n"
    "  --log-level L        trace, debug, info (the default), warn, error\n"
    "Open http://HOST:PORT/?scene=hcn-hnc for a private session.\n"
    "connection flags (to the hvcast server):\n";

}  // namespace

int main(int argc, char** argv) {
  hvc::web::GatewayConfig config;
  std::string log_level = "info";
  auto parse = [&]() -> hvc::Status {
    hvc::ArgCursor args(argc, argv);
    while (!args.done()) {
      const std::string flag(args.flag());
      HVC_ASSIGN_OR_RETURN(const std::string_view value, args.value());
      const std::string v(value);
      if (config.server.set(flag, v)) continue;
      if (flag == "--listen") {
        config.listen = v;
      } else if (flag == "--web-root") {
        config.web_root = v;
      } else if (flag == "--allow-origin") {
        config.allowed_origins.push_back(v);
      } else if (flag == "--allow-host") {
        if (hvc::web::host_name_of(v).empty()) {
          return hvc::invalid_argument("--allow-host: expected a host name, got " +
                                       hvc::quote_input(v));
        }
        config.allowed_hosts.push_back(v);
      } else if (flag == "--max-upload-mb") {
        HVC_ASSIGN_OR_RETURN(const long long mb, hvc::parse_integer_arg(flag, v, 1, 1 << 20));
        config.max_upload_bytes = static_cast<std::uint64_t>(mb) << 20;
      } else if (flag == "--max-tab-pixels") {
        HVC_ASSIGN_OR_RETURN(config.tab_limits.max_pixels,
                             hvc::parse_integer_arg(flag, v, 1, 3840LL * 2160));
      } else if (flag == "--log-level") {
        log_level = v;
      } else if (flag == "--threads" || flag == "--max-tabs") {
        HVC_ASSIGN_OR_RETURN(const long long n, hvc::parse_integer_arg(flag, v, 0, 100000));
        (flag == "--threads" ? config.threads : config.max_tabs) = static_cast<int>(n);
      } else {
        return hvc::invalid_argument("unknown flag " + flag);
      }
    }
    if (spdlog::level::from_str(log_level) == spdlog::level::off && log_level != "off") {
      return hvc::invalid_argument(
          "--log-level: expected trace, debug, info, warn, error or off, got '" + log_level + "'");
    }
    return hvc::ok_status();
  };
  auto run = [&] {
    spdlog::set_level(spdlog::level::from_str(log_level));
    // Signals are waited for on a thread of their own, so that stopping is ordinary code.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    auto gateway = hvc::web::Gateway::start(config);
    if (!gateway.ok()) {
      std::fprintf(stderr, "hvcast-web: %s\n", gateway.status().message().c_str());
      return 1;
    }
    const auto listen = hvc::web::parse_listen_address(config.listen);
    std::printf("hvcast-web: serving http://%s:%d/ for %s\n", listen->host.c_str(),
                (*gateway)->port(), config.server.address.c_str());
    std::fflush(stdout);
    std::thread waiter([&] {
      int signal = 0;
      sigwait(&signals, &signal);
      spdlog::info("signal {}: stopping", signal);
      (*gateway)->stop();
    });
    (*gateway)->wait();
    waiter.join();
    return 0;
  };
  const std::string usage = std::string(kUsage) + hvc::client::kConnectionUsage;
  return hvc::tool_main("hvcast-web", usage, argc, argv, parse, run);
}
