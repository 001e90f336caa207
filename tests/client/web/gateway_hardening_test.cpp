// The gateway against a hostile page and a careless link: each attack that once took hvcast-web
// down, ended other tabs' streams, grew its memory without bound or used its token from another
// site, against a real server (CPU backend) and a real gateway.
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "tool_runner.h"
#include "web_support.h"

namespace hvc::testing {
namespace {

namespace http = beast::http;
using tcp = asio::ip::tcp;

class GatewayHardening : public ::testing::Test {
 protected:
  TestServer server_;
  std::unique_ptr<web::Gateway> gateway_ = start_gateway(server_.address());
  int port() const { return gateway_->port(); }
  std::string host() const { return "127.0.0.1:" + std::to_string(port()); }

  bool gateway_alive() { return http_get(port(), "/healthz").status == 200; }
};

std::string attach_to_session(const std::string& session_id_json) {
  return R"({"client_sequence": 1, "attach": {"session_id": ")" + session_id_json +
         R"(", "token": "x"}})";
}

TEST_F(GatewayHardening, ASessionIdGrpcMetadataCannotCarryIsRefusedNamingTheFieldAndNothingAborts) {
  // JSON escapes of a tab, a NUL, DEL, a non-ASCII letter, and 60 KB of letters.
  const std::vector<std::string> ids = {"a\\tb", "a\\u0000b", "\\u007f", "\\u00e9",
                                        std::string(60000, 's')};
  for (const auto& id : ids) {
    TabClient tab(port());
    ASSERT_FALSE(tab.handshake_error);
    tab.send(attach_to_session(id));
    auto refused = tab.read_until([](const auto& m) { return is_text_with(m, "gateway_error"); });
    ASSERT_TRUE(refused.has_value()) << id.substr(0, 20);
    EXPECT_NE(refused->bytes.find("attach.session_id"), std::string::npos) << refused->bytes;
    // The tab is still open and can attach to something real.
    tab.send(attach_json());
    EXPECT_TRUE(tab.read_until(is_frame).has_value()) << id.substr(0, 20);
  }
  EXPECT_TRUE(gateway_alive());
}

TEST_F(GatewayHardening, OneTabsBadAttachEndsNoOtherTabsStreamAndEachTabHasItsOwnConnection) {
  TabClient good(port());
  good.send(attach_json());
  ASSERT_TRUE(good.read_until(is_frame).has_value());
  good.send(R"({"client_sequence": 2, "play": {"rate": 0.3, "loop": true}})");
  auto frames_in = [&](int ms) {
    int n = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
    while (std::chrono::steady_clock::now() < end) {
      auto m = good.read(200);
      if (m && is_frame(*m)) ++n;
      if (good.closed()) break;
    }
    return n;
  };
  ASSERT_GT(frames_in(1000), 0) << "playing, the good tab receives frames";
  TabClient bad(port());
  bad.send(attach_to_session(std::string(60000, 'x')));
  TabClient other(port());
  other.send(attach_json());
  ASSERT_TRUE(other.read_until(is_frame).has_value());
  EXPECT_GT(frames_in(1500), 0) << "the good tab's stream goes on";
  EXPECT_FALSE(good.closed());
  const auto stats = http_get(port(), "/api/stats").body;
  // The HTTP API's connection, and one for each tab with a stream (good, other).
  EXPECT_NE(stats.find("\"server_connections\":3"), std::string::npos) << stats;
  // A tab that goes gives its connection to the next tab; none is made or destroyed meanwhile.
  {
    TabClient passing(port());
    passing.send(attach_json());
    ASSERT_TRUE(passing.read_until(is_frame).has_value());
  }
  for (int i = 0;
       i < 100 && http_get(port(), "/api/stats").body.find("\"tabs_open\":3,") == std::string::npos;
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  TabClient next(port());
  next.send(attach_json());
  ASSERT_TRUE(next.read_until(is_frame).has_value());
  const auto after = http_get(port(), "/api/stats").body;
  EXPECT_NE(after.find("\"server_connections\":4"), std::string::npos)
      << "the passing tab's connection was made once and reused: " << after;
}

// A tab that never reads and sends 1-byte binary messages, each of which the gateway answers
// with a notice: the notices pile up toward that tab.
TEST(GatewayHardeningBounds, ATabThatNeverReadsIsClosedOnceItsWaitingMessagesPassTheBound) {
  TestServer server;
  web::GatewayConfig config;
  config.max_waiting_messages = 64;
  auto gateway = start_gateway(server.address(), config);
  asio::io_context io;
  beast::websocket::stream<beast::tcp_stream> ws(io);
  auto& socket = beast::get_lowest_layer(ws).socket();
  socket.open(tcp::v4());
  socket.set_option(asio::socket_base::receive_buffer_size(4096));  // fills soon
  socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), gateway->port()));
  ws.handshake("127.0.0.1:" + std::to_string(gateway->port()), "/ws");
  ws.binary(true);
  beast::error_code ec;
  int sent = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!ec && std::chrono::steady_clock::now() < end && sent < 2000000) {
    ws.write(asio::buffer("x", 1), ec);
    ++sent;
  }
  EXPECT_TRUE(ec) << "the gateway closed the tab (after " << sent << " messages)";
  const auto stats = http_get(gateway->port(), "/api/stats").body;
  EXPECT_NE(stats.find("\"tabs_closed_unread\":1"), std::string::npos) << stats;
  EXPECT_EQ(http_get(gateway->port(), "/healthz").status, 200);
}

TEST_F(GatewayHardening, ACrossSitePostCannotCreateSessionsWithTheGatewaysToken) {
  const std::string body = R"({"scene": "hcn-hnc"})";
  const auto forged =
      http_request(port(), http::verb::post, "/api/sessions", body,
                   {{"Origin", "http://evil.example"}, {"Content-Type", "text/plain"}});
  EXPECT_EQ(forged.status, 403) << forged.body;
  EXPECT_NE(forged.body.find("--allow-origin"), std::string::npos) << forged.body;
  const auto own = http_request(port(), http::verb::post, "/api/sessions", body,
                                {{"Origin", "http://" + host()}});
  EXPECT_EQ(own.status, 200) << own.body;
  EXPECT_EQ(http_request(port(), http::verb::post, "/api/sessions", body).status, 200)
      << "a script without an Origin header (not a browser) may";
}

TEST_F(GatewayHardening, EachBrowserBehindTheGatewayHasItsOwnQuotaOfUnjoinedSessions) {
  const std::string body = R"({"scene": "hcn-hnc"})";
  auto create_from = [&](const std::string& source) {
    return http_request(port(), http::verb::post, "/api/sessions", body, {}, source);
  };
  for (int i = 0; i < 4; ++i) ASSERT_EQ(create_from("127.0.0.2").status, 200) << i;
  const auto fifth = create_from("127.0.0.2");
  EXPECT_EQ(fifth.status, 429) << fifth.body;
  EXPECT_NE(fifth.body.find("not been joined"), std::string::npos) << fifth.body;
  const auto other = create_from("127.0.0.3");
  EXPECT_EQ(other.status, 200) << "another browser's share still works: " << other.body;
}

TEST_F(GatewayHardening, RequestsForAHostNameTheGatewayDoesNotServeAreRefused) {
  const std::vector<std::pair<std::string, std::string>> rebound = {
      {"Host", "evil.example:" + std::to_string(port())}};
  const auto stats = http_request(port(), http::verb::get, "/api/server-stats", "", rebound);
  EXPECT_EQ(stats.status, 421) << stats.body;
  EXPECT_NE(stats.body.find("--allow-host"), std::string::npos) << stats.body;
  const std::string evil = "evil.example:" + std::to_string(port());
  EXPECT_EQ(refused_upgrade(port(), "http://" + evil, evil).status, 421)
      << "a matching Origin does not make the name the gateway's";
  EXPECT_EQ(http_request(port(), http::verb::get, "/api/scenes", "",
                         {{"Host", "localhost:" + std::to_string(port())}})
                .status,
            200);
  EXPECT_EQ(http_request(port(), http::verb::get, "/", "", {{"Host", "[::1]:80"}}).status, 200);

  web::GatewayConfig config;
  config.allowed_hosts = {"hvcast.example"};
  auto named = start_gateway(server_.address(), config);
  const std::string name = "HVCast.Example.:" + std::to_string(named->port());
  EXPECT_EQ(
      http_request(named->port(), http::verb::get, "/api/scenes", "", {{"Host", name}}).status,
      200);
  EXPECT_EQ(refused_upgrade(named->port(), "http://" + name, name).status, 101);
}

TEST_F(GatewayHardening, ATabCannotAskForMorePixelsThanItsBoundOrForReferenceFrames) {
  TabClient tab(port());
  tab.send(attach_json("hcn-hnc", 3840, 2160));
  auto big = tab.read_until([](const auto& m) { return is_text_with(m, "gateway_error"); });
  ASSERT_TRUE(big.has_value());
  EXPECT_NE(big->bytes.find("attach.image"), std::string::npos) << big->bytes;
  EXPECT_NE(big->bytes.find("--max-tab-pixels"), std::string::npos) << big->bytes;
  tab.send(attach_json());
  ASSERT_TRUE(tab.read_until(is_frame).has_value());
  tab.send(R"({"client_sequence": 2, "image": {"width": 64, "height": 48,
               "quality": "REFERENCE"}})");
  auto reference = tab.read_until([](const auto& m) { return is_text_with(m, "gateway_error"); });
  ASSERT_TRUE(reference.has_value());
  EXPECT_NE(reference->bytes.find("image.quality"), std::string::npos) << reference->bytes;
  tab.send(R"({"client_sequence": 3, "image": {"width": 1920, "height": 1080}})");
  auto fine = tab.read_until([](const auto& m) {
    return is_frame(m) && split_binary(m.bytes).first.find("\"width\":1920") != std::string::npos;
  });
  EXPECT_TRUE(fine.has_value()) << "1920x1080 is within the default bound";
}

// The real hvcast-web in a process of its own, so that its memory is its own (the test's server
// caches volumes as scene time moves).
class GatewayProcess {
 public:
  explicit GatewayProcess(const std::string& server_address) {
    int out[2];
    if (pipe(out) != 0) return;
    const std::string exe = tool_exe("hvcast-web");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      close(out[0]);
      execl(exe.c_str(), exe.c_str(), "--server", server_address.c_str(), "--listen", "127.0.0.1:0",
            "--threads", "2", "--log-level", "error", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    std::string line;
    char c;
    while (read(out[0], &c, 1) == 1 && c != '\n') line += c;
    close(out[0]);
    // "hvcast-web: serving http://127.0.0.1:PORT/ for ..."
    const auto at = line.find("127.0.0.1:");
    if (at != std::string::npos) port_ = std::atoi(line.c_str() + at + 10);
  }
  ~GatewayProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
  }
  int port() const { return port_; }
  bool running() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }
  // Its resident memory in MiB (Linux).
  double resident_mib() const {
    std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    }
    return 0;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

// Misbehaving tabs beside well-behaved ones for a few seconds: tabs that never read and flood,
// tabs with ids gRPC cannot carry, bursts of malformed JSON, tabs that come and go. The
// well-behaved tabs (each moving its camera and waiting for the frame) keep most of their frame
// rate, and the gateway's memory stays flat and comes back after the misbehaving tabs go.
TEST(GatewaySoak, WellBehavedTabsKeepTheirRateAndMemoryStaysFlatBesideMisbehavingOnes) {
  TestServer server;
  GatewayProcess gateway(server.address());
  ASSERT_GT(gateway.port(), 0) << "hvcast-web started and printed its port";
  const int port = gateway.port();
  std::atomic<bool> stop{false};
  std::atomic<int> good_frames{0}, good_closed{0};
  // A viewer moving its camera 30 times a second, as a page does while dragging.
  auto good_tab = [&] {
    TabClient tab(port);
    tab.send(attach_json());
    auto next = std::chrono::steady_clock::now();
    for (int seq = 2; !stop; ++seq) {
      // A read that times out mid-message leaves the socket unusable: wait long, frames come.
      auto m = tab.read_until(is_frame, 10000);
      if (!m) {
        ++good_closed;
        return;
      }
      ++good_frames;
      next += std::chrono::microseconds(33333);
      std::this_thread::sleep_until(next);
      tab.send("{\"client_sequence\": " + std::to_string(seq) +
               ", \"camera\": {\"frame_scene\": true, \"azimuth_deg\": " +
               std::to_string(seq % 360) + "}}");
    }
  };
  auto rate_over = [&](double seconds) {
    const int before = good_frames.load();
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    return (good_frames.load() - before) / seconds;
  };
  std::vector<std::thread> threads;
  for (int i = 0; i < 2; ++i) threads.emplace_back(good_tab);
  rate_over(1.0);  // warm up
  const double alone = rate_over(2.0);
  const double rss_before = gateway.resident_mib();
  std::atomic<bool> stop_bad{false};
  std::atomic<int> bad_rounds{0};
  auto flooder = [&] {
    while (!stop_bad) {
      asio::io_context io;
      beast::websocket::stream<beast::tcp_stream> ws(io);
      beast::error_code ec;
      auto& socket = beast::get_lowest_layer(ws).socket();
      socket.open(tcp::v4(), ec);
      socket.set_option(asio::socket_base::receive_buffer_size(4096), ec);
      socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port), ec);
      ws.handshake("127.0.0.1:" + std::to_string(port), "/ws", ec);
      ws.binary(true);
      for (int i = 0; !ec && !stop_bad && i < 400000; ++i) ws.write(asio::buffer("x", 1), ec);
      ++bad_rounds;
    }
  };
  auto pest = [&] {
    while (!stop_bad) {
      TabClient tab(port);
      tab.send(attach_to_session(std::string(30000, 'q')));
      for (int i = 0; i < 50 && !stop_bad; ++i) tab.send("{not json");
      tab.send(attach_to_session("a\\tb"));
      (void)tab.read(50);
      ++bad_rounds;
    }
  };
  threads.emplace_back(flooder);
  threads.emplace_back(pest);
  const double beside = rate_over(6.0);
  const double rss_during = gateway.resident_mib();
  stop_bad = true;
  threads[3].join();
  threads[2].join();
  const double after = rate_over(2.0);
  const double rss_after = gateway.resident_mib();
  const auto stats = http_get(port, "/api/stats").body;
  stop = true;
  threads[0].join();
  threads[1].join();
  std::printf(
      "soak: good tabs %.1f fps alone, %.1f beside misbehaving ones, %.1f after; %d bad "
      "rounds; gateway RSS %.1f -> %.1f -> %.1f MiB\n%s\n",
      alone, beside, after, bad_rounds.load(), rss_before, rss_during, rss_after, stats.c_str());
  EXPECT_GT(alone, 0.0);
  EXPECT_EQ(good_closed.load(), 0) << "no well-behaved tab was closed";
  EXPECT_GE(beside, 0.9 * alone) << "the well-behaved tabs keep their rate";
  EXPECT_GT(bad_rounds.load(), 2);
  EXPECT_LT(rss_during - rss_before, 64.0) << "the gateway's memory stays flat";
  EXPECT_LT(rss_after - rss_before, 32.0) << "and comes back after the misbehaving tabs go";
  EXPECT_NE(stats.find("\"tabs_open\":2,"), std::string::npos) << "only the good tabs are left";
  EXPECT_TRUE(gateway.running());
}

}  // namespace
}  // namespace hvc::testing
